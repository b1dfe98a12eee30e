// The small pure functions of the DEM core against values computed by hand from the formulas
// of the physics brief (docs/li2022-model.md, sections 2-5; the numbers in comments were
// evaluated independently in Python from the brief's formulas, not from the code under test).
//
// Tolerances: a kernel that evaluates the same closed form as the hand value may differ only
// by the rounding of a few operations, so the bound is a few ulps (1e-14 relative); where the
// code uses an algebraically rearranged form (e.g. k_s from C_s sqrt(R~ U_n) instead of the
// cube roots of the brief) the bound is still 1e-14 relative, a few roundings of cbrt/sqrt.
#include <cmath>

#include <catch2/catch.hpp>

#include "physics_scenes.h"
#include "solver/bond.h"
#include "solver/contact_damping.h"
#include "solver/hertz_mindlin.h"
#include "solver/line_wall.h"
#include "solver/mass_model.h"
#include "solver/material.h"

namespace demcal {
namespace {

constexpr double kRel = 1e-14;  // a few roundings of double precision

// Paper's rock (brief, section 6).
constexpr double kG = 2.9e9, kNu = 0.2, kRho = 2500.0;

}  // namespace

TEST_CASE("Hertz-Mindlin constants and forces follow the brief's PFC form", "[physics]") {
  // C_n = 2 G sqrt(2) / (3 (1 - nu)) = 2 * 2.9e9 * 1.41421356... / 2.4
  const double c_n = hertz::normal_constant(kG, kNu);
  CHECK(c_n == Approx(3417682775.7349796).epsilon(kRel));
  // C_s = 2 sqrt(2) G / (2 - nu)
  const double c_s = hertz::shear_constant(kG, kNu);
  CHECK(c_s == Approx(4556910367.64664).epsilon(kRel));

  // R~ = 2 R_A R_B / (R_A + R_B) = 2 * 60 * 80 / 140 = 68.571428...
  const double r_tilde = hertz::brief_radius(60.0, 80.0);
  CHECK(r_tilde == Approx(68.57142857142857).epsilon(kRel));
  // Symmetric in its arguments; equal radii give R~ = R.
  CHECK(hertz::brief_radius(80.0, 60.0) == r_tilde);
  CHECK(hertz::brief_radius(60.0, 60.0) == Approx(60.0).epsilon(kRel));

  // F_n = [2 G sqrt(2 R~) / (3 (1 - nu))] U_n^(3/2) at U_n = 5 m.
  const double overlap = 5.0;
  const double f_n = hertz::normal_force(c_n, r_tilde, overlap);
  CHECK(f_n == Approx(316415940842.1889).epsilon(kRel));
  const double f_n_brief =
      2.0 * kG * std::sqrt(2.0 * r_tilde) / (3.0 * (1.0 - kNu)) * std::pow(overlap, 1.5);
  CHECK(f_n == Approx(f_n_brief).epsilon(kRel));

  // k_s = [2 (3 G^2 (1 - nu) R~)^(1/3) / (2 - nu)] F_n^(1/3), the brief's force form ...
  const double k_s_force = hertz::shear_stiffness_from_force(kG, kNu, r_tilde, f_n);
  CHECK(k_s_force == Approx(84377584224.5836).epsilon(kRel));
  // ... equals C_s sqrt(R~ U_n), the form the step kernel uses.
  CHECK(k_s_force == Approx(c_s * std::sqrt(r_tilde * overlap)).epsilon(kRel));
  // The identity holds at any overlap and radius pair, not only at one point.
  for (double un : {1e-6, 0.01, 0.3, 7.0, 22.0})
    for (double r_b : {40.0, 60.0, 80.0, 1e9}) {
      const double rt = hertz::brief_radius(60.0, r_b);
      const double fn = hertz::normal_force(c_n, rt, un);
      CHECK(hertz::shear_stiffness_from_force(kG, kNu, rt, fn) ==
            Approx(c_s * std::sqrt(rt * un)).epsilon(kRel));
    }

  // Tangent stiffness dF_n/dU_n = 1.5 C_n sqrt(R~ U_n): compare with a central difference.
  // The difference quotient with h = 1e-4 U_n has a truncation error ~ (h/U)^2/16 ~ 1e-9 and a
  // rounding error ~ 1e-16 U/h ~ 1e-12 (relative), so 1e-8 is a safe, still sharp bound.
  const double h = 1e-4 * overlap;
  const double numeric = (hertz::normal_force(c_n, r_tilde, overlap + h) -
                          hertz::normal_force(c_n, r_tilde, overlap - h)) /
                         (2.0 * h);
  CHECK(hertz::normal_tangent_stiffness(c_n, r_tilde, overlap) == Approx(numeric).epsilon(1e-8));

  // Normal elastic energy = integral_0^U F_n dU = (2/5) F_n U (Simpson, 2000 intervals: the
  // integrand ~ U^1.5 is smooth away from 0; the error is dominated by the first interval,
  // ~ (U/n)^2.5 / U^2.5 ~ 1e-8 relative).
  const int n = 2000;
  double integral = 0.0;
  for (int k = 0; k < n; ++k) {
    const double a = overlap * k / n, b = overlap * (k + 1) / n;
    integral += (b - a) / 6.0 *
                (hertz::normal_force(c_n, r_tilde, a) +
                 4.0 * hertz::normal_force(c_n, r_tilde, 0.5 * (a + b)) +
                 hertz::normal_force(c_n, r_tilde, b));
  }
  CHECK(hertz::normal_energy(c_n, r_tilde, overlap) == Approx(integral).epsilon(1e-7));
  CHECK(hertz::normal_energy(c_n, r_tilde, overlap) == Approx(0.4 * f_n * overlap).epsilon(kRel));
}

TEST_CASE("Rayleigh time step", "[physics]") {
  // pi r sqrt(rho / G) / (0.1631 nu + 0.8766) for r = 60 m, rho = 2500, G = 2.9 GPa, nu = 0.2.
  CHECK(hertz::rayleigh_time_step(60.0, kRho, kG, kNu) ==
        Approx(0.19248777310977483).epsilon(kRel));
  // Linear in r.
  CHECK(hertz::rayleigh_time_step(120.0, kRho, kG, kNu) ==
        Approx(2.0 * 0.19248777310977483).epsilon(kRel));
}

TEST_CASE("Sphere and disc mass models", "[physics]") {
  // Sphere: m = rho 4/3 pi r^3 = 2500 * 4/3 * pi * 60^3 (the brief's 2.26e9 kg), I = 2/5 m r^2.
  const double m_sphere = particle_mass(MassModel::kSphere, 60.0, kRho, 0.0);
  CHECK(m_sphere == Approx(2261946710.584651).epsilon(kRel));
  CHECK(particle_inertia(MassModel::kSphere, m_sphere, 60.0) ==
        Approx(3257203263241.898).epsilon(kRel));
  // The sphere model ignores the thickness.
  CHECK(particle_mass(MassModel::kSphere, 60.0, kRho, 90.0) == m_sphere);
  // Disc: m = rho pi r^2 t = 2500 * pi * 60^2 * 90, I = 1/2 m r^2.
  const double m_disc = particle_mass(MassModel::kDisc, 60.0, kRho, 90.0);
  CHECK(m_disc == Approx(2544690049.4077325).epsilon(kRel));
  CHECK(particle_inertia(MassModel::kDisc, m_disc, 60.0) ==
        Approx(4580442088933.919).epsilon(kRel));
}

TEST_CASE("Bond constants from make_bond", "[physics]") {
  BondParameters p;  // the paper's values (brief, section 6)
  p.youngs_modulus = 2.0e8;
  p.shear_modulus = 1.5e8;
  p.tensile_strength = 1.0e7;
  p.shear_strength = 2.0e7;
  REQUIRE(p.IsValid(nullptr));

  // Radii 60 and 80 m, centre distance 140.5 m, given in the order (j, i).
  const Bond b = make_bond(7, 3, 80.0, 60.0, 140.5, p);
  CHECK(b.i == 3);
  CHECK(b.j == 7);
  CHECK(b.intact);
  CHECK_FALSE(b.coulomb);
  // A = pi r_min^2 = pi 60^2 = 11309.73 m^2; L = r_a + r_b = 140 m.
  const double area = 11309.733552923255;
  CHECK(b.length == 140.0);
  CHECK(b.normal_stiffness == Approx(2.0e8 * area / 140.0).epsilon(kRel));  // 1.6157e10 N/m
  CHECK(b.normal_stiffness == Approx(16156762218.461792).epsilon(kRel));
  CHECK(b.shear_stiffness == Approx(1.5e8 * area / 140.0).epsilon(kRel));
  CHECK(b.max_tension == Approx(113097335529.23254).epsilon(kRel));  // T A
  CHECK(b.max_shear == Approx(226194671058.4651).epsilon(kRel));     // C A

  // The option L = centre distance at bonding.
  p.length = BondLength::kBondingDistance;
  p.shear_criterion = BondShearCriterion::kCoulomb;
  const Bond c = make_bond(3, 7, 60.0, 80.0, 140.5, p);
  CHECK(c.length == 140.5);
  CHECK(c.normal_stiffness == Approx(2.0e8 * area / 140.5).epsilon(kRel));
  CHECK(c.max_tension == Approx(1.0e7 * area).epsilon(kRel));  // strengths do not depend on L
  CHECK(c.coulomb);

  // Invalid parameters are refused with a message.
  BondParameters bad = p;
  bad.tensile_strength = -1.0;  // 0 is allowed (breaks at once), negative is not
  std::string err;
  CHECK_FALSE(bad.IsValid(&err));
  CHECK_FALSE(err.empty());
}

TEST_CASE("Contact dashpot prefactors", "[physics]") {
  // beta = ln e / sqrt(ln^2 e + pi^2); e = 0.5: -0.693147 / 3.217150 = -0.2154537...
  CHECK(damping::restitution_beta(0.5) == Approx(-0.2154537619662468).epsilon(kRel));
  CHECK(damping::restitution_beta(1.0) == 0.0);
  // Hertz c = -2 sqrt(5/6) beta; linear c = -2 beta.
  CHECK(damping::hertz_dashpot_prefactor(0.5) == Approx(0.3933629517608733).epsilon(kRel));
  CHECK(damping::linear_dashpot_prefactor(0.5) == Approx(0.4309075239324936).epsilon(kRel));
  CHECK(damping::hertz_dashpot_prefactor(1.0) == 0.0);
  CHECK(damping::linear_dashpot_prefactor(1.0) == 0.0);
  // For the linear law c = 2 zeta (damping ratio), and e = exp(-pi zeta / sqrt(1 - zeta^2)).
  for (double e : {0.1, 0.5, 0.9}) {
    const double zeta = 0.5 * damping::linear_dashpot_prefactor(e);
    CHECK(std::exp(-M_PI * zeta / std::sqrt(1.0 - zeta * zeta)) == Approx(e).epsilon(1e-13));
  }
}

TEST_CASE("Material mixing rule", "[physics]") {
  Material a, b;  // the names play no part in the mixing
  a.shear_modulus = 2.0e9;
  a.poisson_ratio = 0.2;
  b.shear_modulus = 4.0e9;
  b.poisson_ratio = 0.3;
  a.density = b.density = kRho;
  a.friction = 0.3;
  b.friction = 0.5;
  a.restitution = 0.8;
  const PairConstants c = mix_materials(a, b);
  // Mean G and nu (3e9, 0.25), then the Hertz constants of the mean.
  CHECK(c.shear_modulus == 3.0e9);
  CHECK(c.poisson_ratio == 0.25);
  CHECK(c.normal_constant == Approx(2.0 * 3.0e9 * std::sqrt(2.0) / (3.0 * 0.75)).epsilon(kRel));
  CHECK(c.shear_constant == Approx(2.0 * std::sqrt(2.0) * 3.0e9 / 1.75).epsilon(kRel));
  CHECK(c.friction == 0.3);                                                         // min
  CHECK(c.dashpot == Approx(damping::hertz_dashpot_prefactor(0.8)).epsilon(kRel));  // min e

  // Linear springs in series: k = k_a k_b / (k_a + k_b); two equal springs give k / 2.
  Material l1, l2;
  l1.contact = l2.contact = ContactLaw::kLinear;
  l1.normal_stiffness = 3.0e6;
  l2.normal_stiffness = 6.0e6;
  l1.shear_stiffness = 1.0e6;
  l2.shear_stiffness = 1.0e6;
  l1.density = l2.density = kRho;
  const PairConstants lc = mix_materials(l1, l2);
  CHECK(lc.normal_constant == Approx(2.0e6).epsilon(kRel));
  CHECK(lc.shear_constant == Approx(0.5e6).epsilon(kRel));
  CHECK(lc.dashpot == 0.0);
}

TEST_CASE("Closest point on a segment", "[physics]") {
  const Vec2 a{1.0, 1.0}, b{5.0, 3.0};
  // Interior projection: p = (2, 4); s = ((1, 3) . (4, 2)) / 20 = 0.5 -> (3, 2).
  const Vec2 q = closest_point_on_segment(a, b, Vec2{2.0, 4.0});
  CHECK(q.x == Approx(3.0).epsilon(kRel));
  CHECK(q.y == Approx(2.0).epsilon(kRel));
  // The segment is the same whichever way round.
  const Vec2 q2 = closest_point_on_segment(b, a, Vec2{2.0, 4.0});
  CHECK(q2.x == Approx(3.0).epsilon(kRel));
  CHECK(q2.y == Approx(2.0).epsilon(kRel));
  // Beyond an end: the end point.
  CHECK(closest_point_on_segment(a, b, Vec2{-3.0, 0.0}) == a);
  CHECK(closest_point_on_segment(a, b, Vec2{9.0, 9.0}) == b);
  // A point on the segment is its own closest point.
  const Vec2 on = closest_point_on_segment(a, b, Vec2{4.0, 2.5});
  CHECK(on.x == Approx(4.0).epsilon(kRel));
  CHECK(on.y == Approx(2.5).epsilon(kRel));
  // A degenerate segment is a point.
  CHECK(closest_point_on_segment(a, a, Vec2{7.0, -2.0}) == a);
  // The residual p - q is perpendicular to the segment for an interior projection.
  const Vec2 p{0.3, 7.1};
  const Vec2 r = closest_point_on_segment(a, b, p);
  CHECK(std::abs(dot(p - r, b - a)) < 1e-13 * norm(p - r) * norm(b - a));
}

TEST_CASE("Local and viscous damping act per degree of freedom as the brief defines", "[physics]") {
  // One free particle, no contact, gravity g = (3, -4) m/s^2, moving with v = (1, 1) m/s. One
  // leapfrog step of dt = 0.01 s:
  //   local (alpha = 0.4), F <- F - alpha |F| sign(v) per component: F_x = 3 m is along v_x
  //   and shrinks to 0.6 F_x, F_y = -4 m opposes v_y and grows to 1.4 F_y;
  //   viscous (beta = 0.01), v <- (v + g dt)(1 - beta).
  auto one_step = [](DampingType type, double coefficient, bool group_override) {
    WorldSetup s;
    s.options.threads = 1;
    s.options.gravity = {3.0, -4.0};
    s.materials = {testing::hertz_material()};
    Group g = testing::group("grain");
    if (group_override) {
      g.damping_override = true;
      g.damping = type;
      g.damping_coefficient = coefficient;
    } else {
      s.materials[0].damping = type;
      s.materials[0].damping_coefficient = coefficient;
    }
    s.groups = {g};
    s.particles = {testing::particle({0.0, 0.0}, 1.0, {1.0, 1.0})};
    World w(std::move(s));
    w.set_time_step(0.01);
    REQUIRE(w.step());
    return w.velocities()[0];
  };
  for (bool by_group : {false, true}) {
    const Vec2 local = one_step(DampingType::kLocal, 0.4, by_group);
    CHECK(local.x == Approx(1.0 + 0.6 * 3.0 * 0.01).epsilon(kRel));
    CHECK(local.y == Approx(1.0 - 1.4 * 4.0 * 0.01).epsilon(kRel));
    const Vec2 viscous = one_step(DampingType::kViscous, 0.01, by_group);
    CHECK(viscous.x == Approx((1.0 + 3.0 * 0.01) * 0.99).epsilon(kRel));
    CHECK(viscous.y == Approx((1.0 - 4.0 * 0.01) * 0.99).epsilon(kRel));
  }
  const Vec2 none = one_step(DampingType::kNone, 0.0, false);
  CHECK(none.x == Approx(1.03).epsilon(kRel));
  CHECK(none.y == Approx(0.96).epsilon(kRel));
}

}  // namespace demcal
