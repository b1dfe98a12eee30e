#include "biaxial_options.h"

#include "calibration/suite_report.h"
#include "experiments/material/material_file.h"

namespace demcal::cli {

calibration::BiaxialSuiteOptions biaxial_suite_options(const BiaxialArguments& a,
                                                       const biaxial::DemMaterial& material) {
  calibration::BiaxialSuiteOptions o = calibration::suite_profile(
      a.profile == "fast" ? calibration::SuiteProfile::kFast : calibration::SuiteProfile::kPaper);
  o.confining_pressures.clear();
  for (double p : a.pressures_mpa) o.confining_pressures.push_back(p * 1e6);
  o.seeds.clear();
  for (int k = 0; k < a.seeds; ++k) o.seeds.push_back(a.seed + static_cast<uint64_t>(k));
  calibration::apply_laboratory_defaults(material, o);
  if (!std::isnan(a.width)) o.specimen.width = a.width;
  if (!std::isnan(a.height)) o.specimen.height = a.height;
  if (!std::isnan(a.compaction_mpa)) o.specimen.compaction_stress = a.compaction_mpa * 1e6;
  o.specimen.friction = a.preparation_friction;
  o.specimen.threads = a.threads;
  if (!std::isnan(a.dt)) o.test.dt = a.dt;
  o.test.dt_retries = a.dt_retries;
  if (a.averaging_steps > 0) o.test.averaging_steps = a.averaging_steps;
  if (!std::isnan(a.membrane_stiffness)) o.test.membrane.stiffness_factor = a.membrane_stiffness;
  o.test.membrane.clamp_ends = a.membrane_ends == "clamped";
  o.test.membrane.anchor_ends = a.membrane_ends == "anchored";
  o.test.boundary = a.boundary == "membrane" ? biaxial::BiaxialOptions::Boundary::kMembrane
                                             : biaxial::BiaxialOptions::Boundary::kRigid;
  if (!std::isnan(a.strain_rate)) o.test.strain_rate = a.strain_rate;
  if (!std::isnan(a.max_strain)) o.test.max_axial_strain = a.max_strain;
  if (!std::isnan(a.post_peak_stop)) o.test.post_peak_stop_fraction = a.post_peak_stop;
  o.test.wall_friction = a.wall_friction;
  o.test.gravity = a.gravity;
  o.test.bond_after_confinement = a.bond_after_confinement;
  o.test.threads = a.threads;
  o.jobs = a.jobs;
  return o;
}

void write_biaxial_outputs(const biaxial::DemMaterial& material, const std::string& material_file,
                           const calibration::BiaxialSuiteResult& result,
                           const calibration::BiaxialSuiteOptions& options,
                           const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  biaxial::write_material_file(material, dir / "material.toml",
                               "Material of this run, as read from " + material_file);
  calibration::write_suite_outputs(result, options, material_file, dir);
}

}  // namespace demcal::cli
