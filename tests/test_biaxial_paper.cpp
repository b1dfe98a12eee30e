// The paper's biaxial suite at a reduced size (CI's share of reports/biaxial/README.md): the
// paper's material (data/materials/li2022.toml) at its five pressures, and the loading-rate
// convergence the calibration defaults rely on. [slow]: about 20 s of one core.
//
// Reduced: a 2 km x 4 km specimen (418 particles, seed 1) instead of 4 km x 8 km, loaded at
// 8e-5 /s (4 x the default) and stopped at 70 % of the peak after the peak. The full-size
// figures are in reports/biaxial/README.md; what is checked here is what they established:
//   - every test converges with the servo within 1 %, the envelope is a good fit;
//   - the cohesion is the paper's within the seed-to-seed spread (paper 10.53 MPa; we measure
//     10-12 MPa at every size);
//   - the friction angle is 4-6 deg below the paper's 18.49 deg (13.3-14.3 deg measured at
//     every size, rate and time step; the report explains what we tried). This band is a
//     regression guard on a known, documented discrepancy, not the paper's value: if a
//     change moves phi out of it, the report must be redone.
//   - halving the loading rate on the same specimen moves c by < 0.3 MPa and phi by < 0.3 deg.
#include <cmath>

#include <catch2/catch.hpp>

#include "calibration/biaxial_suite.h"
#include "biaxial_support.h"

using demcal::calibration::BiaxialSuiteOptions;
using demcal::calibration::BiaxialSuiteResult;
using demcal::calibration::run_biaxial_suite;

namespace {

BiaxialSuiteOptions reduced_paper_suite(double strain_rate) {
  BiaxialSuiteOptions o;  // the paper's 10, 20, 40, 60, 80 MPa
  o.seeds = {1};
  o.specimen.width = 2000.0;
  o.specimen.height = 4000.0;
  o.test.strain_rate = strain_rate;
  o.test.post_peak_stop_fraction = 0.7;
  o.test.threads = 1;
  o.jobs = 0;
  return o;
}

}  // namespace

TEST_CASE("the paper's material at the paper's five pressures, reduced size", "[biaxial][paper][slow]") {
  const auto material = demcal::testing::paper_material();
  const BiaxialSuiteResult fast = run_biaxial_suite(material, reduced_paper_suite(8e-5));
  INFO(fast.message);
  REQUIRE(fast.ok());
  CHECK(fast.tests_converged == 5);
  CHECK(fast.worst_servo_deviation < 0.01);
  const auto& e = fast.envelope();
  INFO("c = " << e.cohesion * 1e-6 << " MPa, phi = " << e.friction_angle_deg << " deg, R^2 = " << e.r_squared);
  CHECK(e.r_squared > 0.98);
  CHECK(e.cohesion > 9.0e6);
  CHECK(e.cohesion < 12.5e6);
  CHECK(e.friction_angle_deg > 12.5);
  CHECK(e.friction_angle_deg < 15.5);
  // Peaks rise with the confinement; strains at peak are those of a brittle bonded rock.
  for (std::size_t k = 1; k < fast.tests.size(); ++k)
    CHECK(fast.tests[k].result.peak_deviator > fast.tests[k - 1].result.peak_deviator);
  for (const auto& t : fast.tests) {
    CHECK(t.result.axial_strain_at_peak > 0.02);
    CHECK(t.result.axial_strain_at_peak < 0.2);
  }

  const BiaxialSuiteResult slow = run_biaxial_suite(material, reduced_paper_suite(4e-5));
  REQUIRE(slow.ok());
  const auto& s = slow.envelope();
  INFO("at 4e-5 /s: c = " << s.cohesion * 1e-6 << " MPa, phi = " << s.friction_angle_deg << " deg");
  CHECK(std::abs(s.cohesion - e.cohesion) < 0.3e6);
  CHECK(std::abs(s.friction_angle_deg - e.friction_angle_deg) < 0.3);
}
