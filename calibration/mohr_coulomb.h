// Mohr-Coulomb failure envelope from failure states (sigma_3, sigma_1) of biaxial or triaxial
// tests: the cohesion c and friction angle phi that the calibration targets.
//
// Two least-squares fits of the same envelope tau = c + sigma tan(phi):
//
//   sigma1_on_sigma3 (the paper's method, Li et al. 2022; ../shared/docs/li2022-model.md s. 7):
//       sigma_1 = a + b sigma_3,   phi = asin((b - 1) / (b + 1)),
//       c = a (1 - sin phi) / (2 cos phi)          (= a / (2 sqrt(b)), since b = N_phi)
//   t_on_s (the same envelope in the (s, t) plane of the circle centres and radii):
//       s = (sigma_1 + sigma_3) / 2,  t = (sigma_1 - sigma_3) / 2,
//       t = a' + b' s,             sin phi = b',  c = a' / cos phi
//
// For states that lie exactly on an envelope both fits return it; for scattered states they
// differ slightly (each minimises a different residual). Standard errors of c and phi come
// from the covariance of (intercept, slope) of the fit, propagated to first order (delta
// method) through the formulas above; with exactly two states the line passes through both,
// there is no residual variance and the fit reports has_standard_errors = false.
//
// Usage:
//   std::vector<FailureState> peaks = {{10e6, 48.2e6}, {20e6, 67.7e6}, ...};   // [Pa]
//   const MohrCoulombEnvelope env = fit_mohr_coulomb(peaks);
//   if (!env.ok()) { report(env.message); } else { use(env.cohesion, env.friction_angle_deg); }
//
// Bad data (fewer than two states, a non-finite stress, sigma_1 < sigma_3, all sigma_3 equal,
// a slope that gives no friction angle in (0, 90) deg) is reported in the result's status and
// message; nothing here throws for data or calls exit.
//
// Units: SI, stresses in [Pa], compression positive (solver/conventions.h); angles are
// reported in degrees only in fields whose name ends in _deg.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace demcal::calibration {

/// Value of a field that a failed fit could not compute.
inline constexpr double kUndefined = std::numeric_limits<double>::quiet_NaN();

/// Principal stresses of one specimen at failure (peak or residual), compression positive.
struct FailureState {
  double sigma3 = 0.0;  ///< [Pa] minor principal stress (the confining pressure)
  double sigma1 = 0.0;  ///< [Pa] major principal stress (sigma3 + deviatoric stress)
};

/// Which regression defines the envelope.
enum class MohrCoulombFitMethod {
  kSigma1OnSigma3,  ///< sigma_1 = a + b sigma_3 (the paper's method)
  kTOnS,            ///< t = a' + b' s in the (s, t) plane
};
/// "sigma1_on_sigma3" or "t_on_s" (the JSON spelling).
const char* to_string(MohrCoulombFitMethod method);

enum class MohrCoulombStatus {
  kSuccess,                   ///< valid envelope (may still carry negative_cohesion)
  kInvalidOptions,            ///< MohrCoulombOptions::IsValid failed
  kTooFewPoints,              ///< fewer than two failure states
  kNonFiniteValue,            ///< a stress is NaN or infinite
  kSigma1BelowSigma3,         ///< a state with sigma_1 < sigma_3 (columns swapped?)
  kEqualConfiningPressures,   ///< all sigma_3 equal (t_on_s: all s equal): no slope
  kFrictionAngleNotPositive,  ///< b <= 1 (or b' <= 0): phi <= 0
  kFrictionAngleNot90OrLess,  ///< b' >= 1 in the (s, t) fit: sin phi >= 1
  kNegativeCohesion,          ///< a < 0 and options.reject_negative_cohesion
};
/// "success", "too_few_points", ... (the JSON spelling).
const char* to_string(MohrCoulombStatus status);

struct MohrCoulombOptions {
  /// The fit whose c and phi are the envelope's (the other one is reported beside it).
  /// Default: the paper's sigma_1-on-sigma_3 regression.
  MohrCoulombFitMethod primary_method = MohrCoulombFitMethod::kSigma1OnSigma3;
  /// [-] The confining pressures count as all equal when max(sigma_3) - min(sigma_3) <=
  /// this times max|sigma_3| (and when they are exactly equal). Default 1e-9. Must be in [0, 1).
  double equal_pressure_tolerance = 1e-9;
  /// A negative intercept (cohesion c < 0) is reported with negative_cohesion = true and a
  /// warning (default, false); true makes it a failure (status kNegativeCohesion).
  bool reject_negative_cohesion = false;

  bool IsValid(std::string* error) const;
};

/// One regression and the c, phi it implies. Fields are NaN when `status` is a data error
/// found before the regression; the standard errors are 0 when !has_standard_errors.
struct MohrCoulombFit {
  MohrCoulombFitMethod method = MohrCoulombFitMethod::kSigma1OnSigma3;
  MohrCoulombStatus status = MohrCoulombStatus::kTooFewPoints;
  std::string message;  ///< why it failed; empty on success
  std::string warning;  ///< e.g. negative cohesion; empty when none

  double cohesion = kUndefined;            ///< [Pa] c
  double friction_angle_deg = kUndefined;  ///< [deg] phi
  double r_squared = kUndefined;           ///< [-] coefficient of determination of the regression
  bool has_standard_errors = false;        ///< false with exactly two states (no residual dof)
  double cohesion_std_error = 0.0;         ///< [Pa] first-order standard error of c
  double friction_angle_std_error_deg = 0.0;  ///< [deg] first-order standard error of phi

  double intercept = kUndefined;            ///< [Pa] a (sigma1_on_sigma3) or a' (t_on_s)
  double slope = kUndefined;                ///< [-] b or b'
  double intercept_std_error = 0.0;         ///< [Pa]
  double slope_std_error = 0.0;             ///< [-]
  double intercept_slope_covariance = 0.0;  ///< [Pa] cov(a, b)
  double residual_std_error = 0.0;          ///< [Pa] sqrt(SSE / (n - 2)) of the regression
  int points = 0;                           ///< states used
  bool negative_cohesion = false;           ///< c < 0 (flagged; a failure only on request)

  bool ok() const { return status == MohrCoulombStatus::kSuccess; }
};

/// The envelope: the primary fit's values at the top (the keys other tools read: cohesion,
/// friction_angle_deg, r_squared), and both fits in full.
struct MohrCoulombEnvelope {
  MohrCoulombStatus status = MohrCoulombStatus::kTooFewPoints;  ///< of the primary fit
  std::string message;  ///< why the primary fit failed; empty on success
  std::string warning;  ///< primary fit's warning (negative cohesion)
  MohrCoulombFitMethod method = MohrCoulombFitMethod::kSigma1OnSigma3;  ///< the primary fit

  // Copies of the primary fit's values (see MohrCoulombFit for units).
  double cohesion = kUndefined;            ///< [Pa]
  double friction_angle_deg = kUndefined;  ///< [deg]
  double r_squared = kUndefined;           ///< [-]
  bool has_standard_errors = false;
  double cohesion_std_error = 0.0;            ///< [Pa]
  double friction_angle_std_error_deg = 0.0;  ///< [deg]
  double intercept = kUndefined;              ///< [Pa] a or a'
  double slope = kUndefined;                  ///< [-] b or b'
  int points = 0;
  bool negative_cohesion = false;

  MohrCoulombFit sigma1_on_sigma3;  ///< fit A, always attempted
  MohrCoulombFit t_on_s;            ///< fit B, always attempted

  bool ok() const { return status == MohrCoulombStatus::kSuccess; }
  /// A few lines for a terminal: c [MPa], phi, R^2, standard errors, both fits.
  std::string BriefReport() const;
};

/// Least-squares sigma_1 = a + b sigma_3 (or t = a' + b' s) and c, phi from it.
/// Input: any set of failure states [Pa] (peaks, residuals, ...), in any order. Never throws
/// for bad data: the status and message say what is wrong.
MohrCoulombFit fit_mohr_coulomb_sigma1_on_sigma3(const std::vector<FailureState>& states,
                                                 const MohrCoulombOptions& options = {});
MohrCoulombFit fit_mohr_coulomb_t_on_s(const std::vector<FailureState>& states,
                                       const MohrCoulombOptions& options = {});
/// Both fits; the primary one (options.primary_method) fills the top-level fields.
MohrCoulombEnvelope fit_mohr_coulomb(const std::vector<FailureState>& states,
                                     const MohrCoulombOptions& options = {});

/// The strengths of one specimen: peak and residual (e.g. at 20 % axial strain).
struct StrengthTestResult {
  double sigma3 = 0.0;           ///< [Pa] confining pressure
  double peak_sigma1 = 0.0;      ///< [Pa] sigma_1 at the peak of the deviatoric stress
  double residual_sigma1 = 0.0;  ///< [Pa] sigma_1 at the residual (end of the test)
};
struct PeakAndResidualEnvelopes {
  MohrCoulombEnvelope peak;
  MohrCoulombEnvelope residual;
  bool ok() const { return peak.ok() && residual.ok(); }
};
/// The peak envelope from (sigma3, peak_sigma1) and the residual one from (sigma3,
/// residual_sigma1); each reports its own errors.
PeakAndResidualEnvelopes fit_peak_and_residual(const std::vector<StrengthTestResult>& tests,
                                               const MohrCoulombOptions& options = {});

/// JSON object of an envelope, SI units: cohesion [Pa], friction_angle_deg, r_squared,
/// has_standard_errors, cohesion_std_error [Pa], friction_angle_std_error_deg, intercept [Pa],
/// slope [-], method, points, negative_cohesion, status, message, warning, and the two fits
/// "sigma1_on_sigma3" and "t_on_s" (each with the keys of to_json(MohrCoulombFit)). Values
/// that are not defined (a failed fit, standard errors with two states) are null.
nlohmann::ordered_json to_json(const MohrCoulombEnvelope& envelope);
/// method, status, message, warning, cohesion, friction_angle_deg, r_squared,
/// has_standard_errors, cohesion_std_error, friction_angle_std_error_deg, intercept, slope,
/// intercept_std_error, slope_std_error, intercept_slope_covariance, residual_std_error,
/// points, negative_cohesion.
nlohmann::ordered_json to_json(const MohrCoulombFit& fit);

/// Mohr circle of a failure state: centre s = (sigma_1 + sigma_3)/2 [Pa] on the normal-stress
/// axis, radius t = (sigma_1 - sigma_3)/2 [Pa].
struct MohrCircle {
  double centre = 0.0;  ///< [Pa]
  double radius = 0.0;  ///< [Pa]
};
MohrCircle mohr_circle(const FailureState& state);
std::vector<MohrCircle> mohr_circles(const std::vector<FailureState>& states);

/// The envelope line tau = c + sigma tan(phi) [Pa] at normal stress sigma [Pa].
double envelope_shear_stress(double cohesion, double friction_angle_deg, double normal_stress);

/// A point (sigma, tau) of a Mohr diagram [Pa].
struct MohrPoint {
  double normal_stress = 0.0;  ///< [Pa] sigma, compression positive
  double shear_stress = 0.0;   ///< [Pa] tau
};
/// Where a circle touches a line of angle phi tangent to it: sigma = s - t sin(phi),
/// tau = t cos(phi). On the envelope exactly when the state lies on it.
MohrPoint tangent_point(const MohrCircle& circle, double friction_angle_deg);

/// Everything a Mohr-diagram plot needs: the circles, the envelope line sampled at `samples`
/// (>= 2) evenly spaced normal stresses from 0 to the right end of the largest circle, and
/// the tangent point on each circle. Line and tangent points are empty when !envelope.ok().
struct MohrDiagram {
  std::vector<MohrCircle> circles;
  std::vector<MohrPoint> tangent_points;
  std::vector<MohrPoint> envelope_line;
};
MohrDiagram mohr_diagram(const std::vector<FailureState>& states,
                         const MohrCoulombEnvelope& envelope, int samples = 2);

}  // namespace demcal::calibration
