#include "calibration/mohr_coulomb.h"
#include "experiments/scene/json_number.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace demcal::calibration {

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

std::string format(const char* fmt, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, fmt, value);
  return buffer;
}

/// "12.5 MPa (1.25e+07 Pa)": stresses in messages, readable and exact enough to find the row.
std::string stress_text(double pa) {
  return format("%.6g MPa", pa * 1e-6) + " (" + format("%.9g Pa", pa) + ")";
}

/// Ordinary least squares y = intercept + slope x, with the covariance of the two
/// coefficients. Sums are taken about the means, so stresses of 1e8 Pa lose no digits.
struct LineFit {
  double intercept = 0.0;
  double slope = 0.0;
  double r_squared = 0.0;
  bool has_covariance = false;  ///< n > 2
  /// Of (intercept, slope); zero when !has_covariance.
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  double residual_std_error = 0.0;
};

/// Precondition: x.size() == y.size() >= 2 and sum (x - mean)^2 > 0.
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  double x_mean = 0.0, y_mean = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    x_mean += x[i];
    y_mean += y[i];
  }
  x_mean /= static_cast<double>(n);
  y_mean /= static_cast<double>(n);
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = x[i] - x_mean, dy = y[i] - y_mean;
    sxx += dx * dx;
    sxy += dx * dy;
    syy += dy * dy;
  }
  LineFit fit;
  fit.slope = sxy / sxx;
  fit.intercept = y_mean - fit.slope * x_mean;
  double sse = 0.0;  // from the residuals themselves, not syy - slope sxy (cancellation)
  for (std::size_t i = 0; i < n; ++i) {
    const double r = y[i] - (fit.intercept + fit.slope * x[i]);
    sse += r * r;
  }
  fit.r_squared = syy > 0.0 ? 1.0 - sse / syy : 1.0;
  if (n > 2) {
    // Var(b) = s^2 / Sxx, Var(a) = s^2 (1/n + xbar^2 / Sxx), Cov(a, b) = -xbar s^2 / Sxx with
    // s^2 = SSE / (n - 2) (e.g. Draper & Smith, Applied Regression Analysis, ch. 1).
    const double s2 = sse / static_cast<double>(n - 2);
    fit.has_covariance = true;
    fit.residual_std_error = std::sqrt(s2);
    fit.covariance(0, 0) = s2 * (1.0 / static_cast<double>(n) + x_mean * x_mean / sxx);
    fit.covariance(1, 1) = s2 / sxx;
    fit.covariance(0, 1) = fit.covariance(1, 0) = -x_mean * s2 / sxx;
  }
  return fit;
}

/// Checks shared by both fits. Returns false with status and message set on a data error.
bool check_states(const std::vector<FailureState>& states, const MohrCoulombOptions& options,
                  MohrCoulombFit& fit) {
  std::string error;
  if (!options.IsValid(&error)) {
    fit.status = MohrCoulombStatus::kInvalidOptions;
    fit.message = "invalid MohrCoulombOptions: " + error;
    return false;
  }
  if (states.size() < 2) {
    fit.status = MohrCoulombStatus::kTooFewPoints;
    fit.message = "a Mohr-Coulomb envelope needs at least 2 failure states (got " +
                  std::to_string(states.size()) + ")";
    return false;
  }
  for (std::size_t i = 0; i < states.size(); ++i) {
    const FailureState& s = states[i];
    const std::string which = "failure state #" + std::to_string(i + 1);
    if (!std::isfinite(s.sigma3) || !std::isfinite(s.sigma1)) {
      fit.status = MohrCoulombStatus::kNonFiniteValue;
      fit.message = which + " is not finite (sigma_3 = " + format("%g", s.sigma3) +
                    " Pa, sigma_1 = " + format("%g", s.sigma1) + " Pa)";
      return false;
    }
    if (s.sigma1 < s.sigma3) {
      fit.status = MohrCoulombStatus::kSigma1BelowSigma3;
      fit.message = which + " has sigma_1 = " + stress_text(s.sigma1) +
                    " < sigma_3 = " + stress_text(s.sigma3) +
                    ": sigma_1 must be the major principal stress (compression positive)";
      return false;
    }
  }
  const auto [lo, hi] = std::minmax_element(
      states.begin(), states.end(),
      [](const FailureState& p, const FailureState& q) { return p.sigma3 < q.sigma3; });
  const double largest = std::max(std::abs(lo->sigma3), std::abs(hi->sigma3));
  if (hi->sigma3 - lo->sigma3 <= options.equal_pressure_tolerance * largest) {
    fit.status = MohrCoulombStatus::kEqualConfiningPressures;
    fit.message = "all " + std::to_string(states.size()) +
                  " failure states have the same sigma_3 = " + stress_text(lo->sigma3) +
                  ": an envelope needs at least two different confining pressures";
    return false;
  }
  return true;
}

/// Fills the standard errors from the Jacobian d(c, phi[rad]) / d(intercept, slope).
void propagate(const LineFit& line, const Eigen::Matrix2d& jacobian, MohrCoulombFit& fit) {
  fit.has_standard_errors = line.has_covariance;
  fit.residual_std_error = line.residual_std_error;
  if (!line.has_covariance) return;
  fit.intercept_std_error = std::sqrt(line.covariance(0, 0));
  fit.slope_std_error = std::sqrt(line.covariance(1, 1));
  fit.intercept_slope_covariance = line.covariance(0, 1);
  const Eigen::Matrix2d cov = jacobian * line.covariance * jacobian.transpose();
  fit.cohesion_std_error = std::sqrt(std::max(0.0, cov(0, 0)));
  fit.friction_angle_std_error_deg = std::sqrt(std::max(0.0, cov(1, 1))) * kRadToDeg;
}

void finish(const MohrCoulombOptions& options, MohrCoulombFit& fit) {
  fit.negative_cohesion = fit.cohesion < 0.0;
  if (!fit.negative_cohesion) return;
  const std::string text = "negative cohesion c = " + stress_text(fit.cohesion) + " (intercept " +
                           stress_text(fit.intercept) + " < 0)";
  if (options.reject_negative_cohesion) {
    fit.status = MohrCoulombStatus::kNegativeCohesion;
    fit.message = text + " and reject_negative_cohesion is set";
  } else {
    fit.warning = text + ": the states do not support a cohesive envelope";
  }
}

using scene::json_number;

}  // namespace

const char* to_string(MohrCoulombFitMethod method) {
  switch (method) {
    case MohrCoulombFitMethod::kSigma1OnSigma3: return "sigma1_on_sigma3";
    case MohrCoulombFitMethod::kTOnS: return "t_on_s";
  }
  return "unknown";
}

const char* to_string(MohrCoulombStatus status) {
  switch (status) {
    case MohrCoulombStatus::kSuccess: return "success";
    case MohrCoulombStatus::kInvalidOptions: return "invalid_options";
    case MohrCoulombStatus::kTooFewPoints: return "too_few_points";
    case MohrCoulombStatus::kNonFiniteValue: return "non_finite_value";
    case MohrCoulombStatus::kSigma1BelowSigma3: return "sigma1_below_sigma3";
    case MohrCoulombStatus::kEqualConfiningPressures: return "equal_confining_pressures";
    case MohrCoulombStatus::kFrictionAngleNotPositive: return "friction_angle_not_positive";
    case MohrCoulombStatus::kFrictionAngleNot90OrLess: return "friction_angle_not_below_90";
    case MohrCoulombStatus::kNegativeCohesion: return "negative_cohesion";
  }
  return "unknown";
}

bool MohrCoulombOptions::IsValid(std::string* error) const {
  if (primary_method != MohrCoulombFitMethod::kSigma1OnSigma3 &&
      primary_method != MohrCoulombFitMethod::kTOnS) {
    if (error) *error = "primary_method is not a known MohrCoulombFitMethod";
    return false;
  }
  if (!(equal_pressure_tolerance >= 0.0 && equal_pressure_tolerance < 1.0)) {
    if (error)
      *error = "equal_pressure_tolerance must be in [0, 1) (got " +
               format("%g", equal_pressure_tolerance) + ")";
    return false;
  }
  return true;
}

MohrCoulombFit fit_mohr_coulomb_sigma1_on_sigma3(const std::vector<FailureState>& states,
                                                 const MohrCoulombOptions& options) {
  MohrCoulombFit fit;
  fit.method = MohrCoulombFitMethod::kSigma1OnSigma3;
  fit.points = static_cast<int>(states.size());
  if (!check_states(states, options, fit)) return fit;

  std::vector<double> sigma3, sigma1;
  for (const FailureState& s : states) {
    sigma3.push_back(s.sigma3);
    sigma1.push_back(s.sigma1);
  }
  const LineFit line = fit_line(sigma3, sigma1);
  const double a = line.intercept, b = line.slope;
  fit.intercept = a;
  fit.slope = b;
  fit.r_squared = line.r_squared;
  if (!(b > 1.0)) {
    fit.status = MohrCoulombStatus::kFrictionAngleNotPositive;
    fit.message = "the fitted slope b = " + format("%.6g", b) +
                  " of sigma_1 = a + b sigma_3 is <= 1: phi = asin((b - 1)/(b + 1)) would be "
                  "<= 0 deg, so these states give no Mohr-Coulomb envelope";
    return fit;
  }
  // The paper's formulas (../shared/docs/li2022-model.md section 7). With sin phi = (b-1)/(b+1) one
  // has 1 - sin phi = 2/(b+1) and cos phi = 2 sqrt(b)/(b+1), so c = a / (2 sqrt(b)) and
  //   dc/da = 1 / (2 sqrt(b)),  dc/db = -a / (4 b^1.5),
  //   dphi/da = 0,              dphi/db = 1 / ((b + 1) sqrt(b))   [rad].
  const double sin_phi = (b - 1.0) / (b + 1.0);
  const double phi = std::asin(sin_phi);
  fit.friction_angle_deg = phi * kRadToDeg;
  fit.cohesion = a * (1.0 - sin_phi) / (2.0 * std::cos(phi));
  const double sqrt_b = std::sqrt(b);
  Eigen::Matrix2d jacobian;
  jacobian << 1.0 / (2.0 * sqrt_b), -a / (4.0 * b * sqrt_b),  //
      0.0, 1.0 / ((b + 1.0) * sqrt_b);
  propagate(line, jacobian, fit);
  fit.status = MohrCoulombStatus::kSuccess;
  finish(options, fit);
  return fit;
}

MohrCoulombFit fit_mohr_coulomb_t_on_s(const std::vector<FailureState>& states,
                                       const MohrCoulombOptions& options) {
  MohrCoulombFit fit;
  fit.method = MohrCoulombFitMethod::kTOnS;
  fit.points = static_cast<int>(states.size());
  if (!check_states(states, options, fit)) return fit;

  std::vector<double> s, t;
  for (const FailureState& state : states) {
    const MohrCircle circle = mohr_circle(state);
    s.push_back(circle.centre);
    t.push_back(circle.radius);
  }
  const auto [lo, hi] = std::minmax_element(s.begin(), s.end());
  if (*hi - *lo <= options.equal_pressure_tolerance * std::max(std::abs(*lo), std::abs(*hi))) {
    fit.status = MohrCoulombStatus::kEqualConfiningPressures;
    fit.message = "all failure states have the same mean stress s = (sigma_1 + sigma_3)/2 = " +
                  stress_text(*lo) + ": the (s, t) fit has no slope";
    return fit;
  }
  const LineFit line = fit_line(s, t);
  const double a = line.intercept, b = line.slope;
  fit.intercept = a;
  fit.slope = b;
  fit.r_squared = line.r_squared;
  if (!(b > 0.0)) {
    fit.status = MohrCoulombStatus::kFrictionAngleNotPositive;
    fit.message = "the fitted slope b' = " + format("%.6g", b) +
                  " of t = a' + b' s is <= 0: phi = asin(b') would be <= 0 deg, so these "
                  "states give no Mohr-Coulomb envelope";
    return fit;
  }
  if (!(b < 1.0)) {
    fit.status = MohrCoulombStatus::kFrictionAngleNot90OrLess;
    fit.message = "the fitted slope b' = " + format("%.6g", b) +
                  " of t = a' + b' s is >= 1: sin phi = b' has no friction angle below 90 deg";
    return fit;
  }
  // sin phi = b', c = a' / cos phi; with cos phi = sqrt(1 - b'^2):
  //   dc/da' = 1 / cos phi,  dc/db' = a' b' / cos^3 phi,  dphi/da' = 0,  dphi/db' = 1 / cos phi.
  const double phi = std::asin(b);
  const double cos_phi = std::cos(phi);
  fit.friction_angle_deg = phi * kRadToDeg;
  fit.cohesion = a / cos_phi;
  Eigen::Matrix2d jacobian;
  jacobian << 1.0 / cos_phi, a * b / (cos_phi * cos_phi * cos_phi),  //
      0.0, 1.0 / cos_phi;
  propagate(line, jacobian, fit);
  fit.status = MohrCoulombStatus::kSuccess;
  finish(options, fit);
  return fit;
}

MohrCoulombEnvelope fit_mohr_coulomb(const std::vector<FailureState>& states,
                                     const MohrCoulombOptions& options) {
  MohrCoulombEnvelope env;
  env.sigma1_on_sigma3 = fit_mohr_coulomb_sigma1_on_sigma3(states, options);
  env.t_on_s = fit_mohr_coulomb_t_on_s(states, options);
  const MohrCoulombFit& primary =
      options.primary_method == MohrCoulombFitMethod::kTOnS ? env.t_on_s : env.sigma1_on_sigma3;
  env.status = primary.status;
  env.message = primary.message;
  env.warning = primary.warning;
  env.method = primary.method;
  env.cohesion = primary.cohesion;
  env.friction_angle_deg = primary.friction_angle_deg;
  env.r_squared = primary.r_squared;
  env.has_standard_errors = primary.has_standard_errors;
  env.cohesion_std_error = primary.cohesion_std_error;
  env.friction_angle_std_error_deg = primary.friction_angle_std_error_deg;
  env.intercept = primary.intercept;
  env.slope = primary.slope;
  env.points = primary.points;
  env.negative_cohesion = primary.negative_cohesion;
  return env;
}

PeakAndResidualEnvelopes fit_peak_and_residual(const std::vector<StrengthTestResult>& tests,
                                               const MohrCoulombOptions& options) {
  std::vector<FailureState> peak, residual;
  for (const StrengthTestResult& t : tests) {
    peak.push_back({t.sigma3, t.peak_sigma1});
    residual.push_back({t.sigma3, t.residual_sigma1});
  }
  return {fit_mohr_coulomb(peak, options), fit_mohr_coulomb(residual, options)};
}

std::string MohrCoulombEnvelope::BriefReport() const {
  auto fit_lines = [](const MohrCoulombFit& f) {
    const bool st = f.method == MohrCoulombFitMethod::kTOnS;
    std::string r =
        std::string(st ? "t_on_s (t = a' + b' s)" : "sigma1_on_sigma3 (sigma_1 = a + b sigma_3)") +
        ": " + to_string(f.status) + "\n";
    if (std::isfinite(f.intercept))
      r += std::string("  ") + (st ? "a' = " : "a = ") + format("%.6g MPa", f.intercept * 1e-6) +
           (st ? ", b' = " : ", b = ") + format("%.6g", f.slope) +
           ", R^2 = " + format("%.6f", f.r_squared) + "\n";
    if (f.ok() || f.status == MohrCoulombStatus::kNegativeCohesion) {
      r += "  c = " + format("%.6g MPa", f.cohesion * 1e-6);
      if (f.has_standard_errors) r += " +/- " + format("%.3g MPa", f.cohesion_std_error * 1e-6);
      r += ", phi = " + format("%.4f deg", f.friction_angle_deg);
      if (f.has_standard_errors) r += " +/- " + format("%.3g deg", f.friction_angle_std_error_deg);
      if (!f.has_standard_errors) r += " (two states: no standard errors)";
      r += "\n";
    }
    if (!f.message.empty()) r += "  error: " + f.message + "\n";
    if (!f.warning.empty()) r += "  warning: " + f.warning + "\n";
    return r;
  };
  std::string r = "Mohr-Coulomb envelope from " + std::to_string(points) + " failure states (" +
                  to_string(method) + "): " + to_string(status) + "\n";
  r += fit_lines(sigma1_on_sigma3);
  r += fit_lines(t_on_s);
  return r;
}

nlohmann::ordered_json to_json(const MohrCoulombFit& f) {
  nlohmann::ordered_json j;
  j["method"] = to_string(f.method);
  j["status"] = to_string(f.status);
  j["message"] = f.message;
  j["warning"] = f.warning;
  j["cohesion"] = json_number(f.cohesion);
  j["friction_angle_deg"] = json_number(f.friction_angle_deg);
  j["r_squared"] = json_number(f.r_squared);
  j["has_standard_errors"] = f.has_standard_errors;
  const auto se = [&](double v) {
    return f.has_standard_errors ? json_number(v) : nlohmann::ordered_json(nullptr);
  };
  j["cohesion_std_error"] = se(f.cohesion_std_error);
  j["friction_angle_std_error_deg"] = se(f.friction_angle_std_error_deg);
  j["intercept"] = json_number(f.intercept);
  j["slope"] = json_number(f.slope);
  j["intercept_std_error"] = se(f.intercept_std_error);
  j["slope_std_error"] = se(f.slope_std_error);
  j["intercept_slope_covariance"] = se(f.intercept_slope_covariance);
  j["residual_std_error"] = se(f.residual_std_error);
  j["points"] = f.points;
  j["negative_cohesion"] = f.negative_cohesion;
  return j;
}

nlohmann::ordered_json to_json(const MohrCoulombEnvelope& e) {
  nlohmann::ordered_json j;
  j["cohesion"] = json_number(e.cohesion);
  j["friction_angle_deg"] = json_number(e.friction_angle_deg);
  j["r_squared"] = json_number(e.r_squared);
  j["has_standard_errors"] = e.has_standard_errors;
  j["cohesion_std_error"] = e.has_standard_errors ? json_number(e.cohesion_std_error)
                                                  : nlohmann::ordered_json(nullptr);
  j["friction_angle_std_error_deg"] = e.has_standard_errors
                                          ? json_number(e.friction_angle_std_error_deg)
                                          : nlohmann::ordered_json(nullptr);
  j["intercept"] = json_number(e.intercept);
  j["slope"] = json_number(e.slope);
  j["method"] = to_string(e.method);
  j["points"] = e.points;
  j["negative_cohesion"] = e.negative_cohesion;
  j["status"] = to_string(e.status);
  j["message"] = e.message;
  j["warning"] = e.warning;
  j["sigma1_on_sigma3"] = to_json(e.sigma1_on_sigma3);
  j["t_on_s"] = to_json(e.t_on_s);
  return j;
}

MohrCircle mohr_circle(const FailureState& state) {
  return {0.5 * (state.sigma1 + state.sigma3), 0.5 * (state.sigma1 - state.sigma3)};
}

std::vector<MohrCircle> mohr_circles(const std::vector<FailureState>& states) {
  std::vector<MohrCircle> circles;
  circles.reserve(states.size());
  for (const FailureState& s : states) circles.push_back(mohr_circle(s));
  return circles;
}

double envelope_shear_stress(double cohesion, double friction_angle_deg, double normal_stress) {
  return cohesion + normal_stress * std::tan(friction_angle_deg / kRadToDeg);
}

MohrPoint tangent_point(const MohrCircle& circle, double friction_angle_deg) {
  const double phi = friction_angle_deg / kRadToDeg;
  return {circle.centre - circle.radius * std::sin(phi), circle.radius * std::cos(phi)};
}

MohrDiagram mohr_diagram(const std::vector<FailureState>& states,
                         const MohrCoulombEnvelope& envelope, int samples) {
  MohrDiagram d;
  d.circles = mohr_circles(states);
  if (!envelope.ok()) return d;
  double right = 0.0;
  for (const MohrCircle& c : d.circles) {
    d.tangent_points.push_back(tangent_point(c, envelope.friction_angle_deg));
    right = std::max(right, c.centre + c.radius);
  }
  const int n = std::max(samples, 2);
  for (int k = 0; k < n; ++k) {
    const double sigma = right * static_cast<double>(k) / static_cast<double>(n - 1);
    d.envelope_line.push_back(
        {sigma, envelope_shear_stress(envelope.cohesion, envelope.friction_angle_deg, sigma)});
  }
  return d;
}

}  // namespace demcal::calibration
