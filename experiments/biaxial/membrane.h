// The flexible lateral membrane of the biaxial test (--boundary membrane): on each side of the
// specimen a chain of small discs that carries the confining pressure as forces normal to the
// chain, as the companion sand paper (Li et al. 2021) and PFC's flexible-membrane biaxial do,
// instead of a rigid servo-controlled wall.
//
// Geometry (set up on the specimen's compaction box, before the World is built):
//   membrane discs of radius r_m = radius_factor x the specimen's largest radius, centred
//   r_m outside each lateral wall line, from y = bottom + r_m to y = top - r_m at a centre
//   spacing close to s0 = spacing_factor x r_m (the count is rounded so that the ends sit
//   exactly there). The discs overlap (default spacing r_m) and never touch each other
//   (Group::no_contact_class): the chain is a smooth band that shortens with the specimen
//   without resistance of its own, too wide to sink into the pores of the specimen's surface
//   (a disc of the largest radius sinks 0.08 r_m into a gap of 0.6 r_m), and no specimen
//   disc (radius r_min) passes between two neighbours until their gap s - 2 r_m exceeds
//   2 r_min, i.e. until the chain has stretched to (2 + 2 r_min / r_m) / spacing_factor times
//   its length (2.7 for the sand mix).
// Forces, set before every step from the current positions (World::set_external_force):
//   pressure: disc i of a chain gets p t (x_{i+1} - x_{i-1}) / 2 turned by 90 degrees towards
//     the specimen (x_{-1} = x_0, x_M = x_{M-1} at the ends), so that the pressure forces of a
//     chain add up to exactly p t times its chord; each end disc also gets p t r_m along its
//     normal for the strip of height r_m between it and the platen. A side's resultant is
//     then p t H, H the platen gap (for a straight chain).
//   chain springs: neighbours i, i+1 are joined by a linear spring of stiffness
//     k_c = stiffness_factor x p t [N/m] whose rest length is the chain's chord (the distance
//     between its end discs) over its number of links: the springs keep the discs evenly
//     spaced along the chain (a disc pushed along the chain by a contact of angle theta
//     stretches its links by about tan(theta) / stiffness_factor, 5 % at the default 20), and
//     the chain shortens with the specimen without compression (with clamped ends, below, the
//     rest length is the chain's own length over its links instead: the springs then only keep
//     the spacing even and carry no net tension between the clamps) (an axially soft membrane:
//     a chain of fixed rest length would carry 4 p t s at 20 % axial strain and buckle). Only
//     the bulge stretches the chain: a bulge of 1 % extra length gives a tension of
//     0.01 stiffness_factor p t s, a confinement of its own of that times the curvature
//     (under 1 % of p for a specimen of some 50 discs of height).
//   The membrane discs touch the specimen with the walls' contact (friction wall_friction,
//   default 0: a lubricated membrane), each weighs what the smallest specimen disc weighs (a
//   light membrane: its inertia does not lag the specimen), has the specimen's damping, and two
//   end discs are fixed in y to the platens (they move with them) and free in x during the
//   confinement, and by default during the loading too. Free ends let the whole specimen slide
//   sideways along the frictionless platens once a shear band has formed: nothing holds it in x
//   (the pressures of the two chains cancel exactly), local damping does not stop a force-free
//   drift, and in 2 of 30 sand tests at 300 Pa the specimen drifted by twice its width until it
//   slid off a platen's end (the leak check ends such a test `unstable`, it is never silent).
//   Option clamp_ends fixes the end discs to the platens in x from the start of the loading, as
//   a laboratory membrane is sealed to its end caps: no drift, but the clamped corners carry
//   part of the specimen's push through the chain springs, the measured sigma_3 departs from
//   the pressure by 1-3 % at 10-20 % strain and the sand tests end `servo_failed`
//   (reports/sand/README.md), so it is not the default.
// Measurements:
//   sigma_side = the x-resultant of the contact forces on a side's discs (the specimen's push;
//     chain springs are internal, the frictionless platens push only in y) / (H t); with
//     clamped ends the end discs carry the clamp's reaction as well, so the sum runs over the
//     inner discs only and is divided by their share h t of the pressure's x-resultant (h = the
//     sum of their half chords' heights, about H - 2 r_m - one spacing): the equilibrium of the
//     free part of the membrane;
//   mean width W = A_c / (y_top end - y_bottom end) - 2 r_m: the area A_c enclosed by the two
//     chains of centres (shoelace), divided by their height, less the membrane's thickness;
//     the specimen's area is W H. A rigid test measures the same quantities on its walls.
// Platen servo (the confinement): the vertical resultant of both chains' pressure is
// p t [(x_R - x_L)_top - (x_R - x_L)_bottom] (end centres), not zero when the specimen is not a
// rectangle; a platen servoed to sigma_3 on the mean width would leave that force unbalanced
// and the specimen would drift along y with the platens. Each platen is therefore servoed on
// its own loaded length, the width between the membranes at its end (bottom_width,
// top_width): pressure and platens then close the contour and cancel exactly.
// Leak check: contains() tells whether every specimen centre lies between the chains (at its
// height) and between the platens (a centre up to its radius beyond a platen counts as inside:
// the platens are one-sided walls that push it back, line_wall.h).
//
// Units SI; compression positive; p in Pa, t the stress thickness [m].
#pragma once

#include <array>
#include <string>
#include <vector>

#include "experiments/biaxial/box_walls.h"
#include "solver/vec2.h"

namespace demcal {
class World;
struct WorldSetup;
}  // namespace demcal

namespace demcal::biaxial {

struct MembraneOptions {
  double radius_factor = 1.0;     ///< r_m / largest specimen radius [-], > 0
  double spacing_factor = 1.0;    ///< initial centre spacing / r_m [-], in (0, 2]
  double stiffness_factor = 20.0;  ///< chain spring k_c / (p t) [-], >= 0
  /// End discs fixed to the platens in x from the start of the loading (see above,
  /// --membrane-ends clamped); false (default): free in x throughout.
  bool clamp_ends = false;
  /// From the start of the loading, the mean x of each platen's two end discs is tied to its
  /// value then by a spring of stiffness k_c (half its force on each disc): the common drift
  /// along the platens is held, the ends still spread and close freely, and the tether's
  /// forces cancel in the mean sigma_3 (--membrane-ends anchored).
  bool anchor_ends = false;
  bool IsValid(std::string* error) const;
};

/// The two chains of a World (ids) and their forces and measures.
class Membrane {
 public:
  Membrane() = default;
  /// Appends the discs of both chains to setup.particles (material `material`; groups
  /// `group_free` for the inner discs, `group_bottom` / `group_top` for the ends, which the
  /// caller creates with kFixY) along the lateral sides of `box`. Throws std::invalid_argument
  /// for invalid options or a box too small for a chain.
  static Membrane add_to(WorldSetup& setup, const BoxGeometry& box, double max_radius,
                         const MembraneOptions& options, int material, int group_free,
                         int group_bottom, int group_top);

  /// Sets the pressure and chain-spring forces on every disc for the next step.
  void apply(World& world, double pressure, double thickness) const;
  /// Smallest oscillation step of the chain springs alone [s]: min over the discs of
  /// sqrt(m / (2 k_c)) (two springs per disc), the World's critical-step estimate does not
  /// see them. +infinity without springs.
  double spring_critical_time_step(const World& world, double pressure, double thickness) const;
  /// Makes the end discs follow the platens in y [m/s].
  void follow_platens(World& world, double bottom_velocity, double top_velocity) const;
  /// Fixes the end discs in x where they are (World::set_group_fix); measure() then sums the
  /// inner discs only (see the file comment).
  void clamp_ends(World& world);
  /// Records the end pairs' mean x for the anchor (see MembraneOptions::anchor_ends).
  void anchor_ends(const World& world);
  bool clamped() const { return clamped_; }

  struct Measure {
    std::array<double, 2> sigma{};  ///< by kLeft, kRight: compression positive [Pa]
    double width = 0.0;             ///< mean width between the membranes [m]
    /// Width between the membranes' inner surfaces at their bottom and top ends [m]: the
    /// platens' loaded lengths while they are servoed (see the file comment).
    double bottom_width = 0.0, top_width = 0.0;
    double sigma_x() const { return 0.5 * (sigma[0] + sigma[1]); }
  };
  /// `platen_gap` H [m], `thickness` t [m].
  Measure measure(const World& world, double platen_gap, double thickness) const;
  /// True when every particle of id < specimen_particles lies inside (see the file comment);
  /// otherwise false with the first offender in `message`.
  bool contains(const World& world, int specimen_particles, double bottom, double top,
                std::string* message) const;

  double radius() const { return radius_; }
  int discs() const { return static_cast<int>(chain_[0].size() + chain_[1].size()); }
  const std::vector<int>& chain(int side) const { return chain_[side]; }

 private:
  std::array<std::vector<int>, 2> chain_;  // ids, bottom to top; [0] left, [1] right
  double radius_ = 0.0;                    // r_m [m]
  double stiffness_factor_ = 0.0;
  int group_bottom_ = 0, group_top_ = 0;
  bool clamped_ = false;
  bool anchored_ = false;
  std::array<double, 2> anchor_x_{};  // bottom, top [m]
};

}  // namespace demcal::biaxial
