// The angle-of-repose test, "repose", of the lab test family (lab_test.h): the collapse of a
// block of the granular material onto a horizontal base, and the slope of the heap it leaves.
//
// Why a collapsing block: it is deterministic (one seed, one packing, no particle source and
// no pouring rate to choose), and it is what the companion paper's DEM pile reads as: "about
// 10 cm long and 2.5 cm high" (Li et al. 2021, /work/shared/docs/li2021-sand.md; how their
// pile was formed is not said). A block of aspect ratio H0 / (W0 / 2) = 0.5 leaves a heap
// with two flanks at the angle at which the grains stop flowing (and, at high friction, a flat
// crest of undisturbed material between them); the flanks are fitted, the crest and the toe
// are not.
//
// Usage:
//   lab::ReposeOptions o;   // 10 cm x 2.5 cm block, g = 10 m/s^2, the material's friction
//   o.friction = 0.3;
//   const lab::LabResult r = lab::run_repose_test(material, o, 1);
//   if (r.ok()) use(r.properties.at("repose_angle_deg").value);
//
// Procedure:
//   1. Block: build_specimen (biaxial/specimen.h) of width x height (default 0.10 m x
//      0.025 m, the companion paper's pile) with the seed: a dense random packing compacted
//      isotropically, friction 0, at a small stress, by default half the weight stress
//      (weight_stress(): the vertical stress at the foot of the block under its own weight),
//      at dt = dt_safety x World::critical_time_step() (or the given dt).
//   2. Settling: a World with gravity (default 10 m/s^2 downward, the companion paper's), the
//      block's particles, a horizontal base (a line wall base_length long, default 3 W0,
//      centred under the block, friction base_friction) and two frictionless vertical side
//      walls at the sides of the compaction box (no lid), the working friction of the
//      material (or the friction given). The block settles under its weight until
//      quasi-static: the unbalanced force ratio with gravity (gravity_unbalanced_force_ratio)
//      below settle_quasi_static_ratio, or settle_max_steps (then the collapse starts
//      anyway: the run figures say so).
//   3. Collapse: both side walls are withdrawn at once (moved 10 base lengths outwards in one
//      step); the block slumps onto the base. Particles whose top falls below the base (off
//      its ends) are removed every check_every steps, as are particles that leave the
//      World's domain (LostParticlePolicy::kRemove); all are counted (run.particles_lost).
//   4. Rest: every check_every steps the rest ratio K / (M g d) (rest_ratio: the kinetic
//      energy over the energy of lifting the whole mass by one mean diameter) is taken. The
//      heap is at rest when, after min_collapse_time (default 2 sqrt(2 H0 / g), twice the
//      free-fall time of the block's height), the ratio stays below rest_energy_ratio
//      (default 1e-6: an rms speed of about 0.1 mm/s for the sand) for rest_window seconds.
//      Not at rest after max_collapse_time: kNotFinished.
//   5. Measurement (pure functions below): the free surface as the top of the particles in
//      bins of x (bin_width, default one largest diameter; per bin max(y + r) - base), the
//      deposit as the run of occupied bins around the highest one, and for each flank a
//      least-squares line (curve_fit.h) through the surface points of the flank whose height
//      lies between fit_low_fraction (15 %) and fit_high_fraction (85 %) of the heap height
//      (excluding the crest plateau and the toe); angle = atan(|slope|) per flank.
//
// Properties (LabResult::properties):
//   repose_angle_deg [deg]        mean of the two flank angles;
//   repose_angle_left_deg [deg]   atan(|slope|) of the left flank's line;
//   repose_angle_right_deg [deg]  the same of the right flank;
//   heap_height [m]               the highest surface point above the base;
//   heap_width [m]                the deposit's extent on the base (max(x + r) - min(x - r)
//                                 of the particles in its bins).
// Curve: the surface profile x[m], surface_height[m] (every bin over the base; 0 = empty).
// Tables: particles (lab_world.h particles_table: the heap at the end) and history (time[s],
// rest_ratio[-], particles[-] of every check of the collapse).
//
// Time step: dt = dt_safety x World::critical_time_step() (dt_safety 0.4, the companion
// paper's safety factor), evaluated for the preparation's stages, at the start of the settling
// and at the release; a given dt is used throughout. A time step so small that the collapse
// needs more than max_steps steps (an extreme contact stiffness) ends the test as kNotFinished
// with "time step limit", dt and the number of steps it would need in the message: before the
// block is built, from the critical step of a free smallest particle (an upper bound of the
// packing's), and again at the start of the settling and at the release.
//
// Damping: the material's. Local damping (PFC) acts on the whole force, gravity included, so it
// slows the fall of the grains (by 1 - alpha in free fall); the companion paper settles with
// local damping 0.4, the material's value.
//
// Bonds: never made. An angle of repose is a property of a granular material; a bonded material
// (DemMaterial::bonded) is tested as its unbonded grains, run.bonds_ignored is 1 and the
// message says so.
//
// Friction 0: frictionless grains on a base (a particle-base contact has the smaller of the two
// frictions) never come to rest: the heap keeps spreading and pours off the base's ends. The
// test then ends at max_collapse_time as kNotFinished, with the angle measured at that time
// in the seed's properties (not in the summary) and a note in the message.
//
// Status: kOk when the heap came to rest and every property is finite; kNotFinished when
// max_collapse_time or max_steps came first, at the time step limit, when every particle left
// the base, or when a flank could not be fitted (the message says which); kUnstable when the World went unstable; kSpecimenFailed when the block could not be
// built; kInvalidInput for invalid options or material or a block of fewer than min_particles
// particles (nothing run).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "experiments/biaxial/specimen.h"
#include "experiments/lab/curve_fit.h"
#include "experiments/lab/lab_test.h"
#include "solver/vec2.h"

namespace demcal {
class World;
}

namespace demcal::lab {

struct ReposeOptions {
  double width = 0.10;             ///< W0: width of the block before compaction [m], > 0
  double height = 0.025;           ///< H0: height of the block before compaction [m], > 0
  /// Compaction stress of the block [Pa], >= 0; 0 = half of weight_stress() (about 133 Pa for
  /// the companion paper's sand at the default size).
  double compaction_stress = 0.0;
  /// The rest of the preparation (biaxial/specimen.h: packing, expansion, servo, ...). Its
  /// width, height, compaction_stress, seed, threads, dt and dt_safety are replaced by this
  /// test's.
  biaxial::SpecimenOptions specimen;
  double gravity = 10.0;           ///< g [m/s^2], > 0, along -y (the companion paper's 10)
  /// Particle friction mu [-], >= 0; unset = the material's friction.
  std::optional<double> friction;
  /// Friction of the base [-], >= 0; unset = the particle friction used. A particle-base
  /// contact has min(particle friction, base friction) (the solver's mixing rule).
  std::optional<double> base_friction;
  double base_length = 0.0;        ///< length of the base [m], >= width; 0 = 3 x width
  double dt = 0.0;                 ///< time step [s], >= 0; 0 = dt_safety x critical step
  double dt_safety = 0.4;          ///< dt / critical time step when dt = 0 [-], in (0, 1]
  // Settling (step 2).
  double settle_quasi_static_ratio = 1e-3;  ///< gravity_unbalanced_force_ratio to end it [-], > 0
  int64_t settle_max_steps = 50000;         ///< settling step limit [steps], >= 0
  // Collapse and rest (steps 3 and 4).
  int check_every = 100;                    ///< steps between two checks [steps], >= 1
  double rest_energy_ratio = 1e-6;          ///< rest_ratio below which the heap is at rest [-], > 0
  double rest_window = 0.05;                ///< time the ratio must stay below it [s], >= 0
  double min_collapse_time = 0.0;           ///< [s], >= 0; 0 = 2 sqrt(2 H0 / g)
  double max_collapse_time = 10.0;          ///< not at rest by then: kNotFinished [s], > 0
  // Measurement (step 5).
  double bin_width = 0.0;                   ///< [m], >= 0; 0 = the largest particle diameter
  double fit_low_fraction = 0.15;           ///< lowest fitted height / heap height [-]
  double fit_high_fraction = 0.85;          ///< highest fitted height / heap height [-]
  int min_fit_points = 3;                   ///< surface points a flank needs [-], >= 2
  // Limits.
  int64_t max_steps = 1000000;              ///< settling + collapse steps; 0 = no limit
  int min_particles = 200;                  ///< smaller blocks are invalid input [-], >= 1
  int threads = 1;                          ///< OpenMP threads; 0 = the OpenMP default
  double energy_growth_factor = 1e8;        ///< lab_world.h [-], > 1

  bool IsValid(std::string* error) const;
};

/// The options as name -> (value, unit, meaning), for summary.json (an unset friction: NaN,
/// written as null, "the material's").
std::map<std::string, Property> describe(const ReposeOptions& options);

/// The vertical stress at the foot of a block of height `height` [m] of the material packed
/// to `packing` (disc-area fraction) under gravity g [m/s^2], as a 2D stress [Pa]:
/// packing x (mass per disc area of the size mix) x g x height / t, with t the material's
/// stress thickness (given, or the packing formula at `packing`). For the companion paper's
/// sand (areal density 1300 kg/m^2, t = 1 m) and the default block: about 266 Pa.
double weight_stress(const DemMaterial& material, double packing, double gravity, double height);

/// The unbalanced force ratio of a World with gravity [-]: mean over the active particles of
/// |F_contact + m g| over the mean particle-particle contact force (quasi_static.h's ratio
/// with the weight counted as a force; 0 at static equilibrium). 0 when there is no contact.
double gravity_unbalanced_force_ratio(const World& world, const Vec2& gravity);

/// The rest ratio K / (M g d) [-]: the kinetic energy of the active particles over their mass
/// M times g times their mean diameter d; 0 when there is no active particle.
double rest_ratio(const World& world, double gravity);

/// The free surface of a heap on a base at height base_y [m]: bins of width bin_width [m] from
/// x_left to x_right (the last bin may be narrower); each particle belongs to the bin of its
/// centre (particles outside [x_left, x_right] are left out).
struct SurfaceProfile {
  double x_left = 0.0, bin_width = 0.0;  ///< [m]
  std::vector<double> x;          ///< bin centres [m]
  std::vector<double> height;     ///< max(y + r) - base_y of the bin's particles [m]; 0 if empty
  std::vector<int> count;         ///< particles in the bin [-]
  std::vector<double> left_edge;  ///< min(x - r) of the bin's particles [m]; NaN if empty
  std::vector<double> right_edge; ///< max(x + r) of the bin's particles [m]; NaN if empty
  int size() const { return static_cast<int>(x.size()); }
};
/// Throws nothing; an empty profile when bin_width <= 0 or x_right <= x_left.
SurfaceProfile surface_profile(const std::vector<Vec2>& centres, const std::vector<double>& radii,
                               double base_y, double x_left, double x_right, double bin_width);

/// One flank's line height = intercept + slope x through its surface points.
struct FlankFit {
  LineFit line;
  double angle_deg = 0.0;     ///< atan(|slope|) [deg]; NaN when not fitted
  double r_squared = 0.0;     ///< 1 - SS_res / SS_tot [-]; NaN when not fitted
  double rms_residual = 0.0;  ///< sqrt(SS_res / n) [m]; NaN when not fitted
  double x_min = 0.0, x_max = 0.0;  ///< x range of the fitted points [m]
  int points = 0;
  bool ok() const { return line.ok(); }
};

/// The heap of a surface profile (see the file comment, step 5).
struct HeapFit {
  double height = 0.0;   ///< highest bin [m]
  double crest_x = 0.0;  ///< centre of the (first) highest bin [m]
  int first_bin = -1, last_bin = -1;  ///< the deposit: occupied bins around the highest one
  double width = 0.0;    ///< right_edge[last_bin] - left_edge[first_bin] [m]
  FlankFit left, right;
  double angle_deg = 0.0;  ///< mean of the two flank angles [deg]; NaN unless both fitted
  std::string message;     ///< why a flank could not be fitted; empty when ok
  bool ok() const { return left.ok() && right.ok(); }
};
/// Fits the two flanks: the left flank is the deposit's bins from its first bin up to (not
/// including) the first bin that reaches high_fraction x height, the right flank the bins from
/// its last bin back to the last bin that reaches it; of those, the points with
/// low_fraction x height <= height <= high_fraction x height are fitted. A flank of fewer than
/// min_points points is not fitted (message). Nothing throws.
HeapFit fit_heap(const SurfaceProfile& profile, double low_fraction, double high_fraction, int min_points);

/// Runs the test on a prepared block (steps 2-5).
LabResult run_repose_test(const DemMaterial& material, const biaxial::Specimen& block,
                          const ReposeOptions& options);
/// Builds the block of `seed` (options, options.threads) and runs the test.
LabResult run_repose_test(const DemMaterial& material, const ReposeOptions& options, uint64_t seed);
/// The preparation's options for `material` (step 1): options.specimen with this test's size,
/// compaction stress, seed, threads and time step.
biaxial::SpecimenOptions repose_specimen_options(const DemMaterial& material, const ReposeOptions& options,
                                                 uint64_t seed);
/// The test as a LabTestFunction (options bound; the seed and threads given per call).
LabTestFunction repose_test(const ReposeOptions& options);

}  // namespace demcal::lab
