// Implementation of World: set-up, neighbour list, bonds, stepping, measurements.
// The per-step kernels are templates (step_kernels.inc) included at the end of this file.
#include "solver/world.h"

#include "solver/cancellation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "solver/contact/contact_stiffness.h"
#include "solver/deterministic_sum.h"
#include "solver/hertz_mindlin.h"
#include "solver/pair_simd.h"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace demcal {

namespace {

int thread_id() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}

int team_size() {
#ifdef _OPENMP
  return omp_get_num_threads();
#else
  return 1;
#endif
}

// Seconds on a monotonic clock (a vDSO call, about 20 ns), for the load balance and
// World::pass_seconds() only; never for results.
double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

int default_threads() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

std::string fmt_vec(const Vec2& v) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << v.x << ", " << v.y << ")";
  return s.str();
}

}  // namespace

const char* to_string(WorldState s) {
  switch (s) {
    case WorldState::kOk: return "ok";
    case WorldState::kUnstable: return "unstable";
    case WorldState::kParticleLost: return "particle_lost";
    case WorldState::kCancelled: return "cancelled";
  }
  return "?";
}

bool WorldOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (mass_model == MassModel::kDisc && !(thickness > 0.0))
    return fail("the disc mass model needs thickness > 0 [m]");
  if (!is_finite(gravity)) return fail("gravity must be finite");
  if (!(skin >= 0.0) || !std::isfinite(skin)) return fail("skin must be >= 0 [m]");
  if (!(domain_margin >= 0.0)) return fail("domain_margin must be >= 0");
  if (!auto_domain && !(domain.hi.x > domain.lo.x && domain.hi.y > domain.lo.y))
    return fail("domain must have hi > lo");
  if (threads < 0) return fail("threads must be >= 0");
  if (!(max_step_fraction > 0.0)) return fail("max_step_fraction must be > 0");
  if (!(energy_growth_factor > 1.0)) return fail("energy_growth_factor must be > 1");
  if (check_every < 1) return fail("check_every must be >= 1");
  return true;
}

// Scratch of one block of particles during rebuild(): the block's part of the bounding box,
// and its rows (pair partners, wall contacts) until they are concatenated in block order.
struct World::RowBuffer {
  Vec2 lo, hi;          // bounding box of the block's active particles [m]
  double r_max = 0.0;   // largest radius among them [m]
  std::vector<int32_t> count, j, bond, wcount, wall;
  std::vector<int32_t> candidates;
  int32_t pair_begin = 0, wall_begin = 0;  // the block's first pair and wall contact
};

World::World(WorldSetup setup)
    : options_(setup.options),
      materials_(std::move(setup.materials)),
      groups_(std::move(setup.groups)),
      walls_(std::move(setup.walls)) {
  std::string err;
  if (!options_.IsValid(&err)) throw std::invalid_argument(err);
  if (materials_.size() == 0) throw std::invalid_argument("no material defined");
  for (const Material& m : materials_.materials()) {
    if (!m.IsValid(&err)) throw std::invalid_argument(err);
    if (m.contact != materials_[0].contact)
      throw std::invalid_argument("all materials of a scene must use the same contact law ('" +
                                  m.name + "' differs from '" + materials_[0].name + "')");
  }
  law_ = materials_[0].contact;
  for (const PairFrictionInit& f : setup.pair_frictions) {
    if (f.a < 0 || f.b < 0 || f.a >= materials_.size() || f.b >= materials_.size() ||
        !(f.friction >= 0.0) || !std::isfinite(f.friction))
      throw std::invalid_argument("pair friction: invalid materials or friction");
    materials_.set_pair_friction(f.a, f.b, f.friction);
  }
  // The dashpot form of the scene (contact/normal_dashpot.h): proportional to the stiffness
  // (restitution, damping ratio) or a constant coefficient; one form per scene on the Hertz
  // law, where the two differ in the kernel.
  {
    bool proportional = false, constant = false, rotating = false;
    for (const Material& m : materials_.materials()) {
      if (m.linear_stiffness != materials_[0].linear_stiffness && law_ == ContactLaw::kLinear)
        throw std::invalid_argument("all materials of a scene must give linear stiffness in the "
                                    "same form ('" + m.name + "' differs from '" +
                                    materials_[0].name + "')");
      proportional = proportional || m.restitution < 1.0 || m.damping_ratio > 0.0;
      constant = constant || m.dashpot_coefficient > 0.0;
      any_rolling_ = any_rolling_ || m.rolling_friction > 0.0;
      rotating = rotating || m.rotation;
    }
    if (proportional && constant && law_ == ContactLaw::kHertzMindlin)
      throw std::invalid_argument("on the Hertz-Mindlin law all materials of a scene must give "
                                  "their dashpot in one form (restitution or damping_ratio, or "
                                  "dashpot_coefficient)");
    any_dashpot_ = proportional || constant;
    rotation_ = options_.rotation && rotating;
    choice_.law = law_;
    choice_.dashpot = !any_dashpot_ ? contact::DashpotKind::kNone
                      : (law_ == ContactLaw::kHertzMindlin && proportional)
                          ? contact::DashpotKind::kHertz
                          : contact::DashpotKind::kConstant;
    choice_.rotation = rotation_;
    choice_.rolling = any_rolling_ && rotation_;
  }
  if (groups_.empty()) {
    Group all;
    all.name = "default";
    groups_.push_back(all);
  }
  for (const LineWall& w : walls_) {
    if (w.material < 0 || w.material >= materials_.size())
      throw std::invalid_argument("wall '" + w.name + "' has no valid material");
    if (!is_finite(w.p1) || !is_finite(w.p2) || !is_finite(w.velocity))
      throw std::invalid_argument("wall '" + w.name + "' has a non-finite coordinate");
    if (w.side < -1 || w.side > 1)
      throw std::invalid_argument("wall '" + w.name + "' has side " + std::to_string(w.side) +
                                  " (must be -1, 0 or +1)");
  }
  const auto& ps = setup.particles;
  const std::size_t n = ps.size();
  if (n == 0) throw std::invalid_argument("the scene has no particles");
  if (n > static_cast<std::size_t>(std::numeric_limits<int32_t>::max() / 2))
    throw std::invalid_argument("too many particles");
  pos_.resize(n);
  vel_.resize(n);
  omega_.resize(n);
  radius_.resize(n);
  mass_.resize(n);
  inv_mass_.resize(n);
  inv_inertia_.resize(n);
  material_.resize(n);
  group_.resize(n);
  colour_.resize(n);
  fix_.resize(n);
  active_.assign(n, 1);
  alpha_.assign(n, 0.0);
  beta_.assign(n, 0.0);
  force_own_.assign(n, Vec2{});
  contact_force_.assign(n, Vec2{});
  torque_own_.assign(n, 0.0);
  double r_max = 0.0;
  Vec2 lo = ps[0].position, hi = ps[0].position;
  for (std::size_t i = 0; i < n; ++i) {
    const ParticleInit& p = ps[i];
    auto where = [&] { return "particle " + std::to_string(i) + ": "; };
    if (!(p.radius > 0.0) || !std::isfinite(p.radius))
      throw std::invalid_argument(where() + "radius must be > 0 and finite");
    if (!is_finite(p.position) || !is_finite(p.velocity) || !std::isfinite(p.omega))
      throw std::invalid_argument(where() + "non-finite position or velocity");
    if (p.material < 0 || p.material >= materials_.size())
      throw std::invalid_argument(where() + "invalid material index");
    if (p.group < 0 || p.group >= static_cast<int>(groups_.size()))
      throw std::invalid_argument(where() + "invalid group index");
    r_max = std::max(r_max, p.radius);
    lo.x = std::min(lo.x, p.position.x);
    lo.y = std::min(lo.y, p.position.y);
    hi.x = std::max(hi.x, p.position.x);
    hi.y = std::max(hi.y, p.position.y);
  }
  // Internal order: Morton (Z) order of a grid of cells 2 r_max wide, ties by id. Neighbours
  // in space are then neighbours in memory, which makes the pair loops cache friendly.
  {
    const double cell = std::max(2.0 * r_max, std::max(hi.x - lo.x, hi.y - lo.y) / 65535.0);
    std::vector<uint64_t> key(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto cx = static_cast<uint32_t>((ps[i].position.x - lo.x) / cell);
      const auto cy = static_cast<uint32_t>((ps[i].position.y - lo.y) / cell);
      uint64_t k = 0;
      for (int b = 0; b < 16; ++b) {
        k |= static_cast<uint64_t>((cx >> b) & 1u) << (2 * b);
        k |= static_cast<uint64_t>((cy >> b) & 1u) << (2 * b + 1);
      }
      key[i] = k;
    }
    id_of_.resize(n);
    for (std::size_t i = 0; i < n; ++i) id_of_[i] = static_cast<int32_t>(i);
    std::stable_sort(id_of_.begin(), id_of_.end(),
                     [&](int32_t a, int32_t b) { return key[a] < key[b]; });
    index_of_.resize(n);
    for (std::size_t k = 0; k < n; ++k) index_of_[id_of_[k]] = static_cast<int32_t>(k);
  }
  radius_by_id_.resize(n);
  mass_by_id_.resize(n);
  group_by_id_.resize(n);
  material_by_id_.resize(n);
  colour_by_id_.resize(n);
  pos_initial_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const ParticleInit& p = ps[id_of_[k]];
    pos_[k] = p.position;
    vel_[k] = p.velocity;
    omega_[k] = rotation_ && materials_[p.material].rotation ? p.omega : 0.0;
    radius_[k] = p.radius;
    material_[k] = p.material;
    group_[k] = p.group;
    colour_[k] = p.colour;
    const Material& mat = materials_[p.material];
    mass_[k] = particle_mass(options_.mass_model, p.radius, mat.density, options_.thickness);
    inv_mass_[k] = 1.0 / mass_[k];
    // A particle that never spins has an infinite moment of inertia (inverse 0): its spin
    // stays 0 whatever the torque (and is left out of the rotational energy).
    inv_inertia_[k] = materials_[p.material].rotation
                          ? 1.0 / particle_inertia(options_.mass_model, mass_[k], p.radius)
                          : 0.0;
    const Group& g = groups_[p.group];
    fix_[k] = g.fix;
    if (g.no_contact_class != 0) {
      if (no_contact_.empty()) no_contact_.assign(n, 0);
      no_contact_[k] = g.no_contact_class;
    }
    const DampingType dt = g.damping_override ? g.damping : mat.damping;
    const double c = g.damping_override ? g.damping_coefficient : mat.damping_coefficient;
    if (dt == DampingType::kLocal && c > 0.0) {
      alpha_[k] = c;
      any_local_ = true;
    } else if (dt == DampingType::kViscous && c > 0.0) {
      beta_[k] = c;
      any_viscous_ = true;
    }
    // Fixed components start at their prescribed velocity.
    if (g.fix & kFixX) vel_[k].x = g.velocity.x;
    if (g.fix & kFixY) vel_[k].y = g.velocity.y;
    if (g.fix & kFixSpin) omega_[k] = rotation_ ? g.spin : 0.0;
    const int32_t id = id_of_[k];
    radius_by_id_[id] = p.radius;
    mass_by_id_[id] = mass_[k];
    group_by_id_[id] = p.group;
    material_by_id_[id] = p.material;
    colour_by_id_[id] = p.colour;
    pos_initial_[id] = p.position;
  }
  num_active_ = static_cast<int>(n);
  double r_min = radius_[0];
  for (double r : radius_) r_min = std::min(r_min, r);
  skin_ = options_.skin > 0.0 ? options_.skin : 0.4 * r_min;
  wall_skin_ = kWallSkinFactor * skin_;
  threads_ = options_.threads > 0 ? options_.threads : default_threads();
  balance_pairs_.set_threads(threads_);
  balance_integrate_.set_threads(threads_);
  thread_breaks_.resize(threads_);
  wall_disp_at_build_.assign(walls_.size(), Vec2{});
  compute_domain();
  for (std::size_t k = 0; k < n; ++k)
    if (!domain_.contains(pos_[k]))
      throw std::invalid_argument("particle " + std::to_string(id_of_[k]) + " at " +
                                  fmt_vec(pos_[k]) + " lies outside the domain");
  // Two particles with the same centre have no contact normal: reject them here.
  rebuild();
  for (int i = 0; i < num_particles(); ++i)
    for (int p = row_start_[i]; p < row_start_[i + 1]; ++p)
      if (pos_[pair_j_[p]] == pos_[i])
        throw std::invalid_argument("particles " + std::to_string(id_of_[i]) + " and " +
                                    std::to_string(id_of_[pair_j_[p]]) +
                                    " have the same centre " + fmt_vec(pos_[i]));
}

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

void World::compute_domain() {
  if (!options_.auto_domain) {
    domain_ = options_.domain;
    return;
  }
  Box b{pos_[0], pos_[0]};
  auto grow = [&](const Vec2& p, double r) {
    b.lo.x = std::min(b.lo.x, p.x - r);
    b.lo.y = std::min(b.lo.y, p.y - r);
    b.hi.x = std::max(b.hi.x, p.x + r);
    b.hi.y = std::max(b.hi.y, p.y + r);
  };
  for (std::size_t i = 0; i < pos_.size(); ++i) grow(pos_[i], radius_[i]);
  for (const LineWall& w : walls_) {
    grow(w.p1, 0.0);
    grow(w.p2, 0.0);
  }
  const double mx = std::max(b.hi.x - b.lo.x, b.hi.y - b.lo.y) * options_.domain_margin;
  domain_.lo = b.lo - Vec2{mx, mx};
  domain_.hi = b.hi + Vec2{mx, mx};
}

int World::find_group(const std::string& name) const {
  for (std::size_t g = 0; g < groups_.size(); ++g)
    if (groups_[g].name == name) return static_cast<int>(g);
  return -1;
}

void World::set_friction(int material, double friction) {
  if (material < 0 || material >= materials_.size() || !(friction >= 0.0))
    throw std::invalid_argument("set_friction: invalid material or friction");
  materials_.set_friction(material, friction);
  need_rebuild_ = true;  // pair constants are refreshed by the rebuild
}

void World::set_pair_friction(int a, int b, double friction) {
  if (a < 0 || b < 0 || a >= materials_.size() || b >= materials_.size() || !(friction >= 0.0) ||
      !std::isfinite(friction))
    throw std::invalid_argument("set_pair_friction: invalid materials or friction");
  materials_.set_pair_friction(a, b, friction);
  need_rebuild_ = true;  // pair constants are refreshed by the rebuild
}

void World::set_time_step(double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw std::invalid_argument("time step must be > 0");
  dt_ = dt;
  // Kinetic energy below which growth is not judged: every particle moving 1e-3 of its
  // radius per step.
  double e = 0.0;
  for (std::size_t i = 0; i < mass_.size(); ++i) {
    const double v = 1e-3 * radius_[i] / dt_;
    e += 0.5 * mass_[i] * v * v;
  }
  kinetic_floor_ = e;
}

// ----------------------------------------------------------------------------------------
// Neighbour list
// ----------------------------------------------------------------------------------------

// How rebuild() runs in parallel and why its result does not depend on the thread count.
// The particles are cut into fixed blocks of kRebuildBlock consecutive internal indices (the
// cut depends on the particle count only). Each block computes its part of every result on
// its own, and partial results are combined in block order; loops over single particles only
// decide which thread computes an entry, never its value. Integer prefix sums and min/max are
// exact, so each combination gives the bits a serial loop gives. Two counting sorts stay
// serial (particles by cell, pairs by second particle; together about 7% of the rebuild's
// work): each runs as a task beside a parallel loop that does not need its result, so at two
// threads it costs little time of its own. (At many threads they become the critical path;
// a two-level bucket sort would then be the next step.)
void World::rebuild() {
  const int n = num_particles();
  constexpr int kRebuildBlock = 512;
  const int nblocks = (n + kRebuildBlock - 1) / kRebuildBlock;
  std::vector<int32_t> block_lo(nblocks + 1);
  for (int t = 0; t <= nblocks; ++t) block_lo[t] = std::min(n, t * kRebuildBlock);
  if (static_cast<int>(row_buffers_.size()) < nblocks) row_buffers_.resize(nblocks);
  constexpr double kBig = std::numeric_limits<double>::max();

  // Bounding box and largest radius of the active particles, per block, then over the blocks
  // in block order. std::min and std::max return their first argument on a tie, so both the
  // serial loop and this two-level one keep the first extreme in particle order: the same
  // bits, down to the sign of a zero. The same pass records the positions of this build.
  pos_at_build_.resize(n);
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (int t = 0; t < nblocks; ++t) {
    RowBuffer& rb = row_buffers_[t];
    double r_max = 0.0;
    Vec2 lo{kBig, kBig}, hi{-kBig, -kBig};
    for (int i = block_lo[t]; i < block_lo[t + 1]; ++i) {
      pos_at_build_[i] = pos_[i];
      if (!active_[i]) continue;
      r_max = std::max(r_max, radius_[i]);
      lo.x = std::min(lo.x, pos_[i].x);
      lo.y = std::min(lo.y, pos_[i].y);
      hi.x = std::max(hi.x, pos_[i].x);
      hi.y = std::max(hi.y, pos_[i].y);
    }
    rb.r_max = r_max;
    rb.lo = lo;
    rb.hi = hi;
  }
  double r_max = 0.0;
  Vec2 lo{kBig, kBig}, hi{-kBig, -kBig};
  for (int t = 0; t < nblocks; ++t) {
    const RowBuffer& rb = row_buffers_[t];
    r_max = std::max(r_max, rb.r_max);
    lo.x = std::min(lo.x, rb.lo.x);
    lo.y = std::min(lo.y, rb.lo.y);
    hi.x = std::max(hi.x, rb.hi.x);
    hi.y = std::max(hi.y, rb.hi.y);
  }
  if (num_active_ == 0) lo = hi = Vec2{};

  // Cell grid over that box; cells at least one cut-off wide.
  const double width = hi.x - lo.x, height = hi.y - lo.y;
  cell_ = 2.0 * r_max + skin_;
  // Keep the grid to a few cells per particle even when particles are far apart.
  const double max_cells = 4.0 * n + 64.0;
  if ((width / cell_) * (height / cell_) > max_cells)
    cell_ = std::sqrt(width * height / max_cells);
  ncx_ = std::max(1, static_cast<int>(width / cell_));
  ncy_ = std::max(1, static_cast<int>(height / cell_));
  // Cell widths >= cell_ (a zero extent gives one cell).
  const double cwx = width > 0.0 ? width / ncx_ : 1.0, cwy = height > 0.0 ? height / ncy_ : 1.0;
  const int ncell = ncx_ * ncy_;
  particle_cell_.resize(n);

  // Old lists, for the history transfer.
  // The current lists become the old ones (swapped, so that both keep their capacity and a
  // rebuild allocates nothing in the steady state).
  std::swap(row_start_, old_row_);
  std::swap(pair_j_, old_j_);
  std::swap(pair_shear_, old_shear_);
  std::swap(wrow_start_, old_wrow_);
  std::swap(wc_wall_, old_wall_);
  std::swap(wc_shear_, old_wshear_);
  std::swap(pair_roll_, old_roll_);
  std::swap(wc_roll_, old_wroll_);
  const std::vector<int32_t>& old_row = old_row_;
  const std::vector<int32_t>& old_j = old_j_;
  const std::vector<double>& old_shear = old_shear_;
  const std::vector<int32_t>& old_wrow = old_wrow_;
  const std::vector<int32_t>& old_wall = old_wall_;
  const std::vector<double>& old_wshear = old_wshear_;
  const bool have_old = old_row.size() == static_cast<std::size_t>(n) + 1;
  const bool have_old_w = old_wrow.size() == static_cast<std::size_t>(n) + 1;
  const bool rolling = choice_.rolling;
  const std::vector<double>& old_roll = old_roll_;
  const std::vector<double>& old_wroll = old_wroll_;
  const bool have_old_roll = rolling && old_roll.size() == old_shear.size();
  const bool have_old_wroll = rolling && old_wroll.size() == old_wshear.size();

  const bool with_bonds = !bonds_.empty();
  std::vector<int32_t> brow, bidx;  // intact bonds per particle (as the lower index)

  // A particle is a wall's candidate when it is within r + wall_skin_ of the wall's segment,
  // so one outside the segment's bounding box grown by 2 (r_max + wall_skin_) cannot be: that
  // cheap test skips the exact one for most particles. (The factor 2 leaves ample room for
  // rounding; the box only saves work and never decides.)
  const int nw = static_cast<int>(walls_.size());
  std::vector<Box> wall_box(nw);
  {
    const double margin = 2.0 * (r_max + wall_skin_);
    for (int w = 0; w < nw; ++w) {
      const Vec2& a = walls_[w].p1;
      const Vec2& b = walls_[w].p2;
      wall_box[w].lo = Vec2{std::min(a.x, b.x) - margin, std::min(a.y, b.y) - margin};
      wall_box[w].hi = Vec2{std::max(a.x, b.x) + margin, std::max(a.y, b.y) + margin};
    }
  }

#pragma omp parallel num_threads(threads_)
  {
    // The cell of each particle (-1 for an inactive one).
#pragma omp for schedule(static)
    for (int i = 0; i < n; ++i) {
      if (!active_[i]) {
        particle_cell_[i] = -1;
        continue;
      }
      int cx = static_cast<int>((pos_[i].x - lo.x) / cwx);
      int cy = static_cast<int>((pos_[i].y - lo.y) / cwy);
      cx = std::clamp(cx, 0, ncx_ - 1);
      cy = std::clamp(cy, 0, ncy_ - 1);
      particle_cell_[i] = cy * ncx_ + cx;
    }
    // (Implicit barrier: the binning needs every particle's cell.)

    // Serial task: the particles of each cell in increasing index (a counting sort).
#pragma omp single nowait
    {
      cell_start_.assign(ncell + 1, 0);
      for (int i = 0; i < n; ++i)
        if (particle_cell_[i] >= 0) ++cell_start_[particle_cell_[i] + 1];
      for (int c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
      cell_items_.resize(cell_start_[ncell]);
      std::vector<int32_t>& fill = fill_scratch_;
      fill.assign(cell_start_.begin(), cell_start_.end() - 1);
      for (int i = 0; i < n; ++i)
        if (particle_cell_[i] >= 0) cell_items_[fill[particle_cell_[i]]++] = i;
    }

    // Serial task: intact bonds per particle (as the lower index), sorted by partner.
#pragma omp single nowait
    if (with_bonds) {
      brow.assign(n + 1, 0);
      for (const Bond& b : bonds_)
        if (b.intact) ++brow[b.i + 1];
      for (int i = 0; i < n; ++i) brow[i + 1] += brow[i];
      bidx.resize(brow[n]);
      std::vector<int32_t> fill(brow.begin(), brow.end() - 1);
      for (std::size_t k = 0; k < bonds_.size(); ++k)
        if (bonds_[k].intact) bidx[fill[bonds_[k].i]++] = static_cast<int32_t>(k);
      // bonds_ is created in (i, j) order, so each row is sorted by partner.
    }

    // Meanwhile, on the other threads: the wall candidates of each block, in wall order.
#pragma omp for schedule(dynamic, 1)
    for (int t = 0; t < nblocks; ++t) {
      RowBuffer& rb = row_buffers_[t];
      const int first = block_lo[t], end = block_lo[t + 1];
      rb.wcount.assign(end - first, 0);
      rb.wall.clear();
      for (int i = first; i < end; ++i) {
        if (!active_[i]) continue;
        const Vec2 xi = pos_[i];
        const double cut = radius_[i] + wall_skin_;
        for (int w = 0; w < nw; ++w) {
          if (!wall_box[w].contains(xi)) continue;
          const Vec2 q = closest_point_on_segment(walls_[w].p1, walls_[w].p2, xi);
          const Vec2 d = xi - q;
          if (dot(d, d) < cut * cut) {
            rb.wall.push_back(w);
            ++rb.wcount[i - first];
          }
        }
      }
    }
  }

  // Pair rows of each block: partners j > i within the cut-off (or bonded), sorted by j.
  // Dynamic schedule over the fixed blocks for load balance.
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads_)
  for (int t = 0; t < nblocks; ++t) {
    RowBuffer& rb = row_buffers_[t];
    const int first = block_lo[t], end = block_lo[t + 1];
    rb.count.assign(end - first, 0);
    rb.j.clear();
    rb.bond.clear();
    for (int i = first; i < end; ++i) {
      if (!active_[i]) continue;
      const Vec2 xi = pos_[i];
      const double ri = radius_[i];
      auto& cand = rb.candidates;
      cand.clear();
      const int c = particle_cell_[i];
      const int cx = c % ncx_, cy = c / ncx_;
      const int exclude = no_contact_.empty() ? 0 : no_contact_[i];
      // Cells cx - 1 .. cx + 1 of a grid row are consecutive in cell_items_: one range a row.
      const int x0 = std::max(0, cx - 1), x1 = std::min(ncx_ - 1, cx + 1);
      const int y0 = std::max(0, cy - 1), y1 = std::min(ncy_ - 1, cy + 1);
      for (int yy = y0; yy <= y1; ++yy) {
        const int kend = cell_start_[yy * ncx_ + x1 + 1];
        for (int k = cell_start_[yy * ncx_ + x0]; k < kend; ++k) {
          const int j = cell_items_[k];
          if (j <= i) continue;
          if (exclude != 0 && no_contact_[j] == exclude) continue;
          const double cut = ri + radius_[j] + skin_;
          const Vec2 d = pos_[j] - xi;
          if (dot(d, d) < cut * cut) cand.push_back(j);
        }
      }
      std::sort(cand.begin(), cand.end());
      // Merge with intact bonded partners (which stay listed however far apart).
      const std::size_t start = rb.j.size();
      int bk = with_bonds ? brow[i] : 0;
      const int bend = with_bonds ? brow[i + 1] : 0;
      std::size_t ck = 0;
      while (ck < cand.size() || bk < bend) {
        const int jc = ck < cand.size() ? cand[ck] : std::numeric_limits<int>::max();
        const int jb = bk < bend ? bonds_[bidx[bk]].j : std::numeric_limits<int>::max();
        if (jb <= jc) {
          rb.j.push_back(jb);
          rb.bond.push_back(bidx[bk]);
          ++bk;
          if (jb == jc) ++ck;
        } else {
          rb.j.push_back(jc);
          rb.bond.push_back(-1);
          ++ck;
        }
      }
      rb.count[i - first] = static_cast<int32_t>(rb.j.size() - start);
    }
  }

  // The blocks' rows are concatenated in block order: a block's first pair (wall contact) is
  // the number of pairs (wall contacts) of the blocks before it.
  int32_t np = 0, nwc = 0;
  for (int t = 0; t < nblocks; ++t) {
    RowBuffer& rb = row_buffers_[t];
    rb.pair_begin = np;
    rb.wall_begin = nwc;
    np += static_cast<int32_t>(rb.j.size());
    nwc += static_cast<int32_t>(rb.wall.size());
  }
  // Every entry is written below (resize only value-initialises what a list grows by).
  row_start_.resize(n + 1);
  wrow_start_.resize(n + 1);
  row_start_[0] = wrow_start_[0] = 0;
  pair_i_.resize(np);
  pair_j_.resize(np);
  pair_bond_.resize(np);
  pair_sum_r_.resize(np);
  pair_kn_.resize(np);
  pair_ks_.resize(np);
  pair_mu_.resize(np);
  pair_damp_.resize(any_dashpot_ ? np : 0);
  pair_shear_.resize(np);
  pair_roll_.resize(rolling ? np : 0);
  pair_roll_limit_.resize(rolling ? np : 0);
  pair_roll_k_.resize(rolling ? np : 0);
  wc_roll_.resize(rolling ? nwc : 0);
  pair_force_.resize(np);
  wc_wall_.resize(nwc);
  wc_shear_.resize(nwc);
  wc_force_.resize(nwc);
  tpair_.resize(np);

#pragma omp parallel num_threads(threads_)
  {
    // Serial task: the transposed index (for particle j, the pairs (i, j) in increasing i), a
    // counting sort of the pairs by j in pair order. It reads the block buffers, not pair_j_,
    // which the loop below writes at the same time.
#pragma omp single nowait
    {
      trow_start_.assign(n + 1, 0);
      for (int t = 0; t < nblocks; ++t)
        for (const int32_t j : row_buffers_[t].j) ++trow_start_[j + 1];
      for (int i = 0; i < n; ++i) trow_start_[i + 1] += trow_start_[i];
      std::vector<int32_t>& fill = fill_scratch_;
      fill.assign(trow_start_.begin(), trow_start_.end() - 1);
      int32_t p = 0;
      for (int t = 0; t < nblocks; ++t)
        for (const int32_t j : row_buffers_[t].j) tpair_[fill[j]++] = p++;
    }

    // Meanwhile, on the other threads: the rows, their pair constants, and the contact history
    // carried over from the old lists. Stored forces start at zero: the next step's pass 1
    // overwrites them, but contacts() may read them before (after the constructor,
    // critical_time_step() or load_state()).
#pragma omp for schedule(dynamic, 1)
    for (int t = 0; t < nblocks; ++t) {
      const RowBuffer& rb = row_buffers_[t];
      int p = rb.pair_begin, c = rb.wall_begin;
      for (int i = block_lo[t]; i < block_lo[t + 1]; ++i) {
        const int pend = p + rb.count[i - block_lo[t]];
        const int cend = c + rb.wcount[i - block_lo[t]];
        row_start_[i + 1] = pend;
        wrow_start_[i + 1] = cend;
        const double ri = radius_[i];
        int oq = have_old ? old_row[i] : 0;
        const int oend = have_old ? old_row[i + 1] : 0;
        for (; p < pend; ++p) {
          const int j = rb.j[p - rb.pair_begin];
          pair_i_[p] = i;
          pair_j_[p] = j;
          pair_bond_[p] = rb.bond[p - rb.pair_begin];
          const double rj = radius_[j];
          const PairConstants& pc = materials_.pair(material_[i], material_[j]);
          pair_sum_r_[p] = ri + rj;
          pair_mu_[p] = pc.friction;
          const double sq = contact::pair_stiffness_scale(pc, law_, ri, rj);
          pair_kn_[p] = pc.normal_constant * sq;
          pair_ks_[p] = pc.shear_constant * sq;
          if (any_dashpot_) {
            if (pc.dashpot_coefficient > 0.0) {
              pair_damp_[p] = pc.dashpot_coefficient;
            } else {
              const double m_eff = mass_[i] * mass_[j] / (mass_[i] + mass_[j]);
              const double sn = law_ == ContactLaw::kHertzMindlin ? 1.5 * pair_kn_[p] : pair_kn_[p];
              pair_damp_[p] = pc.dashpot * std::sqrt(sn * m_eff);
            }
          }
          if (rolling) {
            const double r_eff = contact::rolling_radius(ri, rj);
            pair_roll_limit_[p] = pc.rolling_friction * r_eff;
            pair_roll_k_[p] = pc.rolling_stiffness_factor * r_eff * r_eff;
          }
          pair_force_[p] = PairForce{0.0, 0.0, 0.0};
          while (oq < oend && old_j[oq] < j) ++oq;
          const bool kept = oq < oend && old_j[oq] == j;
          pair_shear_[p] = kept ? old_shear[oq] : 0.0;
          if (rolling) pair_roll_[p] = kept && have_old_roll ? old_roll[oq] : 0.0;
        }
        int ow = have_old_w ? old_wrow[i] : 0;
        const int owend = have_old_w ? old_wrow[i + 1] : 0;
        for (; c < cend; ++c) {
          const int w = rb.wall[c - rb.wall_begin];
          wc_wall_[c] = w;
          wc_force_[c] = Vec2{};
          while (ow < owend && old_wall[ow] < w) ++ow;
          const bool kept = ow < owend && old_wall[ow] == w;
          wc_shear_[c] = kept ? old_wshear[ow] : 0.0;
          if (rolling) wc_roll_[c] = kept && have_old_wroll ? old_wroll[ow] : 0.0;
        }
      }
    }
  }

  partition_rows();
  for (std::size_t w = 0; w < walls_.size(); ++w) wall_disp_at_build_[w] = walls_[w].displacement;
  need_rebuild_ = false;
  ++rebuilds_;
}

// Cost models of the two step passes for their load balance (solver/load_balance.h): pass 1
// costs 1 per particle and 1 per pair and wall candidate, pass 2 1 per particle and 1 per
// gathered pair force. The measured times correct the model.
void World::partition_rows() {
  const int n = num_particles();
  balance_pairs_.set_costs(n, [&](int i) -> int64_t {
    return active_[i] ? 1 + (row_start_[i + 1] - row_start_[i]) + (wrow_start_[i + 1] - wrow_start_[i]) : 0;
  });
  balance_integrate_.set_costs(n, [&](int i) -> int64_t {
    return active_[i] ? 1 + (trow_start_[i + 1] - trow_start_[i]) : 0;
  });
}

// ----------------------------------------------------------------------------------------
// Bonds
// ----------------------------------------------------------------------------------------

int64_t World::create_bonds(const BondRule& rule) {
  std::string err;
  if (!rule.parameters.IsValid(&err)) throw std::invalid_argument(err);
  if (!(rule.gap_tolerance >= 0.0)) throw std::invalid_argument("gap_tolerance must be >= 0");
  const BondModel model = rule.parameters.model;
  if (!bonds_.empty() && model != bond_model_)
    throw std::invalid_argument(std::string("all bonds of a scene must be of one model (") +
                                to_string(bond_model_) + " bonds exist, the rule makes " +
                                to_string(model) + " bonds)");
  if (model == BondModel::kParallel && !rotation_)
    throw std::invalid_argument("parallel bonds carry moments: they need rotating particles");
  for (const auto& [a, b] : rule.material_pairs)
    if (a < 0 || b < 0 || a >= materials_.size() || b >= materials_.size())
      throw std::invalid_argument("bond rule names an invalid material");
  auto pair_listed = [&](int a, int b) {
    for (const auto& [p, q] : rule.material_pairs)
      if ((p == a && q == b) || (p == b && q == a)) return true;
    return false;
  };
  std::vector<char> in_group(groups_.size(), rule.groups.empty() ? 1 : 0);
  for (int g : rule.groups) {
    if (g < 0 || g >= static_cast<int>(groups_.size()))
      throw std::invalid_argument("bond rule names an invalid group");
    in_group[g] = 1;
  }
  const double saved_skin = skin_;
  skin_ = std::max(skin_, rule.gap_tolerance * 1.0001);
  rebuild();  // (the wall skin is unchanged: walls are not bonded)
  std::vector<char> bonded_pair;  // existing bonds are kept
  int64_t made = 0;
  const int n = num_particles();
  for (int i = 0; i < n; ++i) {
    if (!active_[i] || !in_group[group_[i]]) continue;
    for (int p = row_start_[i]; p < row_start_[i + 1]; ++p) {
      const int j = pair_j_[p];
      if (pair_bond_[p] >= 0 || !active_[j] || !in_group[group_[j]]) continue;
      if (rule.use_region && !(rule.region.contains(pos_[i]) && rule.region.contains(pos_[j])))
        continue;
      if (!rule.material_pairs.empty() && !pair_listed(material_[i], material_[j])) continue;
      const double d = norm(pos_[j] - pos_[i]);
      if (d > radius_[i] + radius_[j] + rule.gap_tolerance) continue;
      Bond b = make_bond(i, j, radius_[i], radius_[j], d, rule.parameters);
      if (model == BondModel::kParallel) {
        const ParallelBond pb = make_parallel_bond(radius_[i], radius_[j], rule.parameters);
        // The Bond's constants then describe the cement (for outputs): its springs and the
        // forces at which it fails in pure tension and pure shear.
        b.normal_stiffness = pb.normal_stiffness;
        b.shear_stiffness = pb.shear_stiffness;
        b.max_tension = pb.tensile_strength * pb.area;
        b.max_shear = pb.cohesion * pb.area;
        parallel_.push_back(pb);
      }
      bonds_.push_back(b);
      ++made;
    }
  }
  bond_model_ = model;
  // Keep bonds_ sorted by (i, j) so that rebuild() can merge them row by row.
  if (model == BondModel::kContact) {
    std::stable_sort(bonds_.begin(), bonds_.end(), [](const Bond& a, const Bond& b) {
      return a.i != b.i ? a.i < b.i : a.j < b.j;
    });
  } else {
    std::vector<int32_t> order(bonds_.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<int32_t>(k);
    std::stable_sort(order.begin(), order.end(), [&](int32_t a, int32_t b) {
      return bonds_[a].i != bonds_[b].i ? bonds_[a].i < bonds_[b].i : bonds_[a].j < bonds_[b].j;
    });
    std::vector<Bond> sorted_bonds(bonds_.size());
    std::vector<ParallelBond> sorted_parallel(parallel_.size());
    for (std::size_t k = 0; k < order.size(); ++k) {
      sorted_bonds[k] = bonds_[order[k]];
      sorted_parallel[k] = parallel_[order[k]];
    }
    bonds_.swap(sorted_bonds);
    parallel_.swap(sorted_parallel);
  }
  bonds_intact_ = 0;
  for (const Bond& b : bonds_) bonds_intact_ += b.intact ? 1 : 0;
  skin_ = saved_skin;
  need_rebuild_ = true;
  ++version_;
  return made;
}

int World::remove_particles(const std::vector<int>& ids) {
  std::vector<int> indices;
  for (int id : ids)
    if (id >= 0 && id < num_particles()) indices.push_back(index_of_[id]);
  const int removed = remove_internal(indices);
  // Removing particles on purpose (e.g. the overburden of a settled pile) releases elastic
  // energy: the kinetic energy may rise by orders of magnitude from a state at rest, which is
  // physics, not an instability. The next energy check only sets the baseline.
  if (removed > 0) last_kinetic_ = -1.0;
  return removed;
}

int World::activate_particles(const std::vector<int>& ids, const std::vector<Vec2>& positions) {
  if (ids.size() != positions.size())
    throw std::invalid_argument("activate_particles: one position per id");
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const int id = ids[k];
    if (id < 0 || id >= num_particles())
      throw std::invalid_argument("activate_particles: no particle " + std::to_string(id));
    if (active_[index_of_[id]])
      throw std::invalid_argument("activate_particles: particle " + std::to_string(id) + " is active");
    if (!is_finite(positions[k]))
      throw std::invalid_argument("activate_particles: a non-finite position");
  }
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const int i = index_of_[ids[k]];
    active_[i] = 1;
    pos_[i] = positions[k];
    vel_[i] = Vec2{};
    omega_[i] = 0.0;
  }
  num_active_ += static_cast<int>(ids.size());
  if (!ids.empty()) {
    need_rebuild_ = true;
    ++version_;
    last_kinetic_ = -1.0;  // new grains start to fall: the next energy check sets the baseline
  }
  return static_cast<int>(ids.size());
}

void World::set_external_force(int id, const Vec2& force) {
  if (id < 0 || id >= num_particles())
    throw std::out_of_range("set_external_force: no particle " + std::to_string(id));
  if (external_force_.empty()) external_force_.assign(radius_.size(), Vec2{});
  external_force_[index_of_[id]] = force;
}

void World::set_velocity(int id, const Vec2& velocity, double spin) {
  if (id < 0 || id >= num_particles())
    throw std::out_of_range("set_velocity: no particle " + std::to_string(id));
  if (!is_finite(velocity) || !std::isfinite(spin))
    throw std::invalid_argument("set_velocity: particle " + std::to_string(id) +
                                ": non-finite velocity or spin");
  const int k = index_of_[id];
  if (!(fix_[k] & kFixX)) vel_[k].x = velocity.x;
  if (!(fix_[k] & kFixY)) vel_[k].y = velocity.y;
  if (!(fix_[k] & kFixSpin) && rotation_ && materials_[material_[k]].rotation) omega_[k] = spin;
  ++version_;
}

Vec2 World::remove_mean_velocity() {
  double m = 0.0;
  Vec2 p{};
  for (std::size_t k = 0; k < vel_.size(); ++k) {
    if (!active_[k] || (fix_[k] & (kFixX | kFixY))) continue;
    m += mass_[k];
    p = p + vel_[k] * mass_[k];
  }
  if (!(m > 0.0)) return Vec2{};
  const Vec2 mean = p * (1.0 / m);
  for (std::size_t k = 0; k < vel_.size(); ++k)
    if (active_[k] && !(fix_[k] & (kFixX | kFixY))) vel_[k] = vel_[k] - mean;
  ++version_;
  return mean;
}

void World::set_group_fix(int group, uint8_t fix) {
  if (group < 0 || group >= static_cast<int>(groups_.size()))
    throw std::out_of_range("set_group_fix: no group " + std::to_string(group));
  groups_[group].fix = fix;
  for (std::size_t k = 0; k < fix_.size(); ++k)
    if (group_[k] == group) fix_[k] = fix;
}

void World::clear_external_forces() {
  std::fill(external_force_.begin(), external_force_.end(), Vec2{});
}

int World::remove_internal(const std::vector<int>& indices) {
  int removed = 0;
  for (int i : indices) {
    if (!active_[i]) continue;
    active_[i] = 0;
    vel_[i] = Vec2{};
    omega_[i] = 0.0;
    ++removed;
  }
  if (removed == 0) return 0;
  for (std::size_t k = 0; k < bonds_.size(); ++k) {
    Bond& b = bonds_[k];
    if (b.intact && (!active_[b.i] || !active_[b.j])) {
      b.intact = false;
      --bonds_intact_;
      if (!parallel_.empty()) parallel_[k].normal_force = parallel_[k].shear_force =
          parallel_[k].moment = 0.0;
    }
  }
  num_active_ -= removed;
  need_rebuild_ = true;
  ++version_;
  return removed;
}

const World::IdView& World::view() const {
  if (view_.version == version_) return view_;
  const std::size_t n = radius_.size();
  view_.pos.resize(n);
  view_.vel.resize(n);
  view_.omega.resize(n);
  view_.contact_force.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const int32_t id = id_of_[k];
    view_.pos[id] = pos_[k];
    view_.vel[id] = vel_[k];
    view_.omega[id] = omega_[k];
    view_.contact_force[id] = contact_force_[k];
  }
  view_.bonds = bonds_;
  for (Bond& b : view_.bonds) {
    b.i = id_of_[b.i];
    b.j = id_of_[b.j];
  }
  view_.version = version_;
  return view_;
}

// ----------------------------------------------------------------------------------------
// Time step
// ----------------------------------------------------------------------------------------

double World::critical_time_step() {
  if (need_rebuild_) rebuild();
  const int n = num_particles();
  std::vector<double> kn(n, 0.0), kr(n, 0.0);
  auto add = [&](int i, int j, double k_normal, double k_shear, double a_i, double a_j) {
    kn[i] += k_normal;
    kn[j] += k_normal;
    kr[i] += k_shear * a_i * a_i;
    kr[j] += k_shear * a_j * a_j;
  };
  for (int i = 0; i < n; ++i) {
    for (int p = row_start_[i]; p < row_start_[i + 1]; ++p) {
      const int j = pair_j_[p];
      const double d = norm(pos_[j] - pos_[i]);
      const double un = pair_sum_r_[p] - d;
      double k_n = 0.0, k_s = 0.0;
      if (un > 0.0) {
        if (law_ == ContactLaw::kHertzMindlin) {
          k_n = 1.5 * pair_kn_[p] * std::sqrt(un);
          k_s = pair_ks_[p] * std::sqrt(un);
        } else {
          k_n = pair_kn_[p];
          k_s = pair_ks_[p];
        }
      }
      const int b = pair_bond_[p];
      double k_bend = 0.0;  // rotational stiffness of the pair itself [N m/rad]
      if (choice_.rolling && un > 0.0) k_bend += pair_roll_k_[p] * k_s;
      if (b >= 0 && bonds_[b].intact) {
        k_n += bonds_[b].normal_stiffness;
        if (bond_model_ == BondModel::kParallel) {
          k_s += bonds_[b].shear_stiffness;  // in parallel with the contact
          k_bend += parallel_[b].bending_stiffness;
        } else {
          k_s = bonds_[b].shear_stiffness;
        }
      }
      if (k_n > 0.0) add(i, j, k_n, k_s, radius_[i] - 0.5 * std::max(un, 0.0),
                         radius_[j] - 0.5 * std::max(un, 0.0));
      if (k_bend > 0.0) {
        kr[i] += k_bend;
        kr[j] += k_bend;
      }
    }
    for (int c = wrow_start_[i]; c < wrow_start_[i + 1]; ++c) {
      const LineWall& w = walls_[wc_wall_[c]];
      const double un = wall_overlap(i, w);
      if (un <= 0.0) continue;
      const PairConstants& pc = materials_.pair(material_[i], w.material);
      double k_n = pc.wall_normal_constant, k_s = pc.wall_shear_constant;
      if (law_ == ContactLaw::kHertzMindlin) {
        const double s = std::sqrt(2.0 * radius_[i] * un);
        k_n *= 1.5 * s;
        k_s *= s;
      }
      kn[i] += k_n;
      kr[i] += k_s * radius_[i] * radius_[i];
      if (choice_.rolling) kr[i] += pc.rolling_stiffness_factor * k_s * radius_[i] * radius_[i];
    }
  }
  double dt = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    if (!active_[i] || (fix_[i] & (kFixX | kFixY)) == (kFixX | kFixY)) continue;
    const Material& m = materials_[material_[i]];
    if (kn[i] > 0.0) {
      dt = std::min(dt, std::sqrt(mass_[i] / kn[i]));
      if (rotation_ && kr[i] > 0.0 && inv_inertia_[i] > 0.0)
        dt = std::min(dt, std::sqrt(1.0 / (inv_inertia_[i] * kr[i])));
    } else if (law_ == ContactLaw::kHertzMindlin) {
      dt = std::min(dt, hertz::rayleigh_time_step(radius_[i], m.density, m.shear_modulus,
                                                  m.poisson_ratio));
    } else if (m.linear_stiffness == LinearStiffness::kGiven) {
      dt = std::min(dt, std::sqrt(mass_[i] / m.normal_stiffness));
    } else {
      // Scale-free: a free particle's stiffest contact would be a wall, 2 E* x 1 m.
      dt = std::min(dt, std::sqrt(mass_[i] / (2.0 * m.effective_modulus)));
    }
  }
  return dt;
}

// ----------------------------------------------------------------------------------------
// Stepping
// ----------------------------------------------------------------------------------------

bool World::step() {
  if (!status_.ok()) {
    // A cancelled step computed nothing: once the request is cleared the World goes on.
    if (status_.state != WorldState::kCancelled || cancellation_requested()) return false;
    status_ = WorldStatus{};
  }
  if (cancellation_requested()) [[unlikely]] return cancel();
  if (!(dt_ > 0.0)) throw std::logic_error("World::step: time step not set");
  const double t0 = wall_seconds();
  if (need_rebuild_) rebuild();
  if (!balance_pairs_.covers(num_particles())) partition_rows();
  const double t1 = wall_seconds();
  dispatch_pair_forces();
  const double t2 = wall_seconds();
  dispatch_integrate();
  const double t3 = wall_seconds();
  finish_step();
  const double t4 = wall_seconds();
  pass_seconds_.rebuild += t1 - t0;
  pass_seconds_.pairs += t2 - t1;
  pass_seconds_.integrate += t3 - t2;
  pass_seconds_.other += t4 - t3;
  return status_.ok();
}

bool World::cancel() {
  status_.state = WorldState::kCancelled;
  status_.message = "cancelled at step " + std::to_string(step_count()) + " (the run was asked to stop)";
  status_.step = step_count();
  return false;
}

void World::finish_step() {
  // Resultant forces on line walls, summed in contact order; then move the walls.
  for (LineWall& w : walls_) w.force = Vec2{};
  for (std::size_t c = 0; c < wc_wall_.size(); ++c) walls_[wc_wall_[c]].force -= wc_force_[c];
  for (LineWall& w : walls_) {
    const Vec2 d = w.velocity * dt_;
    w.p1 += d;
    w.p2 += d;
    w.displacement += d;
  }
  // Bond breaks of this step, in bond order.
  std::size_t nb = 0;
  for (auto& tb : thread_breaks_) nb += tb.size();
  if (nb > 0) {
    const std::size_t first = breaks_.size();
    for (auto& tb : thread_breaks_) {
      for (BondBreak& b : tb) {  // report particle ids
        b.i = id_of_[b.i];
        b.j = id_of_[b.j];
      }
      breaks_.insert(breaks_.end(), tb.begin(), tb.end());
      tb.clear();
    }
    std::sort(breaks_.begin() + static_cast<std::ptrdiff_t>(first), breaks_.end(),
              [](const BondBreak& a, const BondBreak& b) { return a.bond < b.bond; });
    bonds_intact_ -= static_cast<int64_t>(nb);
  }
  balance_pairs_.end_step();
  balance_integrate_.end_step();
  ++step_;
  ++version_;
}

// ----------------------------------------------------------------------------------------
// Measurements
// ----------------------------------------------------------------------------------------

double World::wall_overlap(int i, const LineWall& w) const {
  const double d = norm(pos_[i] - closest_point_on_segment(w.p1, w.p2, pos_[i]));
  return crossed_wall(w, pos_[i]) ? radius_[i] + d : radius_[i] - d;
}

double World::kinetic_energy() const {
  return deterministic_sum(pos_.size(), [&](std::size_t i) {
    if (!active_[i]) return 0.0;
    const double rot = inv_inertia_[i] > 0.0 ? 0.5 * omega_[i] * omega_[i] / inv_inertia_[i] : 0.0;
    return 0.5 * mass_[i] * dot(vel_[i], vel_[i]) + rot;
  }, threads_);
}

ContactStats World::contact_stats() const {
  ContactStats s;
  const int n = num_particles();
  // The constructor builds the lists, so row_start_ and wrow_start_ always have n + 1 entries.
  for (int i = 0; i < n; ++i) {
    for (int p = row_start_[i]; p < row_start_[i + 1]; ++p) {
      const double un = pair_sum_r_[p] - norm(pos_[pair_j_[p]] - pos_[i]);
      if (un > 0.0) {
        ++s.contacts;
        s.max_overlap = std::max(s.max_overlap, un);
      }
    }
    for (int c = wrow_start_[i]; c < wrow_start_[i + 1]; ++c) {
      const LineWall& w = walls_[wc_wall_[c]];
      const double un = wall_overlap(i, w);
      if (un > 0.0) {
        ++s.wall_contacts;
        s.max_overlap = std::max(s.max_overlap, un);
      }
    }
  }
  return s;
}

EnergyBreakdown World::energy() const {
  EnergyBreakdown e;
  const int n = num_particles();
  for (int i = 0; i < n; ++i) {
    if (!active_[i]) continue;
    e.kinetic_translation += 0.5 * mass_[i] * dot(vel_[i], vel_[i]);
    if (inv_inertia_[i] > 0.0) e.kinetic_rotation += 0.5 * omega_[i] * omega_[i] / inv_inertia_[i];
    e.gravity_potential -= mass_[i] * dot(options_.gravity, pos_[i]);
  }
  if (row_start_.empty()) return e;
  const bool hertz = law_ == ContactLaw::kHertzMindlin;
  for (int i = 0; i < n; ++i) {
    for (int p = row_start_[i]; p < row_start_[i + 1]; ++p) {
      const double d = norm(pos_[pair_j_[p]] - pos_[i]);
      const double un = pair_sum_r_[p] - d;
      const int b = pair_bond_[p];
      const bool bonded = b >= 0 && bonds_[b].intact;
      if (un > 0.0) {
        e.normal_elastic += hertz ? 0.4 * pair_kn_[p] * un * un * std::sqrt(un)
                                  : 0.5 * pair_kn_[p] * un * un;
      }
      double ks = 0.0;
      if (bonded && bond_model_ == BondModel::kContact) {
        ks = bonds_[b].shear_stiffness;
        const double stretch = d - bonds_[b].length;
        if (stretch > 0.0) e.bond_elastic += 0.5 * bonds_[b].normal_stiffness * stretch * stretch;
      } else if (un > 0.0) {
        ks = hertz ? pair_ks_[p] * std::sqrt(un) : pair_ks_[p];
      }
      // A parallel bond stores its own energy beside the contact's (parallel_bond.h).
      if (bonded && bond_model_ == BondModel::kParallel) e.bond_elastic += parallel_[b].energy();
      if (ks > 0.0) e.shear_elastic += 0.5 * pair_shear_[p] * pair_shear_[p] / ks;
      if (choice_.rolling && un > 0.0 && ks > 0.0 && pair_roll_[p] != 0.0)
        e.rolling_elastic += 0.5 * pair_roll_[p] * pair_roll_[p] / (pair_roll_k_[p] * ks);
    }
    for (int c = wrow_start_[i]; c < wrow_start_[i + 1]; ++c) {
      const LineWall& w = walls_[wc_wall_[c]];
      const double un = wall_overlap(i, w);
      if (un <= 0.0) continue;
      const PairConstants& pc = materials_.pair(material_[i], w.material);
      if (hertz) {
        const double sq = std::sqrt(2.0 * radius_[i]);
        e.normal_elastic += 0.4 * pc.normal_constant * sq * un * un * std::sqrt(un);
        const double ks = pc.shear_constant * sq * std::sqrt(un);
        if (ks > 0.0) e.shear_elastic += 0.5 * wc_shear_[c] * wc_shear_[c] / ks;
      } else {
        e.normal_elastic += 0.5 * pc.wall_normal_constant * un * un;
        if (pc.wall_shear_constant > 0.0)
          e.shear_elastic += 0.5 * wc_shear_[c] * wc_shear_[c] / pc.wall_shear_constant;
      }
    }
  }
  return e;
}

Vec2 World::group_contact_force(int group) const {
  Vec2 f;
  for (int i = 0; i < num_particles(); ++i)
    if (active_[i] && group_[i] == group) f += contact_force_[i];
  return f;
}

std::vector<ContactView> World::contacts() const {
  std::vector<ContactView> out;
  if (row_start_.empty()) return out;
  for (int i = 0; i < num_particles(); ++i)
    for (int p = row_start_[i]; p < row_start_[i + 1]; ++p) {
      const int j = pair_j_[p];
      const Vec2 dx = pos_[j] - pos_[i];
      const double d = norm(dx);
      const double un = pair_sum_r_[p] - d;
      const int b = pair_bond_[p];
      const bool bonded = b >= 0 && bonds_[b].intact;
      if (un <= 0.0 && !bonded) continue;
      out.push_back(ContactView{id_of_[i], id_of_[j], dx * (1.0 / d),
                                Vec2{pair_force_[p].fx, pair_force_[p].fy}, un, bonded});
    }
  return out;
}

bool World::vector_pairs_compiled() { return DEMCAL_PAIR_SIMD != 0; }

}  // namespace demcal

#include "solver/step_kernels.inc"
