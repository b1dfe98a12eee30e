// The biaxial compression test as a library call: a protocol that takes a material and a
// specimen and returns the stress-strain curve, its summary values and a run summary. It
// never throws or exits for a run that fails (unstable, servo failure, step limit) nor for
// invalid input: the summary says so. The calibration calls it thousands of times.
//
// Procedure (Li et al. 2022 as far as known, brief section 7; PFC practice otherwise):
//   1. World from the specimen: the particles (their positions and radii are the
//      specimen's; contact law, density, damping and mass model the material's; friction
//      0), four rigid
//      line walls on the specimen's box (box_walls.h), wall friction options.wall_friction.
//   2. Bonds between touching particles by the material's bond rule, then the working
//      friction (options.bond_after_confinement moves this after step 3).
//      With the membrane boundary (options.boundary, membrane.h) the lateral walls are moved
//      out of the way (twice the larger box side beyond the sides), the platens reach the
//      larger box side beyond each side, and a chain of discs on each side carries sigma_3 as
//      a pressure.
//   3. Confinement: the four walls (membrane: the two platens, with the membranes' pressure)
//      servo to sigma_3 until every wall stress is within
//      confinement_tolerance and the unbalanced force ratio below quasi_static_ratio.
//   4. Loading: the platens (bottom and top walls) move towards each other at constant speed,
//      each at strain_rate x H0 / 2 (H0 = height at the start of loading); the lateral walls
//      servo to sigma_3. Until max_axial_strain, or (post_peak_stop_fraction > 0) until the
//      deviator has fallen below that fraction of the peak, at least post_peak_min_strain
//      beyond the strain at the peak.
//
// Measurements (compression positive; t = the stress thickness, reported as thickness_m):
//   sigma_1 = (sigma_bottom + sigma_top) / 2, sigma_wall = platen force / (W t)
//   sigma_3 = (sigma_left + sigma_right) / 2, sigma_wall = lateral force / (H t)
//     (membrane: the x-resultant of the contact forces on a side's discs / (H t), and the
//     width W is the mean width between the membranes, membrane.h)
//   axial strain eps_a = (H0 - H) / H0, lateral strain eps_l = (W0 - W) / W0,
//   volumetric strain eps_v = (A0 - A) / A0 with A = W H (area change), all from the walls;
//   deviator q = sigma_1 - sigma_3.
// The thickness t is the material's (ThicknessRule::kGiven) or the brief's formula on the
// specimen (kPacking: (4/3) (sum r^3 / sum r^2) phi_2D of the specimen as built), fixed for
// the whole test.
//
// Averaging: the wall stresses of a single step carry the elastic vibrations of the specimen
// (period of the order of 2 H / c, some 10 s at the defaults), excited by every burst of
// bond failures after the peak. The peak, the post-peak stop and the servo deviation are
// therefore taken on means over consecutive windows of averaging_steps steps (default 100
// = 5 s), and every row of the curve is a mean over its output interval. The worst
// single-step deviation is reported beside (worst_servo_deviation_instantaneous).
//
// Results:
//   peak deviator q_peak and the axial strain at the peak (the largest window mean; a
//     loading shorter than one window has one, partial window);
//   residual deviator: the mean deviator of the curve rows in the last 10 % of the axial
//     strain reached (eps_a >= 0.9 eps_end), i.e. between 18 % and 20 % for a full test
//     (the last row when no row lies there: a loading of a few output intervals);
//   Young's modulus E: secant at half the peak, E = q_50 / eps_a,50, with eps_a,50 the axial
//     strain (linearly interpolated between rows) where q first reaches q_peak / 2;
//   Poisson's ratio nu = -eps_l,50 / eps_a,50, the lateral strain at the same point.
//   In 2D these are the in-plane moduli of the biaxial (plane) specimen, E = d sigma_1 /
//   d eps_a at constant sigma_3 and nu = -d eps_l / d eps_a; if the disc assembly is read as
//   a plane-strain slice, the 3D moduli follow from E_2D = E / (1 - nu^2) and
//   nu_2D = nu / (1 - nu).
//   Worst servo deviation: max over the loading windows of |mean sigma_3 / target - 1|.
//
// Termination:
//   kConverged: reached max_axial_strain (or the post-peak stop) with the servo within
//     servo_tolerance throughout;
//   kServoFailed: the confinement did not settle within max_confinement_steps, or sigma_3
//     deviated by more than servo_abort_deviation (the run stops), or the worst deviation of
//     a complete run exceeded servo_tolerance (the curve is complete but not valid);
//   kUnstable: the World went unstable or lost a particle (message from the World), or dt
//     exceeded max_dt_ratio x the critical step after dt_retries reruns at smaller steps
//     (a test stopped by that guard is first rerun from the start at dt x dt_retry_factor;
//     the summary counts the reruns);
//   kMaxSteps: options.max_steps reached before the end of the loading;
//   kInvalidInput: invalid options, material or specimen (nothing was run).
#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "experiments/material/dem_material.h"
#include "experiments/biaxial/membrane.h"
#include "experiments/biaxial/servo.h"
#include "experiments/biaxial/specimen.h"

namespace demcal::biaxial {

struct BiaxialOptions {
  double confining_pressure = 10.0e6;  ///< sigma_3 [Pa], > 0
  double strain_rate = 2.0e-5;         ///< axial strain rate [1/s] (the prototype's)
  double max_axial_strain = 0.2;       ///< end of the loading [-]
  /// Stop once, after the peak, the deviator has fallen below this fraction of the peak
  /// [-]; 0 = off (run to max_axial_strain). In [0, 1).
  double post_peak_stop_fraction = 0.0;
  /// The post-peak stop needs at least this axial strain beyond the strain at the peak [-]
  /// (default 0.005): without it the noise of the first windows of the loading (q near 0)
  /// looks like a peak followed by a drop.
  double post_peak_min_strain = 0.005;
  int output_every = 100;              ///< steps between two rows of the curve
  /// Window [steps] of the wall-stress means that define the peak, the post-peak stop and
  /// the servo deviation (see the file comment). Default 100 (5 s at dt = 0.05 s).
  int averaging_steps = 100;
  double dt = 0.05;                    ///< [s] (the paper's); 0 = dt_safety x critical
  double dt_safety = 0.0;              ///< [-] with dt = 0: dt re-evaluated every 1000 steps
  /// Largest dt / World::critical_time_step() allowed during the loading (checked at its start
  /// and every 1000 steps; beyond it the test ends kUnstable) [-]. Default 1.3, measured
  /// (reports/biaxial/README.md): on the paper's material dt = 0.075 s at ratios of 1.5-1.6
  /// gave peaks 7-30 % low while every test looked converged; up to 1.27 the peaks matched
  /// those at dt = 0.025 s within 1 %. The estimate is conservative, so ratios above 1 are
  /// stable; the paper's dt = 0.05 s stays below 1.3 up to 200 MPa at the start of loading.
  double max_dt_ratio = 1.3;
  /// Reruns of a test that the time-step guard stopped (max_dt_ratio exceeded at the start of
  /// or during the loading, or the membrane's spring step), each from the start with dt (with
  /// dt = 0: dt_safety) times dt_retry_factor. The summary records them (dt_reruns, the dt
  /// asked for, the message of each stop); total_time_s includes them. 0 = off: the test
  /// ends kUnstable at the guard, as before. Default 2 (down to 0.49 dt).
  int dt_retries = 2;
  double dt_retry_factor = 0.7;        ///< [-], in (0, 1)
  /// OpenMP threads; 0 = the OpenMP default. Default 1: a specimen of a few thousand
  /// particles runs no faster on two threads (measured), so a calibration gains more from
  /// running tests side by side, one thread each.
  int threads = 1;
  int64_t max_steps = 0;               ///< confinement + loading steps; 0 = no limit
  int64_t max_confinement_steps = 200000;
  double confinement_tolerance = 0.01; ///< every wall within this of sigma_3 [-]
  double quasi_static_ratio = 1e-3;    ///< unbalanced force ratio to end the confinement [-]
  int check_every = 100;               ///< [steps] between confinement checks
  double servo_tolerance = 0.01;       ///< worst allowed |sigma_3 / target - 1| [-]
  double servo_abort_deviation = 0.1;  ///< the run stops beyond this deviation [-]
  double wall_friction = 0.0;          ///< friction of platens and lateral walls [-]
  /// Gravity along -y [m/s^2], >= 0; default 0 (the biaxial tests of both papers as read).
  /// With gravity the platens carry different loads (bottom = top + the specimen's weight
  /// per width / t); sigma_1 stays their mean, i.e. the specimen's mean vertical stress, and
  /// the unbalanced force ratio includes m g; the bottom wall stays fixed during the
  /// confinement (the top one is servoed to sigma_3), as with the membrane. For a study of the sand paper's cohesion
  /// (reports/sand): its specimen's weight per width at t = 1 m is of the order of its
  /// stresses.
  double gravity = 0.0;
  bool bond_after_confinement = false; ///< bond at sigma_3 instead of at the specimen's stress
  /// WorldOptions::energy_growth_factor of the test [-]. A bond that fails in a quiet
  /// specimen releases up to C A (4.5e11 N for the paper's values) in one step, so the
  /// kinetic energy of a small specimen can jump by 1e3-1e4 within 100 steps without any
  /// numerical instability; the solver's default (1e4) then stops a sound run. A real
  /// instability grows without bound and is caught by this check and by the step-size and
  /// finiteness checks of the World. Default 1e8.
  double energy_growth_factor = 1e8;
  ServoOptions servo;
  /// The lateral boundary: rigid line walls servoed to sigma_3 (kRigid, the default and the
  /// paper's), or a flexible membrane of chained discs carrying sigma_3 as a pressure
  /// (kMembrane, membrane.h: the companion sand paper's and PFC's flexible boundary).
  enum class Boundary { kRigid, kMembrane };
  Boundary boundary = Boundary::kRigid;
  MembraneOptions membrane;  ///< used with Boundary::kMembrane

  bool IsValid(std::string* error) const;
};
/// "rigid" / "membrane".
const char* to_string(BiaxialOptions::Boundary boundary);

/// One row of the curve (units in the CSV header, see write_biaxial_csv). The wall
/// quantities (strains, stresses, width, height) are means over the steps since the previous
/// row; the counters and ratios are the values at `step`.
struct BiaxialRow {
  int64_t step = 0;               ///< loading step [-]
  double time = 0.0;              ///< since the start of loading [s]
  double axial_strain = 0.0;      ///< [-]
  double lateral_strain = 0.0;    ///< [-] (negative = expansion)
  double volumetric_strain = 0.0; ///< [-] area change (negative = dilation)
  double sigma1 = 0.0;            ///< [Pa]
  double sigma3 = 0.0;            ///< [Pa]
  double deviator = 0.0;          ///< [Pa]
  double width = 0.0, height = 0.0;  ///< [m]
  /// The two platens' stresses [Pa] (sigma1 is their mean; they differ by the specimen's
  /// weight with gravity). Not in the CSV.
  double sigma_bottom = 0.0, sigma_top = 0.0;
  int64_t bonds_intact = 0;
  int64_t bonds_broken_tension = 0;
  int64_t bonds_broken_shear = 0;
  double inertial_number = 0.0;        ///< [-] strain_rate d_mean sqrt(rho / p), p = mean stress
  double kinetic_energy_ratio = 0.0;   ///< [-] kinetic / elastic energy
  double unbalanced_force_ratio = 0.0; ///< [-]
};

struct BiaxialSummary {
  enum Termination { kConverged, kUnstable, kServoFailed, kMaxSteps, kInvalidInput };
  Termination termination = kInvalidInput;
  std::string message;

  int particles = 0;
  int threads = 0;
  int64_t bonds_created = 0;
  int membrane_discs = 0;              ///< discs of the two membranes (0: rigid walls)
  int64_t bonds_broken_tension = 0;
  int64_t bonds_broken_shear = 0;
  int64_t confinement_steps = 0;
  int64_t loading_steps = 0;
  double dt_s = 0.0;
  double dt_critical_s = 0.0;          ///< World::critical_time_step() at the start of loading
  double max_dt_ratio = 0.0;           ///< largest dt / critical step seen during the loading [-]
  bool dt_guard = false;               ///< this run ended at the time-step guard
  int dt_reruns = 0;                   ///< reruns at a smaller dt (BiaxialOptions::dt_retries)
  double dt_requested_s = 0.0;         ///< dt of the first run [s] (dt_s: of the last)
  double thickness_m = 0.0;            ///< stress thickness t
  double setup_time_s = 0.0;           ///< World, bonds
  double confinement_time_s = 0.0;
  double loading_time_s = 0.0;
  double total_time_s = 0.0;
  double particle_steps_per_second = 0.0;  ///< particles x steps / (confinement + loading time)

  bool ok() const { return termination == kConverged; }
  std::string BriefReport() const;
};
const char* to_string(BiaxialSummary::Termination t);

struct BiaxialResult {
  std::string material;            ///< DemMaterial::name
  double confining_pressure = 0.0; ///< target sigma_3 [Pa]
  double thickness = 0.0;          ///< stress thickness t [m]
  double packing = 0.0;            ///< phi_2D of the specimen [-]
  BoxGeometry start_box;           ///< at the start of loading [m]

  std::vector<BiaxialRow> rows;

  double peak_deviator = 0.0;          ///< [Pa]
  double axial_strain_at_peak = 0.0;   ///< [-]
  double peak_sigma1 = 0.0;            ///< sigma_1 at the peak [Pa]
  double peak_sigma3 = 0.0;            ///< measured sigma_3 at the peak [Pa]
  double residual_deviator = 0.0;      ///< [Pa] mean of the rows of the last 10 % of strain
  double youngs_modulus = 0.0;         ///< secant at q_peak / 2 [Pa]; NaN if not reached
  double poisson_ratio = 0.0;          ///< [-] at the same point; NaN if not reached
  double worst_servo_deviation = 0.0;  ///< max |sigma_3 / target - 1| of the window means [-]
  double axial_strain_at_worst_servo = 0.0;  ///< [-]
  double worst_servo_deviation_instantaneous = 0.0;  ///< the same over single steps [-]
  double final_axial_strain = 0.0;     ///< [-]

  BiaxialSummary summary;
  bool ok() const { return summary.ok(); }
};

/// Runs one test. Never throws (std::bad_alloc aside) and never exits.
BiaxialResult run_biaxial_test(const DemMaterial& material, const Specimen& specimen,
                               const BiaxialOptions& options);

/// Stress thickness [m] the test uses for this material and specimen (see the file comment).
double stress_thickness(const DemMaterial& material, const Specimen& specimen);

/// Writes the curve as CSV: '#' comment lines (material, sigma_3, thickness, termination),
/// then the header step[-],time[s],axial_strain[-],lateral_strain[-],volumetric_strain[-],
/// sigma1[Pa],sigma3[Pa],deviator[Pa],width[m],height[m],bonds_intact[-],
/// bonds_broken_tension[-],bonds_broken_shear[-],inertial_number[-],
/// kinetic_energy_ratio[-],unbalanced_force_ratio[-], one line per row.
void write_biaxial_csv(const BiaxialResult& result, std::ostream& out);
/// Throws std::runtime_error when the file cannot be written.
void write_biaxial_csv(const BiaxialResult& result, const std::filesystem::path& file);

}  // namespace demcal::biaxial
