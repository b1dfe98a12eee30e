// The DEM world: particles, groups, line walls, contacts and bonds, advanced by leapfrog steps.
//
// Usage:
//   WorldSetup setup;               // fill options, materials, groups, particles, walls
//   World world(std::move(setup));  // throws std::invalid_argument on invalid input
//   world.create_bonds(rule);       // optional
//   world.set_time_step(0.2 * world.critical_time_step());
//   while (world.status().ok() && world.step_count() < n) world.step();
//
// Physics (see conventions.h for signs): contact forces from the Hertz-Mindlin or linear law
// with incremental tangential force and Coulomb limit, optional normal dashpot; breakable
// bonds; gravity; local or viscous damping per particle (from its material or group);
// prescribed velocities for fixed degrees of freedom; line walls with prescribed velocity.
//
// Performance and determinism: a half pair list (i < j) in CSR form built from a cell grid
// with a skin and rebuilt when the particles have moved relative to each other by up to the
// skin (the diagonal of the bounding box of their displacements since the build); history
// carried across rebuilds. The rebuild works on fixed blocks of particles in parallel and
// combines them in block order (world.cpp says why that does not depend on the thread count).
// Each step computes pair forces in parallel over rows (each pair is owned by its row), then
// every particle gathers its forces in a fixed order (own pairs by j, wall contacts, pairs
// where it is the second particle by i). No floating-point atomics, no thread-dependent
// reductions: results are bitwise identical for any number of threads.
// The pair pass is one template over the scene's contact model, composed of named sub-models
// (solver/contact/contact_model.h: normal law, dashpot, Coulomb friction, rolling resistance,
// bond model, rotation); the integration pass a template over damping and gravity. A scene
// does not pay for physics it does not use.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include "solver/bond.h"
#include "solver/contact/contact_model.h"
#include "solver/contact/parallel_bond.h"
#include "solver/group.h"
#include "solver/line_wall.h"
#include "solver/load_balance.h"
#include "solver/mass_model.h"
#include "solver/material.h"
#include "solver/vec2.h"

namespace demcal {

struct Box {
  Vec2 lo, hi;  ///< [m]
  bool contains(const Vec2& p) const { return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y; }
};

enum class LostParticlePolicy {
  kStop,    ///< a particle leaving the domain ends the run (status kParticleLost)
  kRemove,  ///< the particle is deactivated (its bonds are removed) and the run goes on
};

struct WorldOptions {
  MassModel mass_model = MassModel::kSphere;
  double thickness = 0.0;   ///< [m] out-of-plane thickness, required by the disc mass model
  Vec2 gravity;             ///< [m/s^2]
  double skin = 0.0;        ///< neighbour skin [m]; 0 = 0.4 x smallest radius (walls: 4 x)
  bool auto_domain = true;  ///< domain = bounding box of particles and walls, grown by
  double domain_margin = 0.5;  ///<   this fraction of its size on every side [-]
  Box domain;               ///< [m] used when auto_domain is false
  LostParticlePolicy lost_particles = LostParticlePolicy::kStop;
  bool rotation = true;     ///< false: spins stay zero (no torques computed); a material
                            ///<   with rotation = false fixes the spins of its particles
                            ///<   (and when no material rotates, no torque is computed)
  int threads = 0;          ///< OpenMP threads; 0 = the OpenMP default
  /// true: the four-lane pair kernel where the core was compiled for AVX2 (solver/pair_simd.h);
  /// false: the scalar kernel. Both give bitwise the same results (a switch for tests and
  /// benchmarks; scene key simulation.vector_pairs).
  bool vector_pairs = true;
  // Stability checks (each failing check stops the run with status kUnstable).
  double max_step_fraction = 0.25;   ///< max displacement in one step [radius]
  double energy_growth_factor = 1e4; ///< max kinetic energy ratio between two checks [-]
  int check_every = 100;             ///< steps between kinetic-energy checks

  bool IsValid(std::string* error) const;
};

/// A particle as given by the scene.
struct ParticleInit {
  Vec2 position;        ///< [m]
  Vec2 velocity;        ///< [m/s]
  double omega = 0.0;   ///< [rad/s]
  double radius = 0.0;  ///< [m]
  int material = 0;
  int group = 0;
  int colour = 0;
};

/// The friction of contacts between two materials in place of the mixing rule's min (an
/// interface between layers, or a wall with a friction of its own).
struct PairFrictionInit {
  int a = 0, b = 0;       ///< material indices
  double friction = 0.0;  ///< [-]
};

struct WorldSetup {
  WorldOptions options;
  std::vector<Material> materials;
  std::vector<PairFrictionInit> pair_frictions;  ///< applied after the mixing rule
  std::vector<Group> groups;
  std::vector<ParticleInit> particles;
  std::vector<LineWall> walls;
};

/// Which pairs the bond rule joins: both particles in one of the selected groups, centre
/// distance <= r_i + r_j + gap_tolerance, (optionally) both centres in a region, and
/// (optionally) the pair's materials one of the listed (unordered) pairs.
struct BondRule {
  std::vector<int> groups;      ///< group indices; empty = all groups
  /// Material pairs (a, b), unordered: (a, a) bonds within material a, (a, b) across; empty =
  /// any materials.
  std::vector<std::pair<int, int>> material_pairs;
  double gap_tolerance = 0.0;   ///< [m]
  bool use_region = false;
  Box region;                   ///< [m]
  BondParameters parameters;
};

enum class WorldState {
  kOk,
  kUnstable,      ///< non-finite value, too large a step, or energy growth
  kParticleLost,  ///< a particle left the domain (policy kStop)
  kCancelled,     ///< demcal::request_cancellation() (solver/cancellation.h): the step was not taken
};
const char* to_string(WorldState s);

struct WorldStatus {
  WorldState state = WorldState::kOk;
  std::string message;
  int64_t step = 0;       ///< step at which the problem was found
  int32_t particle = -1;  ///< offending particle, if any
  Vec2 position;          ///< its position [m]
  bool ok() const { return state == WorldState::kOk; }
};

/// Counters for the time series.
struct ContactStats {
  int64_t contacts = 0;        ///< particle-particle pairs with overlap > 0 (bonded or not)
  int64_t wall_contacts = 0;   ///< particle-line wall contacts with overlap > 0
  double max_overlap = 0.0;    ///< [m] over both kinds
};

struct EnergyBreakdown {
  double kinetic_translation = 0.0;  ///< [J]
  double kinetic_rotation = 0.0;     ///< [J]
  double normal_elastic = 0.0;       ///< [J] contact normal springs (Hertz: 2/5 F_n U_n)
  double shear_elastic = 0.0;        ///< [J] F_s^2 / (2 k_s) over contacts and bonds
  double bond_elastic = 0.0;         ///< [J] tension springs of intact bonds (all springs of
                                     ///<   a parallel bond)
  double rolling_elastic = 0.0;      ///< [J] M_r^2 / (2 k_r) of the rolling springs
  double gravity_potential = 0.0;    ///< [J] -m g . x (zero at the origin)
  double total() const {
    return kinetic_translation + kinetic_rotation + normal_elastic + shear_elastic +
           bond_elastic + rolling_elastic + gravity_potential;
  }
};

/// One particle-particle contact (or intact bond) as seen by measurements.
struct ContactView {
  int32_t i, j;
  Vec2 normal;          ///< unit, from i to j
  Vec2 force_on_i;      ///< [N]
  double overlap;       ///< U_n [m] (negative for a stretched bond)
  bool bonded;
};

class World {
 public:
  explicit World(WorldSetup setup);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;

  // --- set-up ---------------------------------------------------------------------------
  /// Creates bonds by the rule; returns how many. Call before stepping (or between steps).
  int64_t create_bonds(const BondRule& rule);
  /// Changes a material's friction (e.g. 0 while settling, then the working value).
  void set_friction(int material, double friction);
  /// Sets the friction of contacts between materials a and b (MaterialTable::set_pair_friction).
  void set_pair_friction(int a, int b, double friction);
  /// PFC-style estimate [s] (rebuilds the neighbour list if needed): min over free particles of sqrt(m / sum k_n) at the current
  /// contacts (tangent stiffness; bonds add K_n), and of the rotational analogue; a particle
  /// without contact uses the Rayleigh step (Hertz) or sqrt(m / k_n) (linear).
  double critical_time_step();
  void set_time_step(double dt);
  double time_step() const { return dt_; }

  // --- stepping -------------------------------------------------------------------------
  /// One leapfrog step. Returns false (and sets status()) when the run went unstable or lost
  /// a particle; the state is then that of the failing step and should not be written out.
  bool step();
  const WorldStatus& status() const { return status_; }
  int64_t step_count() const { return step_; }
  double time() const { return static_cast<double>(step_) * dt_; }
  int threads() const { return threads_; }
  /// True when the core was compiled with the four-lane pair kernel (WorldOptions::vector_pairs).
  static bool vector_pairs_compiled();
  int64_t rebuild_count() const { return rebuilds_; }
  /// Pairs in the neighbour list (half list, i < j) and line-wall candidates, as last built.
  int64_t listed_pairs() const { return static_cast<int64_t>(pair_j_.size()); }
  int64_t listed_wall_pairs() const { return static_cast<int64_t>(wc_wall_.size()); }
  /// Wall-clock seconds spent in each part of step() since the world was built (timing only,
  /// never part of a result): neighbour rebuilds, pair forces (pass 1), gathering and
  /// integration (pass 2), and the rest (walls, bond breaks, bookkeeping).
  struct PassSeconds {
    double rebuild = 0.0, pairs = 0.0, integrate = 0.0, other = 0.0;
  };
  const PassSeconds& pass_seconds() const { return pass_seconds_; }

  // --- state ---------------------------------------------------------------------------
  // Particles are identified by their id = position in WorldSetup::particles. Internally the
  // world stores them in a spatially sorted order (for cache locality); every accessor below
  // speaks in ids and returns arrays indexed by id (dynamic ones are refreshed on demand).
  int num_particles() const { return static_cast<int>(radius_.size()); }
  int num_active() const { return num_active_; }
  const std::vector<Vec2>& positions() const { return view().pos; }
  const std::vector<Vec2>& velocities() const { return view().vel; }
  const std::vector<double>& spins() const { return view().omega; }
  /// Contact force [N] on each particle from the last step (without gravity or damping).
  const std::vector<Vec2>& contact_forces() const { return view().contact_force; }
  const std::vector<double>& radii() const { return radius_by_id_; }
  const std::vector<double>& masses() const { return mass_by_id_; }
  const std::vector<int>& particle_groups() const { return group_by_id_; }
  const std::vector<int>& particle_materials() const { return material_by_id_; }
  const std::vector<int>& colours() const { return colour_by_id_; }
  bool active(int id) const { return active_[index_of_[id]] != 0; }
  const std::vector<Vec2>& initial_positions() const { return pos_initial_; }
  /// Removes (deactivates) particles by id; their bonds are dropped. Returns how many.
  int remove_particles(const std::vector<int>& ids);
  /// Brings inactive particles back (e.g. a pool of grains made inactive at the start for a
  /// syn-kinematic deposition) at the given centres [m], at rest; their radius, mass, material,
  /// group and colour are those they were built with, and they have no contact history and no
  /// bonds (bonds never re-form). Throws std::invalid_argument for an active or unknown id or a
  /// non-finite position. Returns how many were activated.
  int activate_particles(const std::vector<int>& ids, const std::vector<Vec2>& positions);
  /// External force [N] on particle `id`, added to its contact force and gravity in every
  /// following step until changed (e.g. a membrane's pressure, set before each step from the
  /// current positions). Not part of a checkpoint: the caller sets it again after
  /// load_state(). A world in which this was never called pays nothing for it.
  void set_external_force(int id, const Vec2& force);
  /// Sets the velocity [m/s] and spin [rad/s] of particle `id` from the next step on (e.g. from
  /// a script between steps). A component fixed by the particle's group keeps its prescribed
  /// value, and a particle that does not rotate keeps spin 0. Throws std::out_of_range for an
  /// unknown id and std::invalid_argument for a non-finite value. Never called by a step.
  void set_velocity(int id, const Vec2& velocity, double spin);
  /// Sets every external force to zero (the cost stays until the world ends).
  void clear_external_forces();
  /// Subtracts the mass-weighted mean velocity of the active particles that are free in both
  /// directions from each of them (their total momentum becomes zero; spins unchanged), and
  /// returns the mean removed [m/s]. For a specimen held only by servoed walls, whose rigid-body
  /// drift no damping removes (local damping acts on forces; a drifting body has none); used by
  /// the platen relaxation's rerun (experiments/lab/platens.h). Never called by a step.
  Vec2 remove_mean_velocity();

  /// Changes the fixed components of a group from the next step on (e.g. a membrane's end
  /// discs clamped to the platens once the confinement is done): Group::fix and every member's
  /// flags. A newly fixed component moves at the group's velocity. Like the group's velocity,
  /// not part of a checkpoint. Throws std::out_of_range for a group that does not exist.
  void set_group_fix(int group, uint8_t fix);

  std::vector<Group>& groups() { return groups_; }
  const std::vector<Group>& groups() const { return groups_; }
  int find_group(const std::string& name) const;
  std::vector<LineWall>& walls() { return walls_; }
  const std::vector<LineWall>& walls() const { return walls_; }
  const MaterialTable& materials() const { return materials_; }
  const WorldOptions& options() const { return options_; }
  const Box& domain() const { return domain_; }

  /// All bonds ever created (intact or not), with particle ids; BondBreak::bond indexes this.
  const std::vector<Bond>& bonds() const { return view().bonds; }
  /// The parallel-bond state of each bond (same index as bonds()); empty for contact bonds.
  const std::vector<ParallelBond>& parallel_bonds() const { return parallel_; }
  BondModel bond_model() const { return bond_model_; }
  /// The contact model the pair kernel runs (solver/contact/contact_model.h).
  const contact::ContactModelChoice& contact_model() const { return choice_; }
  int64_t bonds_intact() const { return bonds_intact_; }
  const std::vector<BondBreak>& bond_breaks() const { return breaks_; }

  // --- measurements (deterministic, any thread count) ---------------------------------
  double kinetic_energy() const;
  EnergyBreakdown energy() const;
  ContactStats contact_stats() const;
  /// Sum of the contact forces [N] on the particles of a group (e.g. a particle wall).
  Vec2 group_contact_force(int group) const;
  /// Contacts with overlap > 0 and intact bonds, in pair-list order.
  std::vector<ContactView> contacts() const;

  // --- checkpoint -----------------------------------------------------------------------
  /// Writes the complete dynamic state (binary). A world built from the same setup and bonds
  /// and then given load_state() continues bitwise identically.
  void save_state(std::ostream& out) const;
  /// Throws std::runtime_error on a file that does not match this world.
  void load_state(std::istream& in);

 private:
  void rebuild();
  void partition_rows();
  template <class Model>
  void compute_pair_forces();
  /// Body forces of the integration pass: none, gravity, or gravity plus the per-particle
  /// external forces (set_external_force; gravity may then be zero).
  enum class BodyForce { kNone, kGravity, kGravityAndExternal };
  template <bool kRotation, bool kLocal, bool kViscous, BodyForce kBody>
  void gather_and_integrate();
  void dispatch_pair_forces();
  void dispatch_integrate();
  /// Sets the status kCancelled (solver/cancellation.h); false. Out of line and cold: the
  /// step's hot path holds only the flag's load.
  [[gnu::cold, gnu::noinline]] bool cancel();
  void finish_step();
  void compute_domain();
  /// Overlap [m] of internal particle i with line wall w (negative when apart).
  double wall_overlap(int i, const LineWall& w) const;
  struct IdView {
    int64_t version = -1;
    std::vector<Vec2> pos, vel, contact_force;
    std::vector<double> omega;
    std::vector<Bond> bonds;
  };
  const IdView& view() const;
  int remove_internal(const std::vector<int>& indices);

  WorldOptions options_;
  MaterialTable materials_;
  std::vector<Group> groups_;
  std::vector<LineWall> walls_;
  Box domain_;
  int threads_ = 1;
  double dt_ = 0.0;
  int64_t step_ = 0;
  int64_t rebuilds_ = 0;
  PassSeconds pass_seconds_;
  WorldStatus status_;
  ContactLaw law_ = ContactLaw::kHertzMindlin;
  contact::ContactModelChoice choice_;  // law, dashpot, rolling, rotation (bonds per step)
  bool rotation_ = true;                // spins integrated (options and materials)

  // Particles (structure of arrays in internal order; id_of_[k] is the id of internal k).
  std::vector<int32_t> id_of_, index_of_;
  std::vector<double> radius_by_id_, mass_by_id_;
  std::vector<int> group_by_id_, material_by_id_, colour_by_id_;
  std::vector<Vec2> pos_initial_;  // by id
  mutable IdView view_;
  int64_t version_ = 0;  // incremented whenever the dynamic state changes
  std::vector<Vec2> pos_, vel_, pos_at_build_;
  std::vector<double> omega_, radius_, mass_, inv_mass_, inv_inertia_;
  std::vector<int> material_, group_, colour_;
  std::vector<uint8_t> fix_, active_;
  std::vector<int> no_contact_;  // Group::no_contact_class per particle; empty when unused
  std::vector<double> alpha_, beta_;  // local / viscous damping per particle
  std::vector<Vec2> force_own_, contact_force_;
  std::vector<Vec2> external_force_;  // internal order; empty until set_external_force
  std::vector<double> torque_own_;
  int num_active_ = 0;
  bool any_local_ = false, any_viscous_ = false, any_dashpot_ = false, any_rolling_ = false;

  // Pair list (CSR by i; j > i; pair_i_[p] is the row of pair p).
  std::vector<int32_t> row_start_, pair_i_, pair_j_, pair_bond_;
  std::vector<double> pair_sum_r_, pair_kn_, pair_ks_, pair_mu_, pair_damp_, pair_shear_;
  // Rolling resistance (only with rolling): stored moment on i [N m], mu_r R_eff [m] and
  // f R_eff^2 [m^2] (k_r = f k_s R_eff^2).
  std::vector<double> pair_roll_, pair_roll_limit_, pair_roll_k_;
  struct PairForce { double fx, fy, torque_j; };
  std::vector<PairForce> pair_force_;
  std::vector<int32_t> trow_start_, tpair_;  // transposed: pairs where particle is j
  // Particle ranges of the two step passes, one per thread (solver/load_balance.h).
  PassBalancer balance_pairs_, balance_integrate_;
  // Wall contacts (CSR by particle).
  std::vector<int32_t> wrow_start_, wc_wall_;
  std::vector<double> wc_shear_, wc_roll_;
  std::vector<Vec2> wc_force_;
  // Previous lists (history transfer) and scratch, kept to reuse their memory.
  std::vector<int32_t> old_row_, old_j_, old_wrow_, old_wall_, fill_scratch_;
  std::vector<double> old_shear_, old_wshear_, old_roll_, old_wroll_;
  bool need_rebuild_ = true;
  double skin_ = 0.0;
  // Particles within r + wall_skin_ of a line wall are its candidates. Few particles are near
  // walls, so a wider skin there costs little and spares rebuilds (e.g. grains falling
  // towards a fixed floor).
  static constexpr double kWallSkinFactor = 4.0;
  double wall_skin_ = 0.0;
  std::vector<Vec2> wall_disp_at_build_;

  // Bonds: list, per-particle CSR of (partner, bond) for intact bonds at the last rebuild.
  std::vector<Bond> bonds_;
  std::vector<ParallelBond> parallel_;  // one per bond when bond_model_ is kParallel
  BondModel bond_model_ = BondModel::kContact;
  int64_t bonds_intact_ = 0;
  std::vector<BondBreak> breaks_;
  std::vector<std::vector<BondBreak>> thread_breaks_;

  // Cell grid.
  int ncx_ = 0, ncy_ = 0;
  double cell_ = 0.0;
  std::vector<int32_t> cell_start_, cell_items_, particle_cell_;
  struct RowBuffer;  // scratch of one fixed block of particles in rebuild()
  std::vector<RowBuffer> row_buffers_;

  // Stability bookkeeping.
  double last_kinetic_ = -1.0;
  double kinetic_floor_ = 0.0;
};

}  // namespace demcal
