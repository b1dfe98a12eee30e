// Shared by the biaxial tests: the paper's material as shipped in data/materials/li2022.toml.
#pragma once

#include "calibration/biaxial_suite.h"
#include "experiments/material/material_file.h"

namespace demcal::testing {

/// 1 km x 2 km specimens (about 100 particles) at 10 and 40 MPa, seeds 1-2, fast loading to
/// 6 % strain: seconds, not a measurement of the material.
inline demcal::calibration::BiaxialSuiteOptions tiny_suite_options() {
  demcal::calibration::BiaxialSuiteOptions o;
  o.confining_pressures = {10e6, 40e6};
  o.seeds = {1, 2};
  o.specimen.width = 1000.0;
  o.specimen.height = 2000.0;
  o.test.strain_rate = 1e-4;
  o.test.max_axial_strain = 0.06;
  o.test.threads = 1;
  o.jobs = 2;
  return o;
}

inline demcal::biaxial::DemMaterial paper_material() {
  return demcal::biaxial::read_material_file(DEMCAL_SOURCE_DIR "/data/materials/li2022.toml");
}

}  // namespace demcal::testing
