// Bonds break exactly at their strength, in the right mode, and never come back.
//
// Two particles (radii 60 and 80 m, the paper's rock and bond constants) are bonded where they
// touch; one is held fixed, the other is moved by a prescribed velocity (groups with fixed x,
// y and spin), so the loading is known exactly at every step:
//   - tension: the gap grows by v dt per step; the bond (K_n = E_b A / L, L = R_A + R_B,
//     A = pi r_min^2) carries K_n (d - L) and breaks at the first step where that reaches T A,
//     i.e. at strain (d - L) / L = T / E_b (brief, section 4);
//   - shear: the moving particle slides past the fixed one; the bond's shear force grows by
//     K_s v_t dt per step and it breaks when |F_s| reaches C A (or C A + mu F_n, the Coulomb
//     option);
//   - afterwards the pair is an ordinary contact: no tension, Hertz repulsion, |F_s| <= mu F_n,
//     and bonds_intact() stays 0.
// A step of the solver computes the forces at the positions reached after step_count() steps,
// and a break found there is recorded with that step number (BondBreak::step).
#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include <catch2/catch.hpp>

#include "physics_scenes.h"
#include "solver/hertz_mindlin.h"

namespace demcal {
namespace {

using testing::hertz_material;
using testing::particle;
using testing::step_ok;

constexpr double kRa = 60.0, kRb = 80.0, kL = kRa + kRb;  // [m]
constexpr double kMu = 0.3;
constexpr double kDt = 0.05;  // [s]

BondParameters paper_bond(BondShearCriterion criterion = BondShearCriterion::kStrength) {
  BondParameters p;
  p.youngs_modulus = 2.0e8;
  p.shear_modulus = 2.0e8;
  p.tensile_strength = 1.0e7;
  p.shear_strength = 2.0e7;
  p.shear_criterion = criterion;
  return p;
}

// Particle 0 fixed at the origin (group "anchor"), particle 1 at (distance, 0) moving with the
// velocity of group "mover"; spins fixed at 0 unless mover_spin is given.
World make_pair(double distance, Vec2 mover_velocity, double mover_spin = 0.0) {
  WorldSetup s;
  s.options.threads = 1;  // two particles: threads would only add overhead
  s.materials = {hertz_material(kMu)};
  const uint8_t fixed = kFixX | kFixY | kFixSpin;
  s.groups = {testing::group("anchor", fixed),
              testing::group("mover", fixed, mover_velocity, mover_spin)};
  s.particles = {particle({0.0, 0.0}, kRa, {}, 0), particle({distance, 0.0}, kRb, {}, 1)};
  World w(std::move(s));
  w.set_time_step(kDt);
  return w;
}

// Force on particle 1 in the last step.
Vec2 force_on_mover(const World& w) { return w.contact_forces()[1]; }

}  // namespace

TEST_CASE("A bond pulled apart breaks in tension at strain T / E_b", "[physics]") {
  const double v = 0.13;  // [m/s]; 6.5 mm per step
  World w = make_pair(kL, {v, 0.0});
  BondRule rule;
  rule.parameters = paper_bond();
  REQUIRE(w.create_bonds(rule) == 1);
  REQUIRE(w.bonds_intact() == 1);
  const Bond bond = w.bonds()[0];
  const double area = M_PI * kRa * kRa;
  REQUIRE(bond.length == kL);
  REQUIRE(bond.normal_stiffness == Approx(2.0e8 * area / kL).epsilon(1e-14));

  // Break at the first step k with K_n k v dt >= T A, i.e. k >= (T / E_b) L / (v dt)
  // = 0.05 * 140 / 0.0065 = 1076.92: k = 1077, at strain 1077 * 0.0065 / 140 = 0.0500036.
  const double k_exact = 1.0e7 / 2.0e8 * kL / (v * kDt);
  REQUIRE(k_exact - std::floor(k_exact) > 0.01);  // far from an integer: no rounding ties
  const int64_t k_break = static_cast<int64_t>(std::ceil(k_exact));
  REQUIRE(k_break == 1077);

  while (w.bond_breaks().empty() && w.step_count() < 2000) {
    const double stretch = w.positions()[1].x - kL;  // the state this step's forces see
    step_ok(w);
    if (w.bond_breaks().empty()) {
      // Intact: the bond pulls the mover back with K_n (d - L); no other force.
      const Vec2 f = force_on_mover(w);
      REQUIRE(f.x == Approx(-bond.normal_stiffness * stretch).epsilon(1e-9).margin(1e-3));
      REQUIRE(f.y == 0.0);
      REQUIRE(-f.x < bond.max_tension);
    }
  }
  REQUIRE(w.bond_breaks().size() == 1);
  const BondBreak& b = w.bond_breaks()[0];
  CHECK(b.mode == BreakMode::kTension);
  CHECK(b.bond == 0);
  CHECK(std::min(b.i, b.j) == 0);  // ids; which one is i follows the internal order
  CHECK(std::max(b.i, b.j) == 1);
  CHECK(b.step == k_break);
  CHECK(w.step_count() == k_break + 1);
  const double d_break = kL + static_cast<double>(k_break) * v * kDt;  // 147.0005 m
  CHECK(b.position.x == Approx(0.5 * d_break).epsilon(1e-12));
  CHECK(b.position.y == 0.0);
  // The strain at the break is T / E_b to within one step (v dt / L = 4.6e-5).
  CHECK(std::abs((d_break - kL) / kL - 1.0e7 / 2.0e8) <= v * kDt / kL);
  CHECK(w.bonds_intact() == 0);
  CHECK_FALSE(w.bonds()[0].intact);
  // The breaking step already treats the pair as an open contact: no force at all.
  CHECK(force_on_mover(w) == Vec2{});

  // Keep pulling: nothing holds the pair together any more.
  for (int k = 0; k < 20; ++k) {
    step_ok(w);
    REQUIRE(force_on_mover(w) == Vec2{});
  }

  // Push back into contact: Hertz repulsion only, never attraction, and the bond stays broken.
  const int mover = w.find_group("mover");
  w.groups()[mover].velocity = Vec2{-v, 0.0};
  const double c_n = hertz::normal_constant(2.9e9, 0.2);
  const double r_tilde = hertz::brief_radius(kRa, kRb);
  double max_overlap = 0.0;
  for (int k = 0; k < 2000 && max_overlap < 1.0; ++k) {
    const double d = w.positions()[1].x;
    step_ok(w);
    const Vec2 f = force_on_mover(w);
    REQUIRE(f.y == 0.0);
    if (d >= kL) {
      REQUIRE(f.x == 0.0);
    } else {
      const double un = kL - d;
      max_overlap = std::max(max_overlap, un);
      REQUIRE(f.x == Approx(hertz::normal_force(c_n, r_tilde, un)).epsilon(1e-12));
    }
    REQUIRE(w.bonds_intact() == 0);
  }
  REQUIRE(max_overlap >= 1.0);
  // Slide sideways under that overlap: the tangential force is limited by friction.
  w.groups()[mover].velocity = Vec2{0.0, 0.5};
  double min_ratio = 1.0, max_ratio = 0.0;
  for (int k = 0; k < 40; ++k) {
    const Vec2 dx = w.positions()[1] - w.positions()[0];
    step_ok(w);
    const double d = norm(dx);
    const Vec2 n = dx * (1.0 / d);
    const Vec2 f = force_on_mover(w);  // = F_n n - F_s t on the second particle
    const double fn = dot(f, n), fs = -dot(f, perp(n));
    REQUIRE(fn == Approx(hertz::normal_force(c_n, r_tilde, kL - d)).epsilon(1e-12));
    REQUIRE(std::abs(fs) <= kMu * fn * (1.0 + 1e-12));
    if (k >= 15) {  // sliding after the elastic build-up (k_s v dt = 11 % of mu F_n per step)
      min_ratio = std::min(min_ratio, std::abs(fs) / (kMu * fn));
      max_ratio = std::max(max_ratio, std::abs(fs) / (kMu * fn));
    }
  }
  CHECK(min_ratio == Approx(1.0).epsilon(1e-12));
  CHECK(max_ratio == Approx(1.0).epsilon(1e-12));
  // Pull apart again: no tension at any gap.
  w.groups()[mover].velocity = Vec2{v, 0.0};
  for (int k = 0; k < 400; ++k) {
    const Vec2 dx = w.positions()[1] - w.positions()[0];
    step_ok(w);
    if (norm(dx) >= kL) REQUIRE(force_on_mover(w) == Vec2{});
    REQUIRE(dot(force_on_mover(w), dx) >= 0.0);  // never attractive
  }
  CHECK(norm(w.positions()[1] - w.positions()[0]) > kL);
  CHECK(w.bonds_intact() == 0);
  CHECK(w.bond_breaks().size() == 1);
  CHECK(w.contacts().empty());
}

TEST_CASE("A bond sheared by tangential motion breaks at |F_s| = C A", "[physics]") {
  const double v = 0.07;  // tangential speed [m/s], 3.5 mm per step
  World w = make_pair(kL, {0.0, v});
  BondRule rule;
  rule.parameters = paper_bond();
  REQUIRE(w.create_bonds(rule) == 1);
  const Bond bond = w.bonds()[0];
  const double limit = bond.max_shear;  // C A = 2.26e11 N

  // Expected history: at the step that sees the mover at height y = k v dt, the relative
  // tangential velocity is v . t = v L / d with d = sqrt(L^2 + y^2), and the shear force has
  // grown to K_s dt sum_{m <= k} v L / d_m. The stretch d - L stays far below T A / K_n = 7 m
  // (at the break y = 14 m, d - L = 0.7 m), so the bond fails in shear.
  double fs_expected = 0.0;
  int64_t k_break = -1;
  for (int64_t k = 0; k < 100000; ++k) {
    const double y = static_cast<double>(k) * v * kDt;
    const double d = std::sqrt(kL * kL + y * y);
    const double next = fs_expected + bond.shear_stiffness * v * kL / d * kDt;
    if (next >= limit) {
      // No rounding tie between the two candidate steps.
      REQUIRE((next - limit) / limit > 1e-9);
      REQUIRE((limit - fs_expected) / limit > 1e-9);
      k_break = k;
      break;
    }
    fs_expected = next;
  }
  REQUIRE(k_break > 0);
  INFO("expected break at step " << k_break);

  while (w.bond_breaks().empty() && w.step_count() < 100000) {
    const Vec2 dx = w.positions()[1] - w.positions()[0];
    step_ok(w);
    if (w.bond_breaks().empty()) {
      const Vec2 n = dx * (1.0 / norm(dx));
      const double fs = -dot(force_on_mover(w), perp(n));  // shear force on particle 0 along t
      REQUIRE(std::abs(fs) < limit);
      REQUIRE(norm(dx) - kL < 1.0);
    }
  }
  REQUIRE(w.bond_breaks().size() == 1);
  const BondBreak& b = w.bond_breaks()[0];
  CHECK(b.mode == BreakMode::kShear);
  CHECK(std::min(b.i, b.j) == 0);  // ids; which one is i follows the internal order
  CHECK(std::max(b.i, b.j) == 1);
  CHECK(b.step == k_break);
  CHECK(w.bonds_intact() == 0);
  // At the break the mover has slid by about C L / G_b = 14 m.
  CHECK(static_cast<double>(k_break) * v * kDt == Approx(2.0e7 * kL / 2.0e8).epsilon(0.01));
  // Just after breaking the pair is apart (d > L): no force.
  CHECK(force_on_mover(w) == Vec2{});
}

TEST_CASE("Bond shear criteria: C A and the Coulomb option C A + mu F_n", "[physics]") {
  // The pair is pressed together (overlap 5 m, Hertz F_n = 3.16e11 N, mu F_n = 0.42 C A) and
  // held in place; the mover spins at a prescribed rate, so its contact point slides by
  // omega a dt per step with lever arm a = r_b - U_n / 2 = 77.5 m. The shear force after the
  // step at step count k is (k + 1) K_s omega a dt.
  const double overlap = 5.0, omega = 1e-3;
  const double c_n = hertz::normal_constant(2.9e9, 0.2);
  const double f_n = hertz::normal_force(c_n, hertz::brief_radius(kRa, kRb), overlap);
  const double lever = kRb - 0.5 * overlap;
  for (BondShearCriterion criterion :
       {BondShearCriterion::kStrength, BondShearCriterion::kCoulomb}) {
    const bool coulomb = criterion == BondShearCriterion::kCoulomb;
    DYNAMIC_SECTION((coulomb ? "coulomb" : "strength")) {
      World w = make_pair(kL - overlap, {}, omega);
      BondRule rule;
      rule.parameters = paper_bond(criterion);
      REQUIRE(w.create_bonds(rule) == 1);
      const Bond bond = w.bonds()[0];
      REQUIRE(bond.coulomb == coulomb);
      const double increment = bond.shear_stiffness * omega * lever * kDt;
      const double limit = bond.max_shear + (coulomb ? kMu * f_n : 0.0);
      const double steps = limit / increment;  // 3612.90 (strength), 5129.09 (Coulomb)
      REQUIRE(std::abs(steps - std::round(steps)) > 1e-6 * steps);
      const int64_t k_break = static_cast<int64_t>(std::ceil(steps)) - 1;
      INFO("limit " << limit << " N, increment " << increment << " N, expected break at step "
                    << k_break);
      while (w.bond_breaks().empty() && w.step_count() < 100000) {
        step_ok(w);
        if (w.bond_breaks().empty()) {
          // Intact: compression is the Hertz force, the shear force is the bond's, not limited
          // by friction (it exceeds mu F_n long before the break).
          const Vec2 f = force_on_mover(w);
          REQUIRE(f.x == Approx(f_n).epsilon(1e-12));
          REQUIRE(f.y == Approx(static_cast<double>(w.step_count()) * increment).epsilon(1e-9));
        }
      }
      REQUIRE(w.bond_breaks().size() == 1);
      CHECK(w.bond_breaks()[0].mode == BreakMode::kShear);
      CHECK(w.bond_breaks()[0].step == k_break);
      CHECK(w.bonds_intact() == 0);
      // From the breaking step on the pair is a sliding frictional contact: |F_s| = mu F_n.
      for (int k = 0; k < 5; ++k) {
        const Vec2 f = force_on_mover(w);
        CHECK(f.x == Approx(f_n).epsilon(1e-12));
        CHECK(f.y == Approx(kMu * f_n).epsilon(1e-12));
        step_ok(w);
      }
      CHECK(w.bonds_intact() == 0);
      CHECK(w.bond_breaks().size() == 1);
    }
  }
}

TEST_CASE("Bond shear spring in parallel with the contact's: K_s + k_t in compression, K_s apart",
          "[physics]") {
  // The pair of the test above (overlap 5 m, the mover spinning at 1e-3 rad/s): with
  // shear_spring = bond_and_contact the shear force grows by (K_s + k_t) omega a dt per step,
  // k_t the Hertz-Mindlin tangential stiffness at that overlap (k_t = 1.1e11 N/m, 4.5 K_s for
  // these radii); the default rule grows by K_s omega a dt alone. Stretched (a gap of 1 m), the
  // contact's k_t is 0 and both rules give K_s.
  const double omega = 1e-3;
  const double r_tilde = hertz::brief_radius(kRa, kRb);
  for (double overlap : {5.0, -1.0}) {
    for (BondShearSpring spring : {BondShearSpring::kBond, BondShearSpring::kBondAndContact}) {
      const bool both = spring == BondShearSpring::kBondAndContact;
      DYNAMIC_SECTION("overlap " << overlap << (both ? " bond_and_contact" : " bond")) {
        World w = make_pair(kL - overlap, {}, omega);
        BondRule rule;
        rule.parameters = paper_bond();
        rule.parameters.shear_spring = spring;
        rule.gap_tolerance = 2.0;
        REQUIRE(w.create_bonds(rule) == 1);
        const Bond bond = w.bonds()[0];
        REQUIRE(bond.add_contact_shear == both);
        const double k_t = overlap > 0.0 ? hertz::shear_constant(2.9e9, 0.2) * std::sqrt(r_tilde * overlap) : 0.0;
        const double lever = kRb - 0.5 * overlap;  // a = r_b - U_n / 2, U_n < 0 apart
        const double increment = (bond.shear_stiffness + (both ? k_t : 0.0)) * omega * lever * kDt;
        for (int k = 0; k < 20; ++k) step_ok(w);
        REQUIRE(w.bond_breaks().empty());
        CHECK(force_on_mover(w).y == Approx(20.0 * increment).epsilon(1e-9));
      }
    }
  }
}

TEST_CASE("A bond with a compressive strength is crushed when F_n reaches S A, never without one",
          "[physics]") {
  // The pair is pushed together at 0.13 m/s (6.5 mm per step). Intact, the contact law gives the
  // Hertz force F_n(U_n); with bonds.compressive_strength S the bond breaks at the first step
  // whose F_n >= S A (mode compression), and afterwards the pair is an ordinary contact.
  // S = 1e8 Pa: S A = 1.13e12 N, reached at U_n = 10.2 m (about 1570 steps).
  const double v = 0.13;
  const double c_n = hertz::normal_constant(2.9e9, 0.2);
  const double r_tilde = hertz::brief_radius(kRa, kRb);
  const double area = M_PI * kRa * kRa;
  for (double strength : {0.0, 1.0e8}) {
    DYNAMIC_SECTION("S = " << strength) {
      World w = make_pair(kL, {-v, 0.0});
      BondRule rule;
      rule.parameters = paper_bond();
      rule.parameters.compressive_strength = strength;
      REQUIRE(w.create_bonds(rule) == 1);
      REQUIRE(w.bonds()[0].max_compression == strength * area);
      int64_t expected = -1;  // first step whose force reaches S A
      while (w.bond_breaks().empty() && w.step_count() < 2500) {
        const double un = kL - w.positions()[1].x;
        const double fn = un > 0.0 ? hertz::normal_force(c_n, r_tilde, un) : 0.0;
        if (strength > 0.0 && expected < 0 && fn >= strength * area) expected = w.step_count();
        step_ok(w);
        if (w.bond_breaks().empty()) REQUIRE(force_on_mover(w).x == Approx(fn).epsilon(1e-12).margin(1e-3));
      }
      if (strength == 0.0) {
        // 2500 steps = 16 m of overlap, F_n = 2.4e12 N (twice the other section's S A): intact.
        CHECK(w.bond_breaks().empty());
        CHECK(w.bonds_intact() == 1);
      } else {
        REQUIRE(w.bond_breaks().size() == 1);
        const BondBreak& b = w.bond_breaks()[0];
        CHECK(b.mode == BreakMode::kCompression);
        CHECK(std::string(to_string(b.mode)) == "compression");
        CHECK(b.step == expected);
        CHECK(expected > 1000);
        CHECK(w.bonds_intact() == 0);
        // Broken: pulled apart, the pair carries no tension.
        w.groups()[w.find_group("mover")].velocity = Vec2{v, 0.0};
        for (int k = 0; k < 3000 && w.positions()[1].x < kL + 1.0; ++k) step_ok(w);
        REQUIRE(w.positions()[1].x > kL + 0.5);
        step_ok(w);
        CHECK(force_on_mover(w) == Vec2{});
      }
    }
  }
}

TEST_CASE("A checkpoint keeps every bond rule: Coulomb, bond-and-contact spring, compressive strength",
          "[physics]") {
  // The bond flags and S A go into the checkpoint (before, the bond-and-contact spring was lost on
  // resume); a paper bond's record is what it was (flag byte 0, no S A).
  World w = make_pair(kL - 2.0, {0.0, 0.01}, 1e-4);
  BondRule rule;
  rule.parameters = paper_bond(BondShearCriterion::kCoulomb);
  rule.parameters.shear_spring = BondShearSpring::kBondAndContact;
  rule.parameters.compressive_strength = 3.0e8;
  rule.gap_tolerance = 1.0;
  REQUIRE(w.create_bonds(rule) == 1);
  for (int k = 0; k < 10; ++k) step_ok(w);
  std::stringstream checkpoint;
  w.save_state(checkpoint);
  // Restored into a world bonded by the plain paper rule: the rule's flags come from the file.
  World restored = make_pair(kL - 2.0, {0.0, 0.01}, 1e-4);
  BondRule plain;
  plain.parameters = paper_bond();
  plain.gap_tolerance = 1.0;
  REQUIRE(restored.create_bonds(plain) == 1);
  REQUIRE_FALSE(restored.bonds()[0].add_contact_shear);
  checkpoint.seekg(0);
  restored.load_state(checkpoint);
  REQUIRE(restored.bonds().size() == 1);
  const Bond& a = w.bonds()[0];
  const Bond& b = restored.bonds()[0];
  CHECK(b.coulomb);
  CHECK(b.add_contact_shear);
  CHECK(b.max_compression == a.max_compression);
  CHECK(b.max_compression == 3.0e8 * M_PI * kRa * kRa);
  // The two continue bitwise alike.
  for (int k = 0; k < 10; ++k) {
    step_ok(w);
    step_ok(restored);
  }
  CHECK(w.contact_forces()[1] == restored.contact_forces()[1]);
  CHECK(w.positions()[1] == restored.positions()[1]);
}

TEST_CASE("A bonded pair turning rigidly accumulates no bond shear: incremental shear is the total shear",
          "[physics]") {
  // The structure study's "incremental versus total bond shear" (reports/shortening/structure):
  // the bond's shear is F_s <- F_s + K_s v_t dt with v_t = (v_j - v_i).t - (w_i a_i + w_j a_j) and
  // lever arms a = r - U_n / 2, so a_i + a_j = d. A pair turning as one body (both spins W, the
  // mover's velocity W x d every step) has v_t = W d - W (a_i + a_j) = 0: nothing accumulates,
  // and for a constant K_s the sum of the increments is K_s times the total tangential
  // displacement. With lever arms r_i + r_j instead, the pair (overlap 2 m) would accumulate
  // K_s W U_n dt per step, 2e9 N after these 400 steps.
  const double W = 2e-4;  // [rad/s]
  const double overlap = 2.0;
  WorldSetup s;
  s.options.threads = 1;
  s.materials = {hertz_material(kMu)};
  const uint8_t fixed = kFixX | kFixY | kFixSpin;
  // The mover turns from the first step on (a start at rest with spinning discs would shear the
  // bond by K_s W d dt in that step).
  s.groups = {testing::group("anchor", fixed, {}, W),
              testing::group("mover", fixed, {0.0, W * (kL - overlap)}, W)};
  s.particles = {particle({0.0, 0.0}, kRa, {}, 0), particle({kL - overlap, 0.0}, kRb, {}, 1)};
  World w(std::move(s));
  w.set_time_step(kDt);
  BondRule rule;
  rule.parameters = paper_bond();
  REQUIRE(w.create_bonds(rule) == 1);
  const int mover = w.find_group("mover");
  const double ks = w.bonds()[0].shear_stiffness;
  Vec2 d;
  for (int k = 0; k < 400; ++k) {
    d = w.positions()[1] - w.positions()[0];  // the geometry this step's forces see
    w.groups()[mover].velocity = perp(d) * W;  // W x d
    step_ok(w);
  }
  REQUIRE(w.bond_breaks().empty());
  const Vec2 n = d * (1.0 / norm(d));
  const double fs = -dot(force_on_mover(w), perp(n));
  const double per_step_if_radii = ks * W * overlap * kDt;  // the non-objective lever arms
  CHECK(std::abs(fs) < 1e-6 * 400.0 * per_step_if_radii);
  CHECK(std::atan2(d.y, d.x) == Approx(399.0 * W * kDt).epsilon(1e-9));  // it did turn (0.23 deg)
}

}  // namespace demcal
