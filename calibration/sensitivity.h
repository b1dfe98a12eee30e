// Sensitivity of macroscopic observables (cohesion, friction angle, moduli, ...) to the
// micro-parameters of a calibration, and whether the targets can identify those parameters.
// It answers "which parameters matter for which target" before an expensive search, and
// "which parameters (or combinations) do the targets leave free" after one.
//
// Everything works in the unit cube of a parameter space (parameter_space.h) and evaluates
// through a UnitBatch (batch.h): a design is sent in one batch call, so the caller may run its
// points in parallel. Outputs are whatever the batch returns (observables or residuals), one
// vector per point; std::nullopt is a failed evaluation and a non-finite entry is a missing
// output of an otherwise successful one.
//
// 1. One-at-a-time (OAT) sweeps (oat_design): for each parameter j, `levels` values
//    u_j = l / (levels - 1), l = 0 .. levels - 1 (0 and 1 included), the other coordinates at
//    the centre (the calibration's start point in unit coordinates).
// 2. Morris elementary effects (morris_design, morris_statistics; Morris 1991, Technometrics
//    33(2) 161-174; mu* of Campolongo, Cariboni & Saltelli 2007, Environ. Model. Softw. 22
//    1509-1518): r trajectories on a p-level grid {0, 1/(p-1), ..., 1}, each of n + 1 points
//    that change one coordinate at a time, in a random order and a random direction, by
//    Delta = p / (2 (p - 1)) (even p, the usual choice; for odd p, Delta = floor(p/2)/(p - 1)
//    so that every point stays on the grid). The elementary effect of step k is
//    EE = (y(x_{k+1}) - y(x_k)) / (u_{k+1,j} - u_{k,j}) [output unit per unit of u]; per
//    (parameter, output) mu = mean EE, mu* = mean |EE|, sigma = sample standard deviation
//    of EE (divisor count - 1; NaN for fewer than 2 effects). A step with a failed evaluation
//    at either end is skipped and counted; a non-finite output skips that output only.
//    mu*_normalised = mu* / scale_k, scale_k the caller's per-output scale (a target
//    tolerance) or else the standard deviation of output k over all successful runs, so that
//    outputs in different units compare on one tornado plot.
//    Optionally (candidate_trajectories > trajectories), the r trajectories are chosen out of
//    a larger random set to be spread out (Campolongo et al. 2007: maximise the sum of squared
//    pairwise trajectory distances), by a greedy removal of the least distant trajectory one at
//    a time (the exhaustive search of the paper is combinatorial; cf. Ruano et al. 2012).
//    Determinism: a design depends only on (n, levels, trajectories, candidates, seed); the
//    draws are explicit from std::mt19937_64 (no std::uniform_*_distribution, whose output is
//    implementation-defined).
// 3. run_sensitivity: both designs, exact duplicate points evaluated once (within a design and
//    across the two), statistics, failure counts and wall times.
// 4. Identifiability (identifiability): from J = d r / d u (residuals normalised by their target
//    tolerances, so |r| < 1 is a hit) via the SVD. Linearised, the points consistent with the
//    targets at 1 sigma have the covariance C = (J^T J)^+ = sum_{i < rank} v_i v_i^T / s_i^2;
//    the half-width of parameter j is sqrt(C_jj) [unit-cube units], or +infinity when e_j has
//    a component in the null space (the targets do not bound it at all). jacobian_from_oat
//    and jacobian_design / jacobian_from_design give J.
// 5. CSV files (units in the headers, numbers in shortest round-trip form): oat.csv,
//    morris.csv, morris_runs.csv, identifiability.csv, singular_values.csv; drawn by
//    reports/calibration/plot_sensitivity.py.
//
// Usage:
//   SensitivityOptions o;              // o.output_scales = target tolerances, if any
//   const SensitivityResult s = run_sensitivity(batch, outputs, space.to_unit(start), o);
//   write_sensitivity_csvs(dir, s, sensitivity_columns(space, observable_columns));
//   const JacobianEstimate j = jacobian_from_oat(s.oat, s.oat_values, s.output_count, tolerances);
//   const Identifiability id = identifiability(j.jacobian);
//
// Failures: bad options or inputs give a result whose status says so (never a throw); a batch
// that returns the wrong number of values is a failed result; an exception thrown by the batch
// propagates (that is how a caller aborts). The CSV functions throw std::invalid_argument for
// labels that do not match the result and std::runtime_error when a file cannot be written.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "calibration/batch.h"
#include "calibration/evaluation_log.h"
#include "calibration/parameter_space.h"

namespace demcal::calibration {

/// The values of a batch, one entry per point of a design (nullopt = failed evaluation).
using BatchValues = std::vector<std::optional<std::vector<double>>>;

struct SensitivityOptions {
  bool run_oat = true;             ///< run the OAT sweeps
  bool run_morris = true;          ///< run the Morris trajectories
  int oat_levels = 5;              ///< OAT points per parameter, >= 2 (0 and 1 included) [-]
  int morris_levels = 4;           ///< Morris grid levels p, >= 2 (even recommended) [-]
  int trajectories = 4;            ///< Morris trajectories r, >= 1 [-]
  /// Campolongo selection: draw this many candidate trajectories and keep the `trajectories`
  /// most spread out; 0 = off (every drawn trajectory is used). Else >= trajectories and
  /// <= 1000 (the selection costs O(candidates^2 n^3)).
  int candidate_trajectories = 0;
  uint64_t seed = 1;               ///< of the Morris design
  /// Per-output scales for mu*_normalised [unit of the output], > 0 (target tolerances);
  /// empty = the standard deviation of each output over all successful runs.
  std::vector<double> output_scales;
  bool IsValid(std::string* error) const;
};

/// OAT sweeps: point (parameter j, level l) is points[index(j, l)] = centre with u_j = u[l].
struct OatDesign {
  UnitPoint centre;
  std::vector<double> level_u;    ///< u of each level: l / (levels - 1), exactly 0 and 1 at the ends
  std::vector<UnitPoint> points;  ///< parameter-major, size n * levels
  int parameters() const { return static_cast<int>(centre.size()); }
  int levels() const { return static_cast<int>(level_u.size()); }
  int index(int parameter, int level) const { return parameter * levels() + level; }
};
/// The OAT design around `centre` (entries in [0, 1]); `levels` >= 2.
OatDesign oat_design(const UnitPoint& centre, int levels);

/// One Morris trajectory: points[k + 1] differs from points[k] in coordinate changed[k] only.
struct MorrisTrajectory {
  std::vector<UnitPoint> points;  ///< n + 1 points on the grid
  std::vector<int> changed;       ///< n parameter indices, a permutation of 0 .. n - 1
};

struct MorrisDesign {
  int parameters = 0;
  int levels = 0;                 ///< grid levels p
  double delta = 0.0;             ///< the step [-]
  int candidates = 0;             ///< trajectories drawn before the selection (= size() when off)
  std::vector<MorrisTrajectory> trajectories;
  /// Every point, trajectory-major: trajectory t, step k is at index(t, k).
  std::vector<UnitPoint> points() const;
  int index(int trajectory, int step) const { return trajectory * (parameters + 1) + step; }
};
/// The Morris design of options.morris_levels, trajectories, candidate_trajectories and seed
/// (options must be valid) for `parameters` >= 1 parameters.
MorrisDesign morris_design(int parameters, const SensitivityOptions& options);

/// The spread of a set of trajectories (Campolongo et al. 2007): the sum over pairs (a, b) of
/// d_ab^2, d_ab = sum over point pairs of their Euclidean distance.
double trajectory_spread(const std::vector<MorrisTrajectory>& trajectories);

/// The statistics of one (parameter, output) pair; effects in output units per unit of u.
struct ElementaryEffects {
  double mu = 0.0;                 ///< mean EE [output unit]
  double mu_star = 0.0;            ///< mean |EE| [output unit]
  double sigma = 0.0;              ///< sample standard deviation of EE [output unit]
  double mu_star_normalised = 0.0; ///< mu* / output scale [-]
  int effects = 0;                 ///< effects used
  int skipped = 0;                 ///< effects skipped (a failed or non-finite end)
};

struct MorrisStatistics {
  int parameters = 0;
  int outputs = 0;
  std::vector<double> output_scales;     ///< [unit of the output] used for mu*_normalised
  std::vector<ElementaryEffects> effects;  ///< parameter-major: at(j, k)
  const ElementaryEffects& at(int parameter, int output) const { return effects[parameter * outputs + output]; }
};

/// The standard deviation (divisor count - 1) of each output over the successful entries with
/// a finite value; NaN for fewer than 2 such entries.
std::vector<double> output_standard_deviations(const BatchValues& values, int output_count);

/// The elementary-effect statistics of a Morris design from its values (index(t, k) order). An
/// entry with a value vector of the wrong length counts as failed. `output_scales` empty = the
/// standard deviations over `values`. mu*_normalised is NaN when the scale is not finite and
/// > 0 (0 when mu* is 0); mu, mu* are NaN without effects.
MorrisStatistics morris_statistics(const MorrisDesign& design, const BatchValues& values, int output_count,
                                   const std::vector<double>& output_scales);

enum class SensitivityStatus {
  kSuccess,  ///< every evaluation succeeded
  kPartial,  ///< some evaluations failed; the statistics use the others
  kFailed,   ///< invalid input, a malformed batch answer, or no successful evaluation
};
/// "success" / "partial" / "failed".
const char* to_string(SensitivityStatus status);

struct SensitivityResult {
  SensitivityStatus status = SensitivityStatus::kFailed;
  std::string message;
  int output_count = 0;
  OatDesign oat;                   ///< empty when not run
  BatchValues oat_values;          ///< per oat.points
  MorrisDesign morris;             ///< empty when not run
  BatchValues morris_values;       ///< per morris.points()
  MorrisStatistics statistics;
  std::vector<double> output_scales;  ///< [unit of the output] used for the normalisation
  bool scales_from_caller = false;    ///< output_scales were given (else standard deviations)
  int design_points = 0;           ///< points of both designs, duplicates included
  int evaluations = 0;             ///< distinct points sent to the batch
  int failed_evaluations = 0;      ///< distinct points that failed (or had a wrong length)
  int oat_failures = 0;            ///< OAT design points without values
  int morris_failures = 0;         ///< Morris design points without values
  double oat_wall_time_s = 0.0;    ///< [s] the OAT batch call
  double morris_wall_time_s = 0.0; ///< [s] the Morris batch call
  double wall_time_s = 0.0;        ///< [s] the whole analysis
  bool ok() const { return status != SensitivityStatus::kFailed; }
  /// A few lines: status, counts, times, and per output the parameters by mu*.
  std::string BriefReport() const;
};

/// OAT and Morris analysis of `outputs` (each value vector of length output_count >= 1) around
/// `centre` (entries in [0, 1]). Each design is one batch call (the Morris call skips when
/// every point is known); a point repeated within or across the designs is sent once.
SensitivityResult run_sensitivity(const UnitBatch& outputs, int output_count, UnitPoint centre,
                                  const SensitivityOptions& options);

/// A Jacobian d y / d u (or d r / d u) [output unit per unit of u], rows = outputs, columns =
/// parameters; NaN where no difference could be formed.
struct JacobianEstimate {
  bool ok = false;                 ///< every entry is finite
  std::string message;
  Eigen::MatrixXd jacobian;
  int one_sided = 0;               ///< entries from a one-sided difference
  int missing = 0;                 ///< NaN entries
};

/// J at the OAT centre: for each (output, parameter) the secant between the nearest successful
/// levels below and above the centre (a central difference when the centre is a level), else a
/// one-sided difference using the centre level, else the two successful levels nearest to the
/// centre on one side. Each row is divided by output_scales[k] when given (tolerances: then J
/// is d r / d u of normalised residuals).
JacobianEstimate jacobian_from_oat(const OatDesign& design, const BatchValues& values, int output_count,
                                   const std::vector<double>& output_scales = {});

/// The 2n points of central differences at `centre`: points[2 j] = centre + h e_j and
/// points[2 j + 1] = centre - h e_j, each clamped into [0, 1] (the steps then are unequal).
struct JacobianDesign {
  UnitPoint centre;
  double step = 0.0;               ///< h [-]
  std::vector<UnitPoint> points;
};
/// `step` in (0, 0.5]; throws std::invalid_argument otherwise or for a centre outside [0, 1].
JacobianDesign jacobian_design(const UnitPoint& centre, double step);
/// J from the values of a jacobian_design (same order). When one side failed and
/// `centre_value` is given, the other side and the centre make a one-sided difference.
JacobianEstimate jacobian_from_design(const JacobianDesign& design, const BatchValues& values, int output_count,
                                      const std::vector<double>& output_scales = {},
                                      const std::optional<std::vector<double>>& centre_value = std::nullopt);

struct IdentifiabilityOptions {
  /// Singular values <= rank_tolerance * s_max count as zero (rank, null space) [-], in [0, 1).
  double rank_tolerance = 1e-8;
  /// A parameter is constrained when its 1-sigma half-width is below this [unit-cube units]:
  /// 0.25 means the targets pin it to within a quarter of its range either side, i.e. to at
  /// most half its range at 1 sigma. In (0, inf).
  double constrained_half_width = 0.25;
  /// A parameter whose null-space share exceeds this has an infinite half-width [-], in [0, 1).
  double null_share_tolerance = 1e-10;
  bool IsValid(std::string* error) const;
};

struct ParameterIdentifiability {
  double half_width_unit = 0.0;  ///< 1-sigma half-width [unit-cube units]; +inf when unbounded
  bool constrained = false;      ///< half_width_unit < options.constrained_half_width
  /// ||P_null e_j||^2 in [0, 1]: how much of the parameter the targets leave free (the shares
  /// of all parameters add up to n - rank).
  double null_space_share = 0.0;
};

struct Identifiability {
  bool ok = false;                        ///< J was usable (finite, n >= 1)
  std::string message;                    ///< a summary; names the unconstrained combinations
  int outputs = 0;                        ///< m, rows of J
  int parameters = 0;                     ///< n, columns of J
  std::vector<double> singular_values;    ///< min(m, n), descending
  /// s_max / s_n, s_n the n-th singular value (0 when m < n): +inf when rank < n.
  double condition_number = 0.0;
  int rank = 0;                           ///< singular values > rank_tolerance * s_max
  Eigen::MatrixXd right_singular_vectors; ///< n x n, column i = v_i; columns >= rank span the null space
  Eigen::MatrixXd covariance;             ///< (J^T J)^+ on the identified subspace [unit-cube units^2]
  /// Unit vectors spanning the null space (the unconstrained combinations of unit-cube moves),
  /// each with its largest-magnitude component positive.
  std::vector<Eigen::VectorXd> null_space;
  std::vector<ParameterIdentifiability> parameter;  ///< n entries
};

/// Identifiability of the parameters from J (m x n, d r / d u of residuals normalised by their
/// tolerances). Works for any m >= 0, n >= 1; a non-finite J or invalid options give ok = false.
Identifiability identifiability(const Eigen::MatrixXd& jacobian, const IdentifiabilityOptions& options = {});

/// A direction of the unit cube as text, e.g. "0.894 u[bonds.tensile_strength] - 0.447
/// u[contact.friction]" (components below 1e-3 of the largest left out). Falls back to p0, p1,
/// ... when `names` is too short.
std::string describe_direction(const Eigen::VectorXd& direction, const std::vector<std::string>& names);

/// Labels of the CSV files.
struct SensitivityColumns {
  std::vector<LogColumn> parameters;  ///< name and unit of each parameter (space order)
  std::vector<LogColumn> outputs;     ///< name and unit of each output (batch order)
  /// Unit cube -> physical parameter values (ParameterSpace::from_unit); empty = the unit
  /// coordinates themselves.
  std::function<std::vector<double>(const UnitPoint&)> to_physical;
};
/// Columns of a parameter space (names, units of material_parameter_names(), from_unit).
SensitivityColumns sensitivity_columns(const ParameterSpace& space, std::vector<LogColumn> outputs);

/// oat.csv: parameter,parameter_unit,level[-],u[-],value[parameter_unit],status,<output>[unit]...
/// (one row per design point; value is the parameter's physical value in parameter_unit;
/// status "ok" or "failed", failed outputs "nan").
std::string oat_csv(const SensitivityResult& result, const SensitivityColumns& columns);
/// morris.csv: parameter,output,output_unit,mu[output_unit],mu_star[output_unit],
/// sigma[output_unit],mu_star_normalised[-],effects[-],skipped[-] (effects per unit of u).
std::string morris_csv(const SensitivityResult& result, const SensitivityColumns& columns);
/// morris_runs.csv: trajectory[-],step[-],changed,u_<parameter>[-]...,<parameter>[unit]...,
/// status,<output>[unit]... (changed: the parameter moved to reach this point; empty at step 0).
std::string morris_runs_csv(const SensitivityResult& result, const SensitivityColumns& columns);
/// identifiability.csv: parameter,parameter_unit,centre_u[-],centre[parameter_unit],
/// half_width_unit[-],half_width[parameter_unit],constrained,null_space_share[-]. half_width is
/// the unit-cube half-width times d value / d u at the centre (linearised; inf when unbounded).
std::string identifiability_csv(const Identifiability& id, const UnitPoint& centre, const SensitivityColumns& columns);
/// singular_values.csv: index[-],singular_value[-],identified,v_<parameter>[-]... (one row per
/// right singular vector; rows beyond min(m, n) have singular value 0).
std::string singular_values_csv(const Identifiability& id, const SensitivityColumns& columns);

/// Writes oat.csv (when OAT ran), morris.csv and morris_runs.csv (when Morris ran) into `dir`
/// (created), atomically.
void write_sensitivity_csvs(const std::filesystem::path& dir, const SensitivityResult& result,
                            const SensitivityColumns& columns);
/// Writes identifiability.csv and singular_values.csv into `dir` (created), atomically.
void write_identifiability_csvs(const std::filesystem::path& dir, const Identifiability& id, const UnitPoint& centre,
                                const SensitivityColumns& columns);

}  // namespace demcal::calibration
