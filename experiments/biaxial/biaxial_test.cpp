#include "experiments/biaxial/biaxial_test.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "experiments/biaxial/box_walls.h"
#include "experiments/biaxial/quasi_static.h"
#include "solver/world.h"
#include "solver/mass_model.h"
#include "experiments/scene/wall_clock.h"

namespace demcal::biaxial {

using scene::seconds_since;

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int64_t kDtUpdateEvery = 1000;  // steps between dt re-evaluations with dt_safety

std::string format(const char* fmt, auto... args) {
  char buf[512];
  std::snprintf(buf, sizeof(buf), fmt, args...);
  return buf;
}

// Wall-derived quantities of one step, and their running mean over a window.
struct WallSample {
  double axial_strain = 0.0, lateral_strain = 0.0, volumetric_strain = 0.0;
  double sigma1 = 0.0, sigma3 = 0.0, width = 0.0, height = 0.0;
  double sigma_bottom = 0.0, sigma_top = 0.0;
};
struct WallMean {
  WallSample sum;
  int count = 0;
  void add(const WallSample& w) {
    sum.axial_strain += w.axial_strain;
    sum.lateral_strain += w.lateral_strain;
    sum.volumetric_strain += w.volumetric_strain;
    sum.sigma1 += w.sigma1;
    sum.sigma3 += w.sigma3;
    sum.width += w.width;
    sum.height += w.height;
    sum.sigma_bottom += w.sigma_bottom;
    sum.sigma_top += w.sigma_top;
    ++count;
  }
  WallSample mean() const {
    const double f = count > 0 ? 1.0 / count : 0.0;
    return WallSample{sum.axial_strain * f, sum.lateral_strain * f, sum.volumetric_strain * f,
                      sum.sigma1 * f,       sum.sigma3 * f,         sum.width * f,
                      sum.height * f,       sum.sigma_bottom * f,   sum.sigma_top * f};
  }
};

// Counts the breaks recorded since `seen` by mode.
void count_breaks(const World& world, std::size_t& seen, int64_t& tension, int64_t& shear) {
  const auto& breaks = world.bond_breaks();
  for (; seen < breaks.size(); ++seen)
    (breaks[seen].mode == BreakMode::kTension ? tension : shear) += 1;
}

// E and nu at half the peak, from the rows (first crossing, linear interpolation).
void secant_moduli(BiaxialResult& r) {
  r.youngs_modulus = r.poisson_ratio = kNaN;
  const double half = 0.5 * r.peak_deviator;
  if (!(half > 0.0)) return;
  for (std::size_t k = 1; k < r.rows.size(); ++k) {
    const BiaxialRow& a = r.rows[k - 1];
    const BiaxialRow& b = r.rows[k];
    if (b.deviator < half) continue;
    const double f = b.deviator > a.deviator ? (half - a.deviator) / (b.deviator - a.deviator) : 1.0;
    const double fc = std::clamp(f, 0.0, 1.0);
    const double ea = a.axial_strain + fc * (b.axial_strain - a.axial_strain);
    const double el = a.lateral_strain + fc * (b.lateral_strain - a.lateral_strain);
    if (ea > 0.0) {
      r.youngs_modulus = half / ea;
      r.poisson_ratio = -el / ea;
    }
    return;
  }
}

void residual(BiaxialResult& r) {
  r.residual_deviator = kNaN;
  if (r.rows.empty()) return;
  const double from = 0.9 * r.final_axial_strain;
  double sum = 0.0;
  int n = 0;
  for (const BiaxialRow& row : r.rows)
    if (row.axial_strain >= from) {
      sum += row.deviator;
      ++n;
    }
  // A loading shorter than an output interval or two has no row whose (interval-mean)
  // strain lies in the last 10 %: the last row stands for the end rather than a NaN.
  r.residual_deviator = n > 0 ? sum / n : r.rows.back().deviator;
}

}  // namespace

const char* to_string(BiaxialSummary::Termination t) {
  switch (t) {
    case BiaxialSummary::kConverged: return "converged";
    case BiaxialSummary::kUnstable: return "unstable";
    case BiaxialSummary::kServoFailed: return "servo_failed";
    case BiaxialSummary::kMaxSteps: return "max_steps";
    case BiaxialSummary::kInvalidInput: return "invalid_input";
  }
  return "?";
}

const char* to_string(BiaxialOptions::Boundary boundary) {
  return boundary == BiaxialOptions::Boundary::kMembrane ? "membrane" : "rigid";
}

bool BiaxialOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!positive(confining_pressure)) return fail("confining_pressure must be > 0 [Pa]");
  if (!positive(strain_rate)) return fail("strain_rate must be > 0 [1/s]");
  if (!(max_axial_strain > 0.0 && max_axial_strain < 1.0)) return fail("max_axial_strain must be in (0, 1)");
  if (!(post_peak_stop_fraction >= 0.0 && post_peak_stop_fraction < 1.0))
    return fail("post_peak_stop_fraction must be in [0, 1) (0 = off)");
  if (!(max_dt_ratio > 0.0)) return fail("max_dt_ratio must be > 0");
  if (dt_retries < 0) return fail("dt_retries must be >= 0");
  if (!(dt_retry_factor > 0.0 && dt_retry_factor < 1.0)) return fail("dt_retry_factor must be in (0, 1)");
  if (!(post_peak_min_strain >= 0.0 && post_peak_min_strain < 1.0))
    return fail("post_peak_min_strain must be in [0, 1)");
  if (output_every < 1) return fail("output_every must be >= 1 [steps]");
  if (!(dt >= 0.0) || !std::isfinite(dt)) return fail("dt must be >= 0 [s] (0 = dt_safety)");
  if (dt == 0.0 && !positive(dt_safety)) return fail("dt = 0 needs dt_safety > 0");
  if (threads < 0) return fail("threads must be >= 0");
  if (max_steps < 0) return fail("max_steps must be >= 0 (0 = no limit)");
  if (max_confinement_steps < 1) return fail("max_confinement_steps must be >= 1");
  if (!positive(confinement_tolerance)) return fail("confinement_tolerance must be > 0");
  if (!positive(quasi_static_ratio)) return fail("quasi_static_ratio must be > 0");
  if (check_every < 1) return fail("check_every must be >= 1 [steps]");
  if (!positive(servo_tolerance)) return fail("servo_tolerance must be > 0");
  if (!(servo_abort_deviation >= servo_tolerance) || !std::isfinite(servo_abort_deviation))
    return fail("servo_abort_deviation must be >= servo_tolerance");
  if (!(energy_growth_factor > 1.0)) return fail("energy_growth_factor must be > 1");
  if (averaging_steps < 1) return fail("averaging_steps must be >= 1");
  if (!(wall_friction >= 0.0) || !std::isfinite(wall_friction)) return fail("wall_friction must be >= 0");
  if (!(gravity >= 0.0) || !std::isfinite(gravity)) return fail("gravity must be >= 0 [m/s^2]");
  std::string e;
  if (!servo.IsValid(&e)) return fail(e);
  if (boundary == Boundary::kMembrane && !membrane.IsValid(&e)) return fail(e);
  return true;
}

std::string BiaxialSummary::BriefReport() const {
  std::string s = format("termination: %s%s%s\n", to_string(termination), message.empty() ? "" : " (",
                         message.empty() ? "" : (message + ")").c_str());
  s += format("steps: %lld confinement + %lld loading, dt %.4g s (critical estimate %.4g s)\n",
              static_cast<long long>(confinement_steps), static_cast<long long>(loading_steps), dt_s,
              dt_critical_s);
  s += format("bonds: %lld created, %lld broken in tension, %lld in shear; stress thickness %.6g m\n",
              static_cast<long long>(bonds_created), static_cast<long long>(bonds_broken_tension),
              static_cast<long long>(bonds_broken_shear), thickness_m);
  s += format("time: %.3g s (set-up %.3g s, confinement %.3g s, loading %.3g s), %d particles on "
              "%d thread%s, %.3g particle-steps/s\n",
              total_time_s, setup_time_s, confinement_time_s, loading_time_s, particles, threads,
              threads == 1 ? "" : "s", particle_steps_per_second);
  return s;
}

double stress_thickness(const DemMaterial& material, const Specimen& specimen) {
  if (material.thickness_rule == ThicknessRule::kGiven) return material.thickness;
  return packing_thickness(specimen.radii(), specimen.packing);
}

namespace {

// One run at the options' dt (run_biaxial_test adds the reruns at the time-step guard).
BiaxialResult run_biaxial_test_once(const DemMaterial& material, const Specimen& specimen,
                                    const BiaxialOptions& o) {
  const auto t_start = Clock::now();
  BiaxialResult r;
  BiaxialSummary& sum = r.summary;
  r.material = material.name;
  r.confining_pressure = o.confining_pressure;
  sum.particles = specimen.size();
  auto finish = [&](BiaxialSummary::Termination t, const std::string& message) -> BiaxialResult {
    sum.termination = t;
    sum.message = message;
    sum.total_time_s = seconds_since(t_start);
    const double stepping = sum.confinement_time_s + sum.loading_time_s;
    if (stepping > 0.0)
      sum.particle_steps_per_second =
          static_cast<double>(sum.particles) * static_cast<double>(sum.confinement_steps + sum.loading_steps) /
          stepping;
    return std::move(r);
  };

  std::string err;
  if (!o.IsValid(&err)) return finish(BiaxialSummary::kInvalidInput, "options: " + err);
  if (!material.IsValid(&err)) return finish(BiaxialSummary::kInvalidInput, err);
  if (!specimen.ok() || specimen.particles.empty())
    return finish(BiaxialSummary::kInvalidInput,
                  "the specimen is not usable (" + std::string(to_string(specimen.status)) +
                      (specimen.message.empty() ? "" : ": " + specimen.message) + ")");
  if (!(specimen.box.width() > 0.0 && specimen.box.height() > 0.0))
    return finish(BiaxialSummary::kInvalidInput, "the specimen has no box");

  try {
    const double t = stress_thickness(material, specimen);
    r.thickness = sum.thickness_m = t;
    r.packing = specimen.packing;
    const double sigma3 = o.confining_pressure;

    // 1. World.
    WorldSetup setup;
    setup.options.mass_model = material.mass_model;
    setup.options.thickness = material.mass_model == MassModel::kDisc ? material.thickness : 0.0;
    setup.options.threads = o.threads;
    setup.options.energy_growth_factor = o.energy_growth_factor;
    const Vec2 gravity{0.0, o.gravity > 0.0 ? -o.gravity : 0.0};
    setup.options.gravity = gravity;
    Material wall = material.contact_material(o.wall_friction);
    wall.name = "wall";
    setup.materials = {material.contact_material(0.0), wall};
    double mean_radius = 0.0;
    for (const SpecimenParticle& p : specimen.particles) {
      ParticleInit q;
      q.position = p.position;
      q.velocity = p.velocity;
      q.omega = p.omega;
      q.radius = p.radius;
      setup.particles.push_back(q);
      mean_radius += p.radius;
    }
    mean_radius /= static_cast<double>(specimen.size());
    const double extension = specimen.wall_extension > 0.0
                                 ? specimen.wall_extension
                                 : 0.25 * std::max(specimen.box.width(), specimen.box.height());
    const bool membrane_boundary = o.boundary == BiaxialOptions::Boundary::kMembrane;
    Membrane membrane;
    if (!membrane_boundary) {
      setup.walls = make_box_walls(specimen.box, extension, 1);
    } else {
      // The lateral walls stay the first two walls (box_walls.h) but far out of the way; the
      // membranes carry sigma_3.
      // Platens as long as the specimen is high beyond each side: after a shear band the
      // membrane's top end may move sideways by a good part of the width.
      setup.walls = make_box_walls(
          specimen.box, std::max(extension, std::max(specimen.box.width(), specimen.box.height())), 1);
      const double w = 2.0 * std::max(specimen.box.width(), specimen.box.height());
      for (int k : {kLeft, kRight}) {
        const double shift = k == kLeft ? -w : w;
        setup.walls[k].p1.x += shift;
        setup.walls[k].p2.x += shift;
      }
      Group free_group, bottom_group, top_group;
      free_group.name = "membrane";
      bottom_group.name = "membrane_bottom";
      top_group.name = "membrane_top";
      bottom_group.fix = top_group.fix = kFixY;
      free_group.no_contact_class = bottom_group.no_contact_class = top_group.no_contact_class = 1;
      Group specimen_group;
      specimen_group.name = "specimen";
      setup.groups = {specimen_group, free_group, bottom_group, top_group};
      double r_max = 0.0, r_min = specimen.particles.front().radius;
      for (const SpecimenParticle& p : specimen.particles) {
        r_max = std::max(r_max, p.radius);
        r_min = std::min(r_min, p.radius);
      }
      // The membrane's own material: the walls' contact, and a density that gives each disc
      // the mass of the smallest specimen disc (a light membrane follows the specimen without
      // adding inertia; the contact's critical step stays that of the specimen).
      Material skin = wall;
      skin.name = "membrane";
      const double r_m = o.membrane.radius_factor * r_max;
      skin.density *= particle_mass(material.mass_model, r_min, 1.0, 1.0) /
                      particle_mass(material.mass_model, r_m, 1.0, 1.0);
      setup.materials.push_back(skin);
      membrane = Membrane::add_to(setup, specimen.box, r_max, o.membrane, 2, 1, 2, 3);
      sum.membrane_discs = membrane.discs();
    }
    const int specimen_particles = specimen.size();
    World world(std::move(setup));
    sum.threads = world.threads();

    BondRule rule;
    if (membrane_boundary) rule.groups = {0};  // never bond the membrane
    rule.gap_tolerance = material.bond_gap_tolerance;
    rule.parameters = material.bond_parameters(t);
    auto bond_and_set_friction = [&] {
      sum.bonds_created = material.bonded ? world.create_bonds(rule) : 0;
      world.set_friction(0, material.friction);
    };
    // 2. Bonds at the specimen's state (default).
    if (!o.bond_after_confinement) bond_and_set_friction();
    double dt = o.dt > 0.0 ? o.dt : o.dt_safety * world.critical_time_step();
    world.set_time_step(dt);
    sum.dt_s = dt;
    sum.setup_time_s = seconds_since(t_start);
    // With dt = 0: dt = dt_safety x the critical step `critical` (evaluated by the caller).
    auto update_dt = [&](BoxServo& servo, double critical) {
      if (o.dt > 0.0) return;
      dt = o.dt_safety * critical;
      world.set_time_step(dt);
      servo.refresh();
      sum.dt_s = dt;
    };
    auto unstable = [&](const char* phase) {
      return finish(BiaxialSummary::kUnstable, std::string(phase) + ": " +
                                                   to_string(world.status().state) + ": " +
                                                   world.status().message);
    };
    auto total_steps = [&] { return sum.confinement_steps + sum.loading_steps; };

    // The boundary's geometry and stresses: the four walls, or the platens and the membranes
    // (the box's width is then the mean width between the membranes).
    // The membranes' measure of the current step: positions, contact forces and platen gap
    // change only in World::step(), so one evaluation per step serves the geometry, the
    // stresses and the servo lengths.
    Membrane::Measure membrane_now;
    int64_t membrane_step = -1;
    auto measured = [&]() -> const Membrane::Measure& {
      if (membrane_step != world.step_count()) {
        membrane_now = membrane.measure(world, box_of(world).height(), t);
        membrane_step = world.step_count();
      }
      return membrane_now;
    };
    auto geometry = [&]() -> BoxGeometry {
      BoxGeometry b = box_of(world);
      if (!membrane_boundary) return b;
      const double width = measured().width;
      return BoxGeometry{0.0, width, b.bottom, b.top};
    };
    // The platens' loaded lengths: the box's width, or (membrane, while they are servoed) the
    // width between the membranes at each end (membrane.h).
    auto servo_lengths = [&](const BoxGeometry& b, bool ends) -> std::array<double, 4> {
      if (!membrane_boundary || !ends) return {b.height(), b.height(), b.width(), b.width()};
      const Membrane::Measure& m = measured();
      return {b.height(), b.height(), m.bottom_width, m.top_width};
    };
    auto stresses = [&](const BoxGeometry& b, bool ends = false) -> BoxStresses {
      if (!membrane_boundary) return box_stresses(world, t);
      BoxStresses st = box_stresses(world, t, servo_lengths(b, ends));
      const Membrane::Measure& m = measured();
      st.side[kLeft] = m.sigma[0];
      st.side[kRight] = m.sigma[1];
      return st;
    };
    // After the servo has set the walls' velocities for the next step: the membranes'
    // pressure and springs from the current positions, their ends with the platens.
    auto drive_membrane = [&](BoxServo& servo, const BoxGeometry& b) {
      if (!membrane_boundary) return;
      servo.set_side_lengths(servo_lengths(b, true));
      membrane.apply(world, sigma3, t);
      membrane.follow_platens(world, world.walls()[kBottom].velocity.y, world.walls()[kTop].velocity.y);
    };
    auto leaked = [&](std::string* message) {
      if (!membrane_boundary) return false;
      const BoxGeometry b = box_of(world);
      return !membrane.contains(world, specimen_particles, b.bottom, b.top, message);
    };
    // With the membrane the lateral walls are not servoed, and neither is the bottom platen:
    // the membrane's end discs are held in y by the platens, so nothing else fixes the
    // specimen's position along y; the fixed bottom platen does (the top one is servoed).
    // With gravity (rigid walls) the bottom wall is fixed as well: it carries the weight
    // besides sigma_3, and servoed to sigma_3 with the top one it would let the specimen sink
    // without end.
    const bool fixed_bottom = membrane_boundary || o.gravity > 0.0;
    const std::array<bool, 4> all = membrane_boundary ? std::array<bool, 4>{false, false, false, true}
                                                      : std::array<bool, 4>{true, true, !fixed_bottom, true};

    if (membrane_boundary) {
      const double spring_step = membrane.spring_critical_time_step(world, sigma3, t);
      sum.dt_guard = !(dt < spring_step);
      if (sum.dt_guard)
        return finish(BiaxialSummary::kUnstable,
                      format("time step too large for the membrane: dt = %.4g s, the chain springs "
                             "oscillate with sqrt(m / 2 k_c) = %.4g s; lower the membrane stiffness "
                             "factor or dt", dt, spring_step));
    }

    // 3. Confinement: every wall to sigma_3.
    const auto t_conf = Clock::now();
    {
      BoxServo servo(o.servo);
      if (membrane_boundary) drive_membrane(servo, geometry());
      const std::array<double, 4> target{sigma3, sigma3, sigma3, sigma3};
      bool steady = false;
      while (!steady) {
        if (sum.confinement_steps >= o.max_confinement_steps) {
          sum.confinement_time_s = seconds_since(t_conf);
          const BoxStresses st = stresses(geometry(), true);
          return finish(BiaxialSummary::kServoFailed,
                        format("the confinement did not settle at %.4g MPa in %lld steps (walls "
                               "%.4g/%.4g/%.4g/%.4g MPa, unbalanced force ratio %.3g)",
                               sigma3 * 1e-6, static_cast<long long>(o.max_confinement_steps),
                               st.side[0] * 1e-6, st.side[1] * 1e-6, st.side[2] * 1e-6,
                               st.side[3] * 1e-6, unbalanced_force_ratio(world, specimen_particles, gravity)));
        }
        if (o.max_steps > 0 && total_steps() >= o.max_steps) {
          sum.confinement_time_s = seconds_since(t_conf);
          return finish(BiaxialSummary::kMaxSteps, "max_steps reached during the confinement");
        }
        if (!world.step()) {
          sum.confinement_time_s = seconds_since(t_conf);
          return unstable("confinement");
        }
        ++sum.confinement_steps;
        if (membrane_boundary) {
          const BoxGeometry b = geometry();
          servo.set_side_lengths(servo_lengths(b, true));
          servo.update(world, all, target, t, dt);
          drive_membrane(servo, b);
          std::string leak;
          if (sum.confinement_steps % kDtUpdateEvery == 0 && leaked(&leak)) {
            sum.confinement_time_s = seconds_since(t_conf);
            return finish(BiaxialSummary::kUnstable, "confinement: " + leak);
          }
        } else {
          servo.update(world, all, target, t, dt);
        }
        if (sum.confinement_steps % o.check_every == 0) {
          const BoxStresses st = stresses(geometry(), true);
          bool within = true;
          // Every wall (membrane: the membranes and the servoed top platen; the fixed bottom
          // platen carries what the end widths leave, see membrane.h).
          for (int k = 0; k < 4; ++k)
            if (!(fixed_bottom && k == kBottom))
              within = within && std::abs(st.side[k] / sigma3 - 1.0) <= o.confinement_tolerance;
          steady = within && unbalanced_force_ratio(world, specimen_particles, gravity) <= o.quasi_static_ratio;
        }
        if (o.dt <= 0.0 && sum.confinement_steps % kDtUpdateEvery == 0)
          update_dt(servo, world.critical_time_step());
      }
      BoxServo::stop(world, all);
      if (membrane_boundary) membrane.follow_platens(world, 0.0, 0.0);
    }
    if (o.bond_after_confinement) bond_and_set_friction();
    // The membrane's ends sealed to the platens for the loading (membrane.h).
    if (membrane_boundary && o.membrane.clamp_ends) {
      membrane.clamp_ends(world);
      membrane_step = -1;  // the measure of this step changes with the clamp
    } else if (membrane_boundary && o.membrane.anchor_ends) {
      membrane.anchor_ends(world);
    }
    sum.confinement_time_s = seconds_since(t_conf);

    // 4. Loading.
    const auto t_load = Clock::now();
    sum.dt_critical_s = world.critical_time_step();
    sum.max_dt_ratio = dt / sum.dt_critical_s;
    sum.dt_guard = sum.max_dt_ratio > o.max_dt_ratio;
    if (sum.dt_guard)
      return finish(BiaxialSummary::kUnstable,
                    format("time step too large: dt = %.4g s is %.3g x the critical step %.4g s at the "
                           "start of the loading (limit max_dt_ratio = %.3g); use a smaller dt",
                           dt, sum.max_dt_ratio, sum.dt_critical_s, o.max_dt_ratio));
    const BoxGeometry b0 = geometry();
    r.start_box = b0;
    const double platen_speed = 0.5 * o.strain_rate * b0.height();
    world.walls()[kBottom].velocity = Vec2{0.0, platen_speed};
    world.walls()[kTop].velocity = Vec2{0.0, -platen_speed};
    BoxServo servo(o.servo);
    const std::array<bool, 4> lateral{!membrane_boundary, !membrane_boundary, false, false};
    if (membrane_boundary) drive_membrane(servo, b0);
    const std::array<double, 4> target{sigma3, sigma3, 0.0, 0.0};
    // Broken bonds are counted from the bonding on (breaks during the confinement included).
    std::size_t breaks_seen = 0;
    int64_t broken_t = 0, broken_s = 0;
    count_breaks(world, breaks_seen, broken_t, broken_s);
    const double mean_diameter = 2.0 * mean_radius;
    const double load_time0 = world.time();
    // World::time() is steps x the current dt; with dt re-evaluated (dt = 0) the loading time
    // is the sum of the steps' dt instead.
    double loading_time = 0.0;

    // The wall quantities of one step, and their means over a window of steps.
    auto sample = [&] {
      const BoxGeometry b = geometry();
      const BoxStresses st = stresses(b);
      WallSample w;
      w.axial_strain = (b0.height() - b.height()) / b0.height();
      w.lateral_strain = (b0.width() - b.width()) / b0.width();
      w.volumetric_strain = (b0.area() - b.area()) / b0.area();
      w.sigma1 = st.sigma_y();
      w.sigma3 = st.sigma_x();
      w.width = b.width();
      w.height = b.height();
      w.sigma_bottom = st.side[kBottom];
      w.sigma_top = st.side[kTop];
      return w;
    };
    auto make_row = [&](int64_t step, const WallSample& w) {
      BiaxialRow row;
      row.step = step;
      row.time = o.dt > 0.0 ? world.time() - load_time0 : loading_time;
      row.axial_strain = w.axial_strain;
      row.lateral_strain = w.lateral_strain;
      row.volumetric_strain = w.volumetric_strain;
      row.sigma1 = w.sigma1;
      row.sigma3 = w.sigma3;
      row.deviator = w.sigma1 - w.sigma3;
      row.width = w.width;
      row.height = w.height;
      row.sigma_bottom = w.sigma_bottom;
      row.sigma_top = w.sigma_top;
      row.bonds_intact = world.bonds_intact();
      row.bonds_broken_tension = broken_t;
      row.bonds_broken_shear = broken_s;
      row.inertial_number = inertial_number(o.strain_rate, mean_diameter, material.density,
                                            0.5 * (row.sigma1 + row.sigma3));
      row.kinetic_energy_ratio = kinetic_energy_ratio(world);
      row.unbalanced_force_ratio = unbalanced_force_ratio(world, specimen_particles, gravity);
      return row;
    };

    BiaxialSummary::Termination end = BiaxialSummary::kConverged;
    std::string end_message;
    double peak = -std::numeric_limits<double>::infinity();
    int64_t step = 0;
    WallMean row_mean, window_mean;
    r.rows.push_back(make_row(0, sample()));
    while (true) {
      if (o.max_steps > 0 && total_steps() >= o.max_steps) {
        end = BiaxialSummary::kMaxSteps;
        end_message = format("max_steps = %lld reached at axial strain %.4g",
                             static_cast<long long>(o.max_steps), r.final_axial_strain);
        if (row_mean.count > 0) r.rows.push_back(make_row(step, row_mean.mean()));
        break;
      }
      if (!world.step()) {
        sum.loading_time_s = seconds_since(t_load);
        count_breaks(world, breaks_seen, broken_t, broken_s);
        sum.bonds_broken_tension = broken_t;
        sum.bonds_broken_shear = broken_s;
        return unstable("loading");
      }
      ++step;
      ++sum.loading_steps;
      loading_time += dt;
      count_breaks(world, breaks_seen, broken_t, broken_s);
      const WallSample now = sample();
      row_mean.add(now);
      window_mean.add(now);
      r.final_axial_strain = now.axial_strain;
      const double instant = std::abs(now.sigma3 / sigma3 - 1.0);
      r.worst_servo_deviation_instantaneous = std::max(r.worst_servo_deviation_instantaneous, instant);
      const bool at_end = now.axial_strain >= o.max_axial_strain;
      bool post_peak = false, servo_lost = false;
      double deviation = 0.0;
      // A loading shorter than one window (a small max_axial_strain) would otherwise end
      // "converged" with no window at all: peak 0, servo never checked. Its only, partial
      // window is then evaluated at the end (tests/test_biaxial_hard_cases.cpp).
      const bool only_window = at_end && peak == -std::numeric_limits<double>::infinity();
      if (window_mean.count == o.averaging_steps || only_window) {
        const WallSample w = window_mean.mean();
        window_mean = WallMean{};
        const double q = w.sigma1 - w.sigma3;
        deviation = std::abs(w.sigma3 / sigma3 - 1.0);
        if (!(deviation <= r.worst_servo_deviation)) {
          r.worst_servo_deviation = deviation;
          r.axial_strain_at_worst_servo = w.axial_strain;
        }
        if (q > peak) {
          peak = q;
          r.peak_deviator = q;
          r.axial_strain_at_peak = w.axial_strain;
          r.peak_sigma1 = w.sigma1;
          r.peak_sigma3 = w.sigma3;
        }
        // The strain margin keeps the noise of the first windows (q near 0, a "peak" of a few
        // kPa followed by a smaller window) from ending the test before the loading has begun.
        post_peak = o.post_peak_stop_fraction > 0.0 && peak > 0.0 &&
                    w.axial_strain >= r.axial_strain_at_peak + o.post_peak_min_strain &&
                    q < o.post_peak_stop_fraction * peak;
        servo_lost = !(deviation <= o.servo_abort_deviation);
      }
      if (step % o.output_every == 0 || at_end || post_peak || servo_lost) {
        r.rows.push_back(make_row(step, row_mean.mean()));
        row_mean = WallMean{};
      }
      if (servo_lost) {
        end = BiaxialSummary::kServoFailed;
        end_message = format("sigma_3 deviated by %.3g %% (abort limit %.3g %%) at axial strain %.4g; "
                             "the run was stopped",
                             100.0 * deviation, 100.0 * o.servo_abort_deviation, now.axial_strain);
        break;
      }
      if (at_end) {
        end_message = format("reached axial strain %.4g", now.axial_strain);
        break;
      }
      if (post_peak) {
        end_message = format("post-peak stop: deviator %.4g MPa < %.3g x peak %.4g MPa at axial strain %.4g",
                             (r.rows.back().deviator) * 1e-6, o.post_peak_stop_fraction, peak * 1e-6,
                             now.axial_strain);
        break;
      }
      if (membrane_boundary) {
        drive_membrane(servo, geometry());
      } else {
        servo.update(world, lateral, target, t, dt);
      }
      if (step % kDtUpdateEvery == 0) {
        std::string leak;
        if (leaked(&leak)) {
          end = BiaxialSummary::kUnstable;
          end_message = format("membrane leaked at axial strain %.4g: %s", now.axial_strain, leak.c_str());
          break;
        }
        // The contacts stiffen as sigma_1 grows: the critical step falls during the loading.
        // One evaluation serves the dt update (dt = 0) and the guard.
        const double critical = world.critical_time_step();
        update_dt(servo, critical);
        const double ratio = dt / critical;
        sum.max_dt_ratio = std::max(sum.max_dt_ratio, ratio);
        if (ratio > o.max_dt_ratio) {
          end = BiaxialSummary::kUnstable;
          sum.dt_guard = true;
          end_message = format("time step too large: dt = %.4g s is %.3g x the critical step %.4g s at "
                               "axial strain %.4g (limit max_dt_ratio = %.3g; beyond it the peaks are "
                               "wrong without any visible instability); use a smaller dt",
                               dt, ratio, critical, now.axial_strain, o.max_dt_ratio);
          break;
        }
      }
    }
    sum.loading_time_s = seconds_since(t_load);
    sum.bonds_broken_tension = broken_t;
    sum.bonds_broken_shear = broken_s;
    secant_moduli(r);
    residual(r);
    if (end == BiaxialSummary::kConverged && r.worst_servo_deviation > o.servo_tolerance) {
      end = BiaxialSummary::kServoFailed;
      end_message += format("; but sigma_3 deviated by up to %.3g %% (tolerance %.3g %%) at axial "
                            "strain %.4g",
                            100.0 * r.worst_servo_deviation, 100.0 * o.servo_tolerance,
                            r.axial_strain_at_worst_servo);
    }
    return finish(end, end_message);
  } catch (const std::exception& e) {
    return finish(BiaxialSummary::kInvalidInput, std::string("the test could not be set up: ") + e.what());
  }
}

}  // namespace

BiaxialResult run_biaxial_test(const DemMaterial& material, const Specimen& specimen,
                               const BiaxialOptions& options) {
  BiaxialOptions o = options;
  BiaxialResult r = run_biaxial_test_once(material, specimen, o);
  const double requested = r.summary.dt_s;
  double earlier_time = 0.0;
  std::string history;
  int reruns = 0;
  while (r.summary.dt_guard && reruns < options.dt_retries) {
    // From the start, with a smaller step (dt = 0: a smaller safety factor).
    if (o.dt > 0.0) {
      o.dt *= options.dt_retry_factor;
    } else {
      o.dt_safety *= options.dt_retry_factor;
    }
    history += format("%sdt = %.4g s stopped: %s", history.empty() ? "" : "; ", r.summary.dt_s,
                      r.summary.message.c_str());
    earlier_time += r.summary.total_time_s;
    ++reruns;
    r = run_biaxial_test_once(material, specimen, o);
  }
  r.summary.dt_reruns = reruns;
  r.summary.dt_requested_s = requested;
  r.summary.total_time_s += earlier_time;
  if (reruns > 0)
    r.summary.message = format("rerun %d time%s at a smaller dt after the time-step guard (%s); at dt = "
                               "%.4g s: %s",
                               reruns, reruns == 1 ? "" : "s", history.c_str(), r.summary.dt_s,
                               r.summary.message.c_str());
  return r;
}

void write_biaxial_csv(const BiaxialResult& r, std::ostream& out) {
  char buf[1024];
  out << "# demcal biaxial test; compression positive; stresses = wall force / (length x thickness)\n";
  out << "# material = " << r.material << "\n";
  std::snprintf(buf, sizeof(buf),
                "# confining_pressure[Pa] = %.10g\n# thickness[m] = %.10g\n# packing[-] = %.6g\n"
                "# termination = %s\n",
                r.confining_pressure, r.thickness, r.packing, to_string(r.summary.termination));
  out << buf;
  out << "step[-],time[s],axial_strain[-],lateral_strain[-],volumetric_strain[-],sigma1[Pa],"
         "sigma3[Pa],deviator[Pa],width[m],height[m],bonds_intact[-],bonds_broken_tension[-],"
         "bonds_broken_shear[-],inertial_number[-],kinetic_energy_ratio[-],"
         "unbalanced_force_ratio[-]\n";
  for (const BiaxialRow& row : r.rows) {
    std::snprintf(buf, sizeof(buf),
                  "%lld,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%lld,%lld,%lld,%.6g,%.6g,%.6g\n",
                  static_cast<long long>(row.step), row.time, row.axial_strain, row.lateral_strain,
                  row.volumetric_strain, row.sigma1, row.sigma3, row.deviator, row.width, row.height,
                  static_cast<long long>(row.bonds_intact),
                  static_cast<long long>(row.bonds_broken_tension),
                  static_cast<long long>(row.bonds_broken_shear), row.inertial_number,
                  row.kinetic_energy_ratio, row.unbalanced_force_ratio);
    out << buf;
  }
}

void write_biaxial_csv(const BiaxialResult& result, const std::filesystem::path& file) {
  std::ostringstream text;
  write_biaxial_csv(result, text);
  std::ofstream out(file, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write " + file.string());
  out << text.str();
  if (!out) throw std::runtime_error("error while writing " + file.string());
}

}  // namespace demcal::biaxial
