// The arguments of `demcal calibrate` (calibrate_command.h) and the campaign they give: one
// reading for the command line and the Python module (apps/python, demcal.calibrate).
#pragma once

#include <optional>
#include <string>

#include "calibration/campaign_config.h"

namespace demcal::cli {

struct CalibrateArguments {
  std::string config;
  std::string out;        ///< empty = out/calibrate_<name>[_quick]
  std::string method;     ///< empty = the configuration's
  bool quick = false;     ///< the configuration's [quick] preset
  bool resume = false;
  bool no_figures = false;
  bool quiet = false;
  // pipeline only
  std::string sandbox;                       ///< empty = data/shortening/li2022.toml
  std::string from;                          ///< initial model file for the shortening
  std::optional<double> total_shortening;    ///< [m]
};

/// Reads the campaign file (its [quick] preset with args.quick) and applies --method.
/// Throws scene::ConfigError naming the file, key and line.
calibration::CampaignConfig load_campaign(const CalibrateArguments& args);

/// out/calibrate_<name>, with _quick for the quick preset.
std::string default_campaign_out(const calibration::CampaignConfig& config);

/// The command as report.md records it: "demcal <name> CONFIG [--method M] [--quick] ...".
std::string campaign_command_line(const CalibrateArguments& args, const char* name);

}  // namespace demcal::cli
