// Servo control of a rigid line wall on its measured stress (PFC's wall servo, with a
// velocity feed-forward).
//
// The wall moves along its outward normal (away from the specimen) with
//     v = v_ff + g (sigma_measured - sigma_target) [+ integral term],     |v| <= v_max,
// so it backs off when the stress is too high and advances when it is too low. The gain g is
// chosen from the stiffness of the wall's contacts so that, were the wall contacts the only
// compliance, one step would remove the fraction alpha of the stress error:
//     d sigma = k_w v dt / A   =>   g = alpha A / (k_w dt)   [m/(s Pa)]
// with k_w the sum of the tangent normal stiffnesses of the wall's contacts [N/m], A the wall's
// loaded area (contact length x stress thickness) [m^2] and dt the time step [s]. The specimen
// behind the contacts is softer than the contacts alone, so the real correction per step is
// less than alpha: the loop is over-damped for alpha < 1 (no oscillation) on a quasi-static
// specimen. alpha = 0.5 is the usual choice (alpha = 1 oscillates in the confinement of the
// paper's specimen). Without contacts (k_w = 0) the gain is infinite and the clamp v_max sets
// the approach speed.
//
// Feed-forward v_ff (default on): the stiffness-weighted mean velocity of the particles that
// touch the wall, along the outward normal. A proportional servo needs an error
// e = v / g to move at speed v; when the specimen dilates quickly (a shear band after the
// peak, up to several m/s at 1 MPa) that error is tens of per cent of sigma_3. Following the
// contacts' own velocity keeps the overlaps, hence the force, constant, and leaves the
// proportional term only the correction. Measured on the paper's material (4 km x 8 km,
// 1670 particles): worst 5 s mean of sigma_3 off by 2-35 % without it, under 0.2 % with it,
// from 1 to 200 MPa.
// Integral action (integral_steps > 0, default off) removes the steady error of a pure
// proportional servo; with the feed-forward it is not needed, and it overshoots in a large
// confinement step (200 MPa from 2 MPa).
//
// Pure functions (servo_gain, servo_velocity, wall_contacts) plus a small WallServo that
// keeps the gain and the integral between updates. Units SI; stresses compression positive.
#pragma once

#include <string>
#include <vector>

#include "solver/vec2.h"

namespace demcal {
class World;
}

namespace demcal::biaxial {

struct ServoOptions {
  /// alpha [-]: fraction of the stress error removed per step by the wall contacts alone.
  /// In (0, 1]; default 0.5.
  double relaxation = 0.5;
  /// |v| limit [m/s]; 0 = automatic: max_step_fraction x (smallest radius) / dt.
  double max_velocity = 0.0;
  /// Automatic clamp as a fraction of the smallest radius per step [-]; default 0.01.
  double max_step_fraction = 0.01;
  /// Steps between two evaluations of the wall contacts (gain and feed-forward); default 1.
  int stiffness_update_every = 1;
  /// Integral action: time constant T_i in steps [-]; 0 = proportional only. See the file
  /// comment.
  double integral_steps = 0.0;
  /// Feed-forward: add the stiffness-weighted mean velocity of the particles touching the
  /// wall (along its normal) to the servo velocity, evaluated at every stiffness update.
  /// Default on (see the file comment).
  bool velocity_feed_forward = true;

  bool IsValid(std::string* error) const;
};

/// g = alpha A / (k dt) [m/(s Pa)]; +infinity when k <= 0.
double servo_gain(double contact_stiffness, double wall_area, double dt, double relaxation);

/// Outward wall speed v = g (measured - target), clamped to [-v_max, v_max] [m/s]. An infinite
/// gain gives +-v_max (0 when measured == target).
double servo_velocity(double measured_stress, double target_stress, double gain,
                      double max_velocity);

/// The contacts of a line wall: the sum of their tangent normal stiffnesses dF_n/dU_n [N/m]
/// (Hertz-Mindlin: 1.5 C_n sqrt(2 r U_n) per contact, R~ = 2 r for a flat wall; linear: k_n)
/// and the stiffness-weighted mean velocity of the touching particles along `normal` [m/s],
/// from the current state.
struct WallContacts {
  double stiffness = 0.0;        ///< [N/m]
  double particle_velocity = 0.0;  ///< [m/s] (0 without contacts)
  int count = 0;
};
/// `candidates`: particle ids to look at (nullptr = all particles).
WallContacts wall_contacts(const World& world, int wall, const Vec2& normal,
                           const std::vector<int>* candidates = nullptr);
/// Ids of the active particles whose surface is within `margin` [m] of the wall.
std::vector<int> particles_near_wall(const World& world, int wall, double margin);
/// wall_contacts(...).stiffness.
double wall_contact_stiffness(const World& world, int wall);

/// A servo on one wall: holds the gain between stiffness updates.
class WallServo {
 public:
  WallServo() = default;
  explicit WallServo(const ServoOptions& options) : options_(options) {}

  /// Sets the gain from the stiffness k [N/m], loaded area A [m^2] and time step dt [s].
  void set_stiffness(double contact_stiffness, double wall_area, double dt);
  /// Outward speed [m/s] for this step (updates the integral term).
  double velocity(double measured_stress, double target_stress, double max_velocity);
  double gain() const { return gain_; }
  /// The integral term [m/s].
  double integral_velocity() const { return integral_; }
  void reset_integral() { integral_ = 0.0; }
  const ServoOptions& options() const { return options_; }

 private:
  ServoOptions options_;
  double gain_ = 0.0;
  double integral_ = 0.0;
};

}  // namespace demcal::biaxial
