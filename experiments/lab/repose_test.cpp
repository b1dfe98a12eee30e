#include "experiments/lab/repose_test.h"

#include "experiments/biaxial/quasi_static.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "experiments/biaxial/biaxial_test.h"
#include "experiments/lab/lab_world.h"
#include "experiments/scene/wall_clock.h"
#include "solver/mass_model.h"
#include "solver/world.h"

namespace demcal::lab {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDegPerRad = 180.0 / M_PI;
// The side walls are withdrawn this many base lengths outwards, far from any particle.
constexpr double kWithdrawal = 10.0;
// A profile never has more bins than this (a bin width far below the particle size is a
// mistake, not a measurement).
constexpr double kMaxBins = 1e7;

// Wall indices of the test's World.
enum Wall { kBase, kLeftSide, kRightSide };
// Material indices.
enum MaterialId { kParticles, kBaseMaterial, kSideMaterial };

std::string format(const char* fmt, auto... args) {
  char buf[768];
  std::snprintf(buf, sizeof(buf), fmt, args...);
  return buf;
}

// The fit of one flank from the bins [from, to) of the profile (see fit_heap).
FlankFit fit_flank(const SurfaceProfile& p, int from, int to, double low, double high, int min_points) {
  FlankFit f;
  f.line.slope = f.line.intercept = kNaN;
  f.angle_deg = f.r_squared = f.rms_residual = kNaN;
  f.x_min = f.x_max = kNaN;
  std::vector<double> x, y;
  for (int k = std::max(from, 0); k < std::min(to, p.size()); ++k) {
    if (p.count[k] == 0 || p.height[k] < low || p.height[k] > high) continue;
    x.push_back(p.x[k]);
    y.push_back(p.height[k]);
  }
  f.points = static_cast<int>(x.size());
  if (f.points < std::max(min_points, 2)) return f;
  f.line = fit_line(x, y, 0, f.points);
  if (!f.line.ok()) return f;
  double mean_y = 0.0;
  for (double v : y) mean_y += v;
  mean_y /= f.points;
  double ss_res = 0.0, ss_tot = 0.0;
  for (int k = 0; k < f.points; ++k) {
    const double e = y[k] - (f.line.intercept + f.line.slope * x[k]);
    ss_res += e * e;
    ss_tot += (y[k] - mean_y) * (y[k] - mean_y);
  }
  f.angle_deg = std::atan(std::abs(f.line.slope)) * kDegPerRad;
  f.r_squared = ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : kNaN;
  f.rms_residual = std::sqrt(ss_res / f.points);
  f.x_min = *std::min_element(x.begin(), x.end());
  f.x_max = *std::max_element(x.begin(), x.end());
  return f;
}

// Ids of the active particles whose top lies below the base line: they went over its ends.
std::vector<int> below_base(const World& world, double base_y) {
  std::vector<int> out;
  const auto& p = world.positions();
  const auto& r = world.radii();
  for (int i = 0; i < world.num_particles(); ++i)
    if (world.active(i) && p[i].y + r[i] < base_y) out.push_back(i);
  return out;
}

// The solver's critical time step of the smallest particle of the mix without any contact
// (World::critical_time_step of a World of that one particle) [s]: an upper bound of the
// step of a packing, whose contacts only shorten it.
double free_particle_time_step(const DemMaterial& material, double friction) {
  WorldSetup setup;
  setup.options.mass_model = material.mass_model;
  setup.options.thickness = material.mass_model == MassModel::kDisc ? material.thickness : 0.0;
  setup.options.threads = 1;
  setup.materials = {material.contact_material(friction)};
  ParticleInit p;
  p.radius = material.min_radius();
  setup.particles = {p};
  World world(std::move(setup));
  return world.critical_time_step();
}

void set_flank_figures(LabResult& r, const char* side, const FlankFit& f) {
  const std::string k = std::string("fit_") + side + "_";
  r.run[k + "points"] = {static_cast<double>(f.points), "-", std::string("surface points of the ") + side + " flank fit"};
  r.run[k + "slope"] = {f.line.slope, "-", "d surface_height / d x of the fitted line"};
  r.run[k + "intercept"] = {f.line.intercept, "m", "surface_height of the fitted line at x = 0"};
  r.run[k + "r_squared"] = {f.r_squared, "-", "coefficient of determination of the fit"};
  r.run[k + "rms_residual"] = {f.rms_residual, "m", "rms distance of the fitted points from the line (vertical)"};
  r.run[k + "x_min"] = {f.x_min, "m", "smallest x of the fitted points"};
  r.run[k + "x_max"] = {f.x_max, "m", "largest x of the fitted points"};
}

}  // namespace

bool ReposeOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  auto non_negative = [](double v) { return v >= 0.0 && std::isfinite(v); };
  if (!positive(width) || !positive(height)) return fail("width and height must be > 0 [m]");
  if (!non_negative(compaction_stress)) return fail("compaction_stress must be >= 0 [Pa] (0 = half the weight stress)");
  if (!positive(gravity)) return fail("gravity must be > 0 [m/s^2]");
  if (friction && !non_negative(*friction)) return fail("friction must be >= 0");
  if (base_friction && !non_negative(*base_friction)) return fail("base_friction must be >= 0");
  if (!non_negative(base_length)) return fail("base_length must be >= 0 [m] (0 = 3 x width)");
  if (base_length > 0.0 && base_length < width)
    return fail(format("base_length = %.4g m is shorter than the block (width %.4g m)", base_length, width));
  if (!non_negative(dt)) return fail("dt must be >= 0 [s] (0 = dt_safety x critical step)");
  if (!(dt_safety > 0.0 && dt_safety <= 1.0)) return fail("dt_safety must be in (0, 1]");
  if (!positive(settle_quasi_static_ratio)) return fail("settle_quasi_static_ratio must be > 0");
  if (settle_max_steps < 0) return fail("settle_max_steps must be >= 0");
  if (check_every < 1) return fail("check_every must be >= 1");
  if (!positive(rest_energy_ratio)) return fail("rest_energy_ratio must be > 0");
  if (!non_negative(rest_window)) return fail("rest_window must be >= 0 [s]");
  if (!non_negative(min_collapse_time)) return fail("min_collapse_time must be >= 0 [s] (0 = 2 sqrt(2 H0 / g))");
  if (!positive(max_collapse_time)) return fail("max_collapse_time must be > 0 [s]");
  if (!non_negative(bin_width)) return fail("bin_width must be >= 0 [m] (0 = the largest diameter)");
  if (!(fit_low_fraction >= 0.0 && fit_low_fraction < fit_high_fraction && fit_high_fraction < 1.0))
    return fail("fit fractions must satisfy 0 <= fit_low_fraction < fit_high_fraction < 1");
  if (min_fit_points < 2) return fail("min_fit_points must be >= 2");
  if (max_steps < 0) return fail("max_steps must be >= 0 (0 = no limit)");
  if (min_particles < 1) return fail("min_particles must be >= 1");
  if (threads < 0) return fail("threads must be >= 0");
  if (!(energy_growth_factor > 1.0)) return fail("energy_growth_factor must be > 1");
  biaxial::SpecimenOptions s = specimen;
  s.width = width;
  s.height = height;
  s.compaction_stress = compaction_stress > 0.0 ? compaction_stress : 1.0;  // resolved per material
  s.dt = dt;
  s.dt_safety = dt_safety;
  s.threads = threads;
  std::string e;
  if (!s.IsValid(&e)) return fail("specimen: " + e);
  return true;
}

std::map<std::string, Property> describe(const ReposeOptions& o) {
  auto count = [](int64_t v) { return static_cast<double>(v); };
  return {
      {"width", {o.width, "m", "block width W0 before compaction"}},
      {"height", {o.height, "m", "block height H0 before compaction"}},
      {"compaction_stress", {o.compaction_stress, "Pa", "compaction stress of the block (0 = half the weight stress)"}},
      {"specimen.target_packing", {o.specimen.target_packing, "-", "disc-area fraction that sets the count"}},
      {"gravity", {o.gravity, "m/s^2", "gravity along -y"}},
      {"friction", {o.friction.value_or(kNaN), "-", "particle friction (null = the material's)"}},
      {"base_friction", {o.base_friction.value_or(kNaN), "-", "base friction (null = the particle friction)"}},
      {"base_length", {o.base_length, "m", "length of the base (0 = 3 x width)"}},
      {"dt", {o.dt, "s", "time step (0 = dt_safety x critical step)"}},
      {"dt_safety", {o.dt_safety, "-", "dt / critical time step"}},
      {"settle_quasi_static_ratio", {o.settle_quasi_static_ratio, "-", "unbalanced force ratio (gravity counted) that ends the settling"}},
      {"settle_max_steps", {count(o.settle_max_steps), "steps", "settling step limit"}},
      {"check_every", {count(o.check_every), "steps", "steps between two checks"}},
      {"rest_energy_ratio", {o.rest_energy_ratio, "-", "K / (M g d) below which the heap is at rest"}},
      {"rest_window", {o.rest_window, "s", "time the rest ratio must stay below its threshold"}},
      {"min_collapse_time", {o.min_collapse_time, "s", "earliest end of the collapse (0 = 2 sqrt(2 H0 / g))"}},
      {"max_collapse_time", {o.max_collapse_time, "s", "collapse time limit"}},
      {"bin_width", {o.bin_width, "m", "surface bin width (0 = the largest diameter)"}},
      {"fit_low_fraction", {o.fit_low_fraction, "-", "lowest fitted surface height / heap height"}},
      {"fit_high_fraction", {o.fit_high_fraction, "-", "highest fitted surface height / heap height"}},
      {"min_fit_points", {count(o.min_fit_points), "-", "surface points a flank fit needs"}},
      {"max_steps", {count(o.max_steps), "steps", "settling + collapse step limit (0 = none)"}},
      {"min_particles", {count(o.min_particles), "-", "smallest block accepted"}},
  };
}

double weight_stress(const DemMaterial& m, double packing, double gravity, double height) {
  double mass = 0.0, area = 0.0, r2 = 0.0, r3 = 0.0;
  for (const material::ParticleSize& s : m.sizes) {
    mass += s.fraction * particle_mass(m.mass_model, s.radius, m.density, m.thickness);
    area += s.fraction * M_PI * s.radius * s.radius;
    r2 += s.fraction * s.radius * s.radius;
    r3 += s.fraction * s.radius * s.radius * s.radius;
  }
  if (!(area > 0.0) || !(r2 > 0.0)) return kNaN;
  const double t = m.thickness_rule == material::ThicknessRule::kGiven ? m.thickness
                                                                        : 4.0 / 3.0 * r3 / r2 * packing;
  return packing * (mass / area) * gravity * height / t;
}

double gravity_unbalanced_force_ratio(const World& world, const Vec2& gravity) {
  return biaxial::unbalanced_force_ratio(world, world.num_particles(), gravity);
}

double rest_ratio(const World& world, double gravity) {
  const auto& mass = world.masses();
  const auto& r = world.radii();
  double total_mass = 0.0, diameters = 0.0;
  int n = 0;
  for (int i = 0; i < world.num_particles(); ++i) {
    if (!world.active(i)) continue;
    total_mass += mass[i];
    diameters += 2.0 * r[i];
    ++n;
  }
  if (n == 0 || !(total_mass > 0.0)) return 0.0;
  return world.kinetic_energy() / (total_mass * gravity * (diameters / n));
}

SurfaceProfile surface_profile(const std::vector<Vec2>& centres, const std::vector<double>& radii, double base_y,
                               double x_left, double x_right, double bin_width) {
  SurfaceProfile p;
  p.x_left = x_left;
  p.bin_width = bin_width;
  if (!(bin_width > 0.0) || !(x_right > x_left) || !std::isfinite(x_right - x_left)) return p;
  const double bins = std::ceil((x_right - x_left) / bin_width);
  if (!(bins <= kMaxBins)) return p;
  const int n = std::max(1, static_cast<int>(bins));
  p.x.resize(n);
  for (int k = 0; k < n; ++k) {
    const double lo = x_left + k * bin_width;
    p.x[k] = 0.5 * (lo + std::min(x_right, lo + bin_width));
  }
  p.height.assign(n, 0.0);
  p.count.assign(n, 0);
  p.left_edge.assign(n, kNaN);
  p.right_edge.assign(n, kNaN);
  const std::size_t m = std::min(centres.size(), radii.size());
  for (std::size_t i = 0; i < m; ++i) {
    const Vec2& c = centres[i];
    if (!(c.x >= x_left && c.x <= x_right)) continue;
    const int k = std::min(n - 1, static_cast<int>((c.x - x_left) / bin_width));
    const double top = c.y + radii[i] - base_y;
    if (p.count[k] == 0) {
      p.height[k] = top;
      p.left_edge[k] = c.x - radii[i];
      p.right_edge[k] = c.x + radii[i];
    } else {
      p.height[k] = std::max(p.height[k], top);
      p.left_edge[k] = std::min(p.left_edge[k], c.x - radii[i]);
      p.right_edge[k] = std::max(p.right_edge[k], c.x + radii[i]);
    }
    ++p.count[k];
  }
  return p;
}

HeapFit fit_heap(const SurfaceProfile& p, double low_fraction, double high_fraction, int min_points) {
  HeapFit h;
  h.height = h.crest_x = h.width = kNaN;
  h.angle_deg = kNaN;
  h.left = h.right = fit_flank(p, 0, 0, 0.0, 0.0, 2);  // not fitted
  int crest = -1;
  for (int k = 0; k < p.size(); ++k)
    if (p.count[k] > 0 && (crest < 0 || p.height[k] > p.height[crest])) crest = k;
  if (crest < 0 || !(p.height[crest] > 0.0)) {
    h.message = "no particle above the base";
    return h;
  }
  h.height = p.height[crest];
  h.crest_x = p.x[crest];
  h.first_bin = h.last_bin = crest;
  while (h.first_bin > 0 && p.count[h.first_bin - 1] > 0) --h.first_bin;
  while (h.last_bin + 1 < p.size() && p.count[h.last_bin + 1] > 0) ++h.last_bin;
  h.width = p.right_edge[h.last_bin] - p.left_edge[h.first_bin];
  const double low = low_fraction * h.height, high = high_fraction * h.height;
  int left_end = h.first_bin;  // the first bin that reaches `high`
  while (left_end <= h.last_bin && p.height[left_end] < high) ++left_end;
  int right_begin = h.last_bin;  // the last bin that reaches it
  while (right_begin >= h.first_bin && p.height[right_begin] < high) --right_begin;
  h.left = fit_flank(p, h.first_bin, left_end, low, high, min_points);
  h.right = fit_flank(p, right_begin + 1, h.last_bin + 1, low, high, min_points);
  for (const auto& [name, f] : {std::pair<const char*, const FlankFit*>{"left", &h.left}, {"right", &h.right}}) {
    if (f->ok()) continue;
    if (!h.message.empty()) h.message += "; ";
    h.message += format("the %s flank has %d surface points between %.3g and %.3g m (%.0f %% and %.0f %% of the heap "
                        "height %.4g m), fewer than min_fit_points = %d or all at one x",
                        name, f->points, low, high, 100.0 * low_fraction, 100.0 * high_fraction, h.height,
                        min_points);
  }
  if (h.ok()) h.angle_deg = 0.5 * (h.left.angle_deg + h.right.angle_deg);
  return h;
}

biaxial::SpecimenOptions repose_specimen_options(const DemMaterial& material, const ReposeOptions& o,
                                                 uint64_t seed) {
  biaxial::SpecimenOptions s = o.specimen;
  s.width = o.width;
  s.height = o.height;
  s.compaction_stress = o.compaction_stress > 0.0
                            ? o.compaction_stress
                            : 0.5 * weight_stress(material, s.target_packing, o.gravity, o.height);
  s.seed = seed;
  s.threads = o.threads;
  s.dt = o.dt;
  s.dt_safety = o.dt_safety;
  return s;
}

LabResult run_repose_test(const DemMaterial& material, const biaxial::Specimen& block, const ReposeOptions& o) {
  const auto start = scene::WallClock::now();
  LabResult r;
  r.test = "repose";
  r.seed = block.seed;
  r.particles = block.size();
  int64_t stepped = 0;          // settling + collapse steps
  double particle_steps = 0.0;  // sum over those steps of the active particles
  double stepping_time = 0.0;   // their wall-clock time [s]
  auto finish = [&](LabResult::Status status, const std::string& message) -> LabResult {
    r.status = status;
    r.message = message;
    r.steps = stepped;
    r.seconds = scene::seconds_since(start);
    if (stepping_time > 0.0) r.particle_steps_per_second = particle_steps / stepping_time;
    return std::move(r);
  };

  std::string err;
  if (!o.IsValid(&err)) return finish(LabResult::kInvalidInput, "options: " + err);
  if (!material.IsValid(&err)) return finish(LabResult::kInvalidInput, "material: " + err);
  if (!block.ok())
    return finish(LabResult::kSpecimenFailed, std::string("block: ") + biaxial::to_string(block.status) +
                                                  (block.message.empty() ? "" : ": " + block.message));
  if (block.size() < o.min_particles)
    return finish(LabResult::kInvalidInput,
                  format("the block has %d particles, fewer than min_particles = %d: too small a heap to measure "
                         "a slope; use a larger block",
                         block.size(), o.min_particles));

  try {
    const double mu = o.friction.value_or(material.friction);
    const double mu_base = o.base_friction.value_or(mu);
    const double g = o.gravity;
    const Vec2 gravity{0.0, -g};
    const bool bonds_ignored = material.bonded;
    const biaxial::BoxGeometry& box = block.box;
    const double centre_x = 0.5 * (box.left + box.right);
    const double base_length = o.base_length > 0.0 ? o.base_length : 3.0 * o.width;
    const double base_y = box.bottom;
    const double base_left = centre_x - 0.5 * base_length, base_right = centre_x + 0.5 * base_length;
    double r_max = 0.0;
    for (const biaxial::SpecimenParticle& p : block.particles) r_max = std::max(r_max, p.radius);

    r.run["thickness"] = {biaxial::stress_thickness(material, block), "m", "stress thickness t"};
    r.run["friction"] = {mu, "-", "particle friction"};
    r.run["base_friction"] = {mu_base, "-", "friction of the base"};
    r.run["base_contact_friction"] = {std::min(mu, mu_base), "-", "friction of a particle-base contact (the smaller)"};
    r.run["gravity"] = {g, "m/s^2", "gravity along -y"};
    r.run["bonds_ignored"] = {bonds_ignored ? 1.0 : 0.0, "-", "1: the material gives bonds; the test makes none"};
    r.run["compaction_stress"] = {block.compaction_stress, "Pa", "compaction stress of the block"};
    r.run["packing"] = {block.packing, "-", "disc-area fraction of the compacted block"};
    r.run["specimen_steps"] = {static_cast<double>(block.steps), "steps", "preparation steps"};
    r.run["specimen_seconds"] = {block.build_time_s, "s", "preparation wall-clock time"};
    r.run["base_length"] = {base_length, "m", "length of the base"};
    r.run["base_y"] = {base_y, "m", "height of the base line (surface heights are above it)"};
    r.run["base_left"] = {base_left, "m", "left end of the base"};
    r.run["base_right"] = {base_right, "m", "right end of the base"};

    // 2. The World: particles, base, side walls, gravity.
    WorldSetup setup;
    setup.options.mass_model = material.mass_model;
    setup.options.thickness = material.mass_model == MassModel::kDisc ? material.thickness : 0.0;
    setup.options.gravity = gravity;
    setup.options.threads = o.threads;
    setup.options.energy_growth_factor = o.energy_growth_factor;
    setup.options.lost_particles = LostParticlePolicy::kRemove;
    Material base = material.contact_material(mu_base);
    base.name = "base";
    Material side = material.contact_material(0.0);
    side.name = "side wall";
    setup.materials = {material.contact_material(mu), base, side};
    for (const biaxial::SpecimenParticle& p : block.particles) {
      ParticleInit q;
      q.position = p.position;
      q.velocity = p.velocity;
      q.omega = p.omega;
      q.radius = p.radius;
      q.material = kParticles;
      setup.particles.push_back(q);
    }
    const double side_bottom = base_y - 2.0 * r_max, side_top = box.top + box.height();
    auto wall = [](const char* name, Vec2 p1, Vec2 p2, int material_id) {
      LineWall w;
      w.name = name;
      w.p1 = p1;
      w.p2 = p2;
      w.material = material_id;
      return w;
    };
    setup.walls = {wall("base", {base_left, base_y}, {base_right, base_y}, kBaseMaterial),
                   wall("left side", {box.left, side_bottom}, {box.left, side_top}, kSideMaterial),
                   wall("right side", {box.right, side_bottom}, {box.right, side_top}, kSideMaterial)};
    World world(std::move(setup));

    auto choose_dt = [&](const char* phase, double& critical) {
      critical = world.critical_time_step();
      const double dt = o.dt > 0.0 ? o.dt : o.dt_safety * critical;
      if (!(dt > 0.0) || !std::isfinite(dt))
        throw std::invalid_argument(format("no usable time step at the %s (critical step %.4g s)", phase, critical));
      world.set_time_step(dt);
      return dt;
    };
    const double min_collapse_time = o.min_collapse_time > 0.0 ? o.min_collapse_time : 2.0 * std::sqrt(2.0 * box.height() / g);
    r.run["min_collapse_time"] = {min_collapse_time, "s", "earliest end of the collapse"};
    // The steps the collapse needs at least, against max_steps.
    auto too_small_dt = [&](double dt, double critical, const char* phase) -> std::string {
      const double needed = (min_collapse_time + o.rest_window) / dt;
      if (o.max_steps == 0 || static_cast<double>(stepped) + needed <= static_cast<double>(o.max_steps)) return "";
      return format("time step limit at the %s: dt = %.4g s (critical step %.4g s) needs %.4g steps for the minimum "
                    "collapse time %.4g s and the rest window, more than max_steps = %lld; the contacts are too stiff "
                    "for this block (or raise max_steps)",
                    phase, dt, critical, needed, min_collapse_time, static_cast<long long>(o.max_steps));
    };
    auto unstable = [&](const char* phase) {
      return finish(LabResult::kUnstable,
                    std::string(phase) + ": " + to_string(world.status().state) + ": " + world.status().message);
    };
    auto lost = [&] {
      r.run["particles_lost"] = {static_cast<double>(world.num_particles() - world.num_active()), "-",
                                 "particles that fell off the base or left the domain (removed)"};
    };

    double critical_settle = 0.0;
    const double dt_settle = choose_dt("settling", critical_settle);
    r.run["dt_settle"] = {dt_settle, "s", "time step of the settling"};
    r.run["dt_critical_settle"] = {critical_settle, "s", "critical time step at the start of the settling"};
    if (const std::string m = too_small_dt(dt_settle, critical_settle, "start"); !m.empty())
      return finish(LabResult::kNotFinished, m);

    // 2. Settling under gravity between the side walls.
    const auto settle_start = scene::WallClock::now();
    int64_t settle_steps = 0;
    double settle_ratio = gravity_unbalanced_force_ratio(world, gravity);
    bool settled = false;
    while (settle_steps < o.settle_max_steps) {
      if (o.max_steps > 0 && stepped >= o.max_steps) {
        stepping_time += scene::seconds_since(settle_start);
        return finish(LabResult::kNotFinished, format("max_steps = %lld reached while settling",
                                                      static_cast<long long>(o.max_steps)));
      }
      particle_steps += world.num_active();
      if (!world.step()) {
        stepping_time += scene::seconds_since(settle_start);
        lost();
        return unstable("settling");
      }
      ++settle_steps;
      ++stepped;
      if (settle_steps % o.check_every == 0) {
        settle_ratio = gravity_unbalanced_force_ratio(world, gravity);
        if (settle_ratio < o.settle_quasi_static_ratio) {
          settled = true;
          break;
        }
      }
    }
    stepping_time += scene::seconds_since(settle_start);
    const Extent settled_extent = active_extent(world);
    r.run["settling_steps"] = {static_cast<double>(settle_steps), "steps", "settling steps"};
    r.run["settling_unbalanced_force_ratio"] = {settle_ratio, "-", "at the end of the settling (gravity counted)"};
    r.run["settled"] = {settled ? 1.0 : 0.0, "-", "1: quasi-static before settle_max_steps"};
    r.run["block_width"] = {settled_extent.right - settled_extent.left, "m", "width of the settled block"};
    r.run["block_height"] = {settled_extent.top - base_y, "m", "height of the settled block above the base"};

    // 3. Release: the side walls are withdrawn within one step.
    double critical_collapse = 0.0;
    const double dt = choose_dt("release", critical_collapse);
    r.run["dt"] = {dt, "s", "time step of the collapse"};
    r.run["dt_critical"] = {critical_collapse, "s", "critical time step at the release"};
    if (const std::string m = too_small_dt(dt, critical_collapse, "release"); !m.empty())
      return finish(LabResult::kNotFinished, m);
    const double withdrawal = kWithdrawal * base_length;
    world.walls()[kLeftSide].velocity = Vec2{-withdrawal / dt, 0.0};
    world.walls()[kRightSide].velocity = Vec2{withdrawal / dt, 0.0};

    // 4. Collapse until at rest.
    const auto collapse_start = scene::WallClock::now();
    Curve& history = r.tables["history"];
    history.columns = {"time[s]", "rest_ratio[-]", "particles[-]"};
    int64_t collapse_steps = 0;
    double collapse_time = 0.0, ratio = kNaN, quiet_since = -1.0;
    bool at_rest = false;
    std::string end_message;
    LabResult::Status end = LabResult::kOk;
    while (true) {
      if (o.max_steps > 0 && stepped >= o.max_steps) {
        end = LabResult::kNotFinished;
        end_message = format("max_steps = %lld reached %.4g s into the collapse (rest ratio %.3g)",
                             static_cast<long long>(o.max_steps), collapse_time, ratio);
        break;
      }
      if (collapse_time >= o.max_collapse_time) {
        end = LabResult::kNotFinished;
        end_message = format("not at rest after max_collapse_time = %.4g s: rest ratio K / (M g d) = %.3g (threshold "
                             "%.3g)",
                             o.max_collapse_time, ratio, o.rest_energy_ratio);
        break;
      }
      particle_steps += world.num_active();
      if (!world.step()) {
        stepping_time += scene::seconds_since(collapse_start);
        lost();
        return unstable("collapse");
      }
      if (collapse_steps == 0) {
        world.walls()[kLeftSide].velocity = Vec2{};
        world.walls()[kRightSide].velocity = Vec2{};
      }
      ++collapse_steps;
      ++stepped;
      collapse_time += dt;
      if (collapse_steps % o.check_every != 0) continue;
      world.remove_particles(below_base(world, base_y));
      if (world.num_active() == 0) {
        end = LabResult::kNotFinished;
        end_message = format("every particle left the base within %.4g s: no heap", collapse_time);
        break;
      }
      ratio = rest_ratio(world, g);
      history.rows.push_back({collapse_time, ratio, static_cast<double>(world.num_active())});
      if (collapse_time >= min_collapse_time && ratio < o.rest_energy_ratio) {
        if (quiet_since < 0.0) quiet_since = collapse_time;
        if (collapse_time - quiet_since >= o.rest_window) {
          at_rest = true;
          end_message = format("at rest after %.4g s of collapse (%lld steps): K / (M g d) < %.3g for %.4g s",
                               collapse_time, static_cast<long long>(collapse_steps), o.rest_energy_ratio,
                               collapse_time - quiet_since);
          break;
        }
      } else {
        quiet_since = -1.0;
      }
    }
    stepping_time += scene::seconds_since(collapse_start);
    world.remove_particles(below_base(world, base_y));
    lost();
    r.run["collapse_steps"] = {static_cast<double>(collapse_steps), "steps", "steps from the release to the end"};
    r.run["collapse_time"] = {collapse_time, "s", "time from the release to the end"};
    r.run["final_rest_ratio"] = {ratio, "-", "K / (M g d) at the last check"};
    r.run["particles_final"] = {static_cast<double>(world.num_active()), "-", "particles of the heap at the end"};
    r.tables["particles"] = particles_table(world);

    // 5. Measurement.
    std::vector<Vec2> centres;
    std::vector<double> radii;
    for (int i = 0; i < world.num_particles(); ++i) {
      if (!world.active(i)) continue;
      centres.push_back(world.positions()[i]);
      radii.push_back(world.radii()[i]);
    }
    const double bin_width = o.bin_width > 0.0 ? o.bin_width : 2.0 * r_max;
    const SurfaceProfile profile = surface_profile(centres, radii, base_y, base_left, base_right, bin_width);
    r.curve.columns = {"x[m]", "surface_height[m]"};
    for (int k = 0; k < profile.size(); ++k) r.curve.rows.push_back({profile.x[k], profile.height[k]});
    const HeapFit heap = fit_heap(profile, o.fit_low_fraction, o.fit_high_fraction, o.min_fit_points);
    r.run["bin_width"] = {bin_width, "m", "surface bin width"};
    r.run["crest_x"] = {heap.crest_x, "m", "x of the highest surface bin"};
    set_flank_figures(r, "left", heap.left);
    set_flank_figures(r, "right", heap.right);
    r.properties["repose_angle_deg"] = {heap.angle_deg, "deg", "mean of the two flank angles"};
    r.properties["repose_angle_left_deg"] = {heap.left.angle_deg, "deg",
                                             "atan(|slope|) of the left flank's least-squares line (15-85 % of the height)"};
    r.properties["repose_angle_right_deg"] = {heap.right.angle_deg, "deg",
                                              "atan(|slope|) of the right flank's least-squares line (15-85 % of the height)"};
    r.properties["heap_height"] = {heap.height, "m", "highest surface point above the base"};
    r.properties["heap_width"] = {heap.width, "m", "extent of the deposit on the base"};

    if (!settled)
      end_message += format("; the block was not quasi-static after settle_max_steps = %lld (ratio %.3g)",
                            static_cast<long long>(o.settle_max_steps), settle_ratio);
    if (!at_rest && !(std::min(mu, mu_base) > 0.0))
      end_message += "; frictionless grains on the base spread without end (the angle so far is reported)";
    if (bonds_ignored) end_message += "; the material's bonds are ignored (an angle of repose is of the grains)";
    if (!at_rest) return finish(end, end_message);
    for (const auto& [name, p] : r.properties)
      if (!std::isfinite(p.value))
        return finish(LabResult::kNotFinished, end_message + "; but " + name + " could not be measured: " +
                                                   (heap.message.empty() ? "no heap" : heap.message));
    return finish(LabResult::kOk, end_message);
  } catch (const std::exception& e) {
    return finish(LabResult::kInvalidInput, std::string("the test could not be set up: ") + e.what());
  }
}

LabResult run_repose_test(const DemMaterial& material, const ReposeOptions& options, uint64_t seed) {
  const auto start = scene::WallClock::now();
  LabResult r;
  r.test = "repose";
  r.seed = seed;
  r.status = LabResult::kInvalidInput;
  std::string err;
  if (!options.IsValid(&err)) {
    r.message = "options: " + err;
    return r;
  }
  if (!material.IsValid(&err)) {
    r.message = "material: " + err;
    return r;
  }
  // A block too small for the count is refused before it is built (the count is the
  // preparation's: target_packing x box area / mean disc area).
  const biaxial::SpecimenOptions so = repose_specimen_options(material, options, seed);
  const double expected = so.target_packing * so.width * so.height / (M_PI * material.mean_square_radius());
  if (expected < options.min_particles) {
    r.message = format("a block of %.4g m x %.4g m holds about %.0f particles of the material's mix, fewer than "
                       "min_particles = %d: too small a heap to measure a slope; use a larger block",
                       so.width, so.height, expected, options.min_particles);
    return r;
  }
  // A time step so small that the collapse cannot finish within max_steps is found before
  // the block is built (the preparation of a very stiff material is long and then fails).
  try {
    const double bound = free_particle_time_step(material, options.friction.value_or(material.friction));
    const double dt = options.dt > 0.0 ? options.dt : options.dt_safety * bound;
    const double min_time = options.min_collapse_time > 0.0 ? options.min_collapse_time
                                                            : 2.0 * std::sqrt(2.0 * options.height / options.gravity);
    const double needed = (min_time + options.rest_window) / dt;
    if (options.max_steps > 0 && needed > static_cast<double>(options.max_steps)) {
      r.status = LabResult::kNotFinished;
      r.message = format("time step limit: dt = %.4g s (the critical step of a free smallest particle is %.4g s; a "
                         "packing's is shorter) needs at least %.4g steps for the minimum collapse time %.4g s and the "
                         "rest window, more than max_steps = %lld; the contacts are too stiff for this block (or "
                         "raise max_steps); nothing run",
                         dt, bound, needed, min_time, static_cast<long long>(options.max_steps));
      r.seconds = scene::seconds_since(start);
      return r;
    }
  } catch (const std::exception& e) {
    r.message = std::string("the test could not be set up: ") + e.what();
    return r;
  }
  const biaxial::Specimen block = biaxial::build_specimen(material, so);
  r = run_repose_test(material, block, options);
  r.seed = seed;
  if (block.status == biaxial::Specimen::kInvalidInput) r.status = LabResult::kInvalidInput;
  r.seconds = scene::seconds_since(start);
  return r;
}

LabTestFunction repose_test(const ReposeOptions& options) {
  return [options](const DemMaterial& material, uint64_t seed, int threads) {
    ReposeOptions o = options;
    o.threads = threads;
    return run_repose_test(material, o, seed);
  };
}

}  // namespace demcal::lab
