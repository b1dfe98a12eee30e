// Hertz-Mindlin contact law in the PFC form of the physics brief (docs/li2022-model.md, s. 3):
//   R~  = 2 R_A R_B / (R_A + R_B)              (R~ = 2 R for a particle on a flat wall)
//   F_n = [2 G sqrt(2 R~) / (3 (1 - nu))] U_n^(3/2)          no tension
//   k_s = [2 (3 G^2 (1 - nu) R~)^(1/3) / (2 - nu)] F_n^(1/3)
// Substituting F_n into k_s gives k_s = [2 sqrt(2) G / (2 - nu)] sqrt(R~ U_n), so one square
// root s = sqrt(R~ U_n) serves both:  F_n = C_n s U_n / sqrt(R~) * sqrt(R~) = c_n s U_n,
// with the per-pair constants below. All functions are pure; units in the comments.
#pragma once

#include <cmath>

namespace demcal::hertz {

/// C_n [Pa] such that F_n = C_n sqrt(R~) U_n^(3/2). G [Pa] shear modulus, nu [-] Poisson ratio.
inline double normal_constant(double shear_modulus, double poisson_ratio) {
  return 2.0 * shear_modulus * std::sqrt(2.0) / (3.0 * (1.0 - poisson_ratio));
}

/// C_s [Pa] such that k_s = C_s sqrt(R~ U_n).
inline double shear_constant(double shear_modulus, double poisson_ratio) {
  return 2.0 * std::sqrt(2.0) * shear_modulus / (2.0 - poisson_ratio);
}

/// R~ [m] of the brief for two radii [m]. A flat wall is the limit r_b -> infinity: 2 r_a.
inline double brief_radius(double r_a, double r_b) { return 2.0 * r_a * r_b / (r_a + r_b); }

/// Normal force [N] (compression positive) at overlap U_n [m] > 0.
inline double normal_force(double c_n, double r_tilde, double overlap) {
  return c_n * std::sqrt(r_tilde) * overlap * std::sqrt(overlap);
}

/// Tangent normal stiffness dF_n/dU_n [N/m] = 1.5 C_n sqrt(R~ U_n).
inline double normal_tangent_stiffness(double c_n, double r_tilde, double overlap) {
  return 1.5 * c_n * std::sqrt(r_tilde * overlap);
}

/// Shear stiffness [N/m] as the brief defines it from F_n (equal to C_s sqrt(R~ U_n)).
inline double shear_stiffness_from_force(double shear_modulus, double poisson_ratio,
                                         double r_tilde, double normal_force_n) {
  return 2.0 * std::cbrt(3.0 * shear_modulus * shear_modulus * (1.0 - poisson_ratio) * r_tilde) /
         (2.0 - poisson_ratio) * std::cbrt(normal_force_n);
}

/// Elastic energy [J] stored in the normal spring: integral of F_n dU_n = (2/5) F_n U_n.
inline double normal_energy(double c_n, double r_tilde, double overlap) {
  return 0.4 * normal_force(c_n, r_tilde, overlap) * overlap;
}

/// Rayleigh time step [s] of a particle of radius r [m]: pi r sqrt(rho/G) / (0.1631 nu + 0.8766),
/// the usual estimate for Hertzian assemblies (used when a particle has no contact).
inline double rayleigh_time_step(double radius, double density, double shear_modulus,
                                 double poisson_ratio) {
  return M_PI * radius * std::sqrt(density / shear_modulus) / (0.1631 * poisson_ratio + 0.8766);
}

}  // namespace demcal::hertz
