#include "mohr_coulomb_command.h"

#include <cmath>
#include <cstdio>
#include <vector>

#include <nlohmann/json.hpp>

#include "calibration/mohr_coulomb.h"
#include "calibration/peaks_csv.h"
#include "exit_codes.h"

namespace demcal::cli {

namespace {

using calibration::MohrCoulombEnvelope;
using calibration::MohrCoulombFit;
using calibration::MohrCoulombFitMethod;

/// The states give no envelope (too few, equal sigma_3, no friction angle in (0, 90) deg).
constexpr int kExitNoEnvelope = kExitError;  // 1

std::string cell(const char* fmt, double value) {
  if (!std::isfinite(value)) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, fmt, value);
  return buffer;
}

std::string row(const std::string& label, const std::vector<std::string>& cells) {
  char buffer[256];
  std::string r;
  std::snprintf(buffer, sizeof buffer, "  %-26s", label.c_str());
  r += buffer;
  for (const std::string& c : cells) {
    std::snprintf(buffer, sizeof buffer, " %15s", c.c_str());
    r += buffer;
  }
  return r + "\n";
}

// Value and standard error of one quantity for both fits: 4 cells.
std::vector<std::string> both(const MohrCoulombFit& a, const MohrCoulombFit& b, const char* fmt,
                              double scale, double MohrCoulombFit::*value,
                              double MohrCoulombFit::*std_error) {
  std::vector<std::string> cells;
  for (const MohrCoulombFit* f : {&a, &b}) {
    cells.push_back(cell(fmt, f->*value * scale));
    cells.push_back(std_error && f->has_standard_errors ? cell(fmt, f->*std_error * scale) : "");
  }
  return cells;
}

std::string table(const std::string& file, const calibration::PeaksCsv& peaks,
                  const MohrCoulombEnvelope& env) {
  const MohrCoulombFit& a = env.sigma1_on_sigma3;
  const MohrCoulombFit& b = env.t_on_s;
  const bool a_primary = env.method == MohrCoulombFitMethod::kSigma1OnSigma3;
  std::string t;
  t += "Mohr-Coulomb envelope tau = c + sigma tan(phi) of " + file + "\n";
  t += "  " + std::to_string(peaks.states.size()) + " failure states, columns " +
       peaks.sigma3_column + " and " + peaks.sigma1_column +
       (peaks.from_deviator ? " (sigma1 = sigma3 + deviator)" : "") + "\n";
  t += "  fit A sigma1_on_sigma3: sigma_1 = a + b sigma_3 (the paper's method)\n";
  t += "  fit B t_on_s:           t = a' + b' s, s = (sigma_1 + sigma_3)/2, t = (sigma_1 - "
       "sigma_3)/2\n\n";
  t += row("", {a_primary ? "A (primary)" : "A", "std. error", a_primary ? "B" : "B (primary)",
                "std. error"});
  t += row("cohesion c [MPa]", both(a, b, "%.6g", 1e-6, &MohrCoulombFit::cohesion,
                                    &MohrCoulombFit::cohesion_std_error));
  t += row("cohesion c [Pa]",
           both(a, b, "%.9g", 1.0, &MohrCoulombFit::cohesion, &MohrCoulombFit::cohesion_std_error));
  t += row("friction angle phi [deg]", both(a, b, "%.6g", 1.0, &MohrCoulombFit::friction_angle_deg,
                                            &MohrCoulombFit::friction_angle_std_error_deg));
  t += row("R^2 [-]", both(a, b, "%.6f", 1.0, &MohrCoulombFit::r_squared, nullptr));
  t += row("intercept a, a' [MPa]", both(a, b, "%.6g", 1e-6, &MohrCoulombFit::intercept,
                                         &MohrCoulombFit::intercept_std_error));
  t += row("slope b, b' [-]",
           both(a, b, "%.6g", 1.0, &MohrCoulombFit::slope, &MohrCoulombFit::slope_std_error));
  t += row("cov(intercept, slope) [Pa]",
           {a.has_standard_errors ? cell("%.6g", a.intercept_slope_covariance) : "", "",
            b.has_standard_errors ? cell("%.6g", b.intercept_slope_covariance) : "", ""});
  t += row("residual std. error [MPa]",
           {a.has_standard_errors ? cell("%.6g", a.residual_std_error * 1e-6) : "", "",
            b.has_standard_errors ? cell("%.6g", b.residual_std_error * 1e-6) : "", ""});
  t += std::string("  status: A ") + calibration::to_string(a.status) + ", B " +
       calibration::to_string(b.status) + "\n";
  if (!env.has_standard_errors)
    t += "  (two states: the line passes through both, no standard errors)\n";
  for (const MohrCoulombFit* f : {&a, &b}) {
    const char* name = calibration::to_string(f->method);
    if (!f->message.empty()) t += std::string("  ") + name + ": " + f->message + "\n";
    if (!f->warning.empty()) t += std::string("  ") + name + ": warning: " + f->warning + "\n";
  }

  t += "\nFailure states (sigma1 fitted by A)\n";
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, "  %6s %13s %13s %15s %10s %10s %17s %15s\n", "line",
                "sigma3[MPa]", "sigma1[MPa]", "deviator[MPa]", "s[MPa]", "t[MPa]",
                "sigma1_fit[MPa]", "residual[MPa]");
  t += buffer;
  for (std::size_t k = 0; k < peaks.states.size(); ++k) {
    const calibration::FailureState& s = peaks.states[k];
    const calibration::MohrCircle c = calibration::mohr_circle(s);
    const double fitted = a.intercept + a.slope * s.sigma3;
    std::snprintf(buffer, sizeof buffer, "  %6d %13.6g %13.6g %15.6g %10.6g %10.6g %17s %15s\n",
                  peaks.lines[k], s.sigma3 * 1e-6, s.sigma1 * 1e-6, (s.sigma1 - s.sigma3) * 1e-6,
                  c.centre * 1e-6, c.radius * 1e-6, cell("%.6g", fitted * 1e-6).c_str(),
                  cell("%.4g", (s.sigma1 - fitted) * 1e-6).c_str());
    t += buffer;
  }
  return t;
}

}  // namespace

CLI::App* add_mohr_coulomb_command(CLI::App& app, MohrCoulombArguments& args) {
  CLI::App* cmd = app.add_subcommand(
      "mohr-coulomb", "Fit the Mohr-Coulomb envelope (c, phi) to failure states in a PEAKS.csv");
  cmd->footer(
      "PEAKS.csv: a header with sigma3[UNIT] and sigma1[UNIT] or deviator[UNIT], UNIT one of "
      "Pa, kPa, MPa, GPa; other columns are ignored; '#' lines are comments "
      "(calibration/peaks_csv.h).\nExit codes: 0 an envelope, 2 a bad file or command line, "
      "1 the states give no valid envelope.\n");
  cmd->add_option("peaks_csv", args.peaks_csv, "Failure states (CSV with units in the header)")
      ->required();
  cmd->add_flag("--json", args.json,
                "Print {\"envelope\": {...}} as JSON (SI units: cohesion [Pa], "
                "friction_angle_deg, r_squared, ...) instead of the table");
  cmd->add_option("--method", args.method,
                  "Primary fit: sigma1_on_sigma3 (the paper's, default) or t_on_s")
      ->check(CLI::IsMember({"sigma1_on_sigma3", "t_on_s"}));
  return cmd;
}

int run_mohr_coulomb(const MohrCoulombArguments& args, std::ostream& out, std::ostream& err) {
  calibration::MohrCoulombOptions options;
  if (args.method == "t_on_s") {
    options.primary_method = MohrCoulombFitMethod::kTOnS;
  } else if (args.method != "sigma1_on_sigma3") {
    err << "demcal mohr-coulomb: invalid input: --method must be sigma1_on_sigma3 or t_on_s (got "
        << args.method << ")\n";
    return kExitInvalidInput;
  }
  const calibration::PeaksCsv peaks = calibration::read_peaks_csv(args.peaks_csv);
  if (!peaks.ok()) {
    err << "demcal mohr-coulomb: invalid input: " << peaks.message << "\n";
    return kExitInvalidInput;
  }
  const MohrCoulombEnvelope env = calibration::fit_mohr_coulomb(peaks.states, options);

  if (args.json) {
    // The envelope object itself, with the same keys as summary.json's `envelope`.
    out << calibration::to_json(env).dump(2) << "\n";
  } else {
    out << table(args.peaks_csv, peaks, env);
  }
  out.flush();

  if (!env.ok()) {
    err << "demcal mohr-coulomb: no valid envelope from " << args.peaks_csv << " ("
        << calibration::to_string(env.status) << "): " << env.message << "\n";
    return kExitNoEnvelope;
  }
  if (!env.warning.empty())
    err << "demcal mohr-coulomb: warning: " << args.peaks_csv << ": " << env.warning << "\n";
  return kExitOk;
}

}  // namespace demcal::cli
