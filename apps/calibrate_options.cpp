#include "calibrate_options.h"

#include <algorithm>

#include "experiments/scene/config_error.h"

namespace demcal::cli {

calibration::CampaignConfig load_campaign(const CalibrateArguments& a) {
  calibration::CampaignConfig c = calibration::read_campaign_config(a.config, a.quick);
  if (!a.method.empty()) {
    const auto& names = calibration::campaign_method_names();
    if (std::find(names.begin(), names.end(), a.method) == names.end())
      throw scene::ConfigError(a.config, "--method", 0, "'" + a.method + "' is not a method");
    c.method.name = a.method;
  }
  return c;
}

std::string default_campaign_out(const calibration::CampaignConfig& c) {
  return "out/calibrate_" + c.name + (c.quick ? "_quick" : "");
}

std::string campaign_command_line(const CalibrateArguments& a, const char* name) {
  std::string s = std::string("demcal ") + name + " " + a.config;
  if (!a.method.empty()) s += " --method " + a.method;
  if (a.quick) s += " --quick";
  if (a.resume) s += " --resume";
  if (!a.out.empty()) s += " --out " + a.out;
  return s;
}

}  // namespace demcal::cli
