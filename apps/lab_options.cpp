#include "lab_options.h"

#include <stdexcept>

#include "experiments/lab/laboratory_defaults.h"
#include "experiments/material/material_file.h"

namespace demcal::cli {

namespace {

void apply_common(const LabArguments& a, biaxial::SpecimenOptions& specimen, lab::SeatingOptions& seating,
                  double& dt, int& dt_retries, double& wall_friction, double& stop_fraction, int& threads) {
  if (!std::isnan(a.seating_mpa)) seating.stress = a.seating_mpa * 1e6;
  if (!std::isnan(a.compaction_mpa)) specimen.compaction_stress = a.compaction_mpa * 1e6;
  if (!std::isnan(a.dt)) dt = a.dt;
  dt_retries = a.dt_retries;
  if (!std::isnan(a.wall_friction)) wall_friction = a.wall_friction;
  if (!std::isnan(a.stop_fraction)) stop_fraction = a.stop_fraction;
  threads = a.threads;
}

}  // namespace

lab::UcsOptions ucs_options(const UcsArguments& a, const material::DemMaterial& material) {
  lab::UcsOptions o;
  lab::apply_laboratory_defaults(material, o);  // the material's [laboratory]; options override
  apply_common(a, o.specimen, o.seating, o.dt, o.dt_retries, o.wall_friction, o.post_peak_stop_fraction, o.threads);
  o.specimen.threads = a.threads;
  if (!std::isnan(a.strain_rate)) o.strain_rate = a.strain_rate;
  if (!std::isnan(a.width)) o.specimen.width = a.width;
  if (!std::isnan(a.height)) o.specimen.height = a.height;
  if (!std::isnan(a.max_strain)) o.max_axial_strain = a.max_strain;
  return o;
}

lab::BrazilianOptions brazilian_options(const BrazilianArguments& a, const material::DemMaterial& material) {
  lab::BrazilianOptions o;
  lab::apply_laboratory_defaults(material, o);
  apply_common(a, o.specimen, o.seating, o.dt, o.dt_retries, o.wall_friction, o.post_peak_stop_fraction, o.threads);
  if (!std::isnan(a.loading_rate)) o.loading_rate = a.loading_rate;
  if (!std::isnan(a.diameter)) o.diameter = a.diameter;
  return o;
}

lab::ReposeOptions repose_options(const ReposeArguments& a) {
  lab::ReposeOptions o;
  o.threads = a.threads;
  if (!std::isnan(a.friction)) o.friction = a.friction;
  if (!std::isnan(a.base_friction)) o.base_friction = a.base_friction;
  if (!std::isnan(a.width)) o.width = a.width;
  if (!std::isnan(a.height)) o.height = a.height;
  if (!std::isnan(a.base_length)) o.base_length = a.base_length;
  if (!std::isnan(a.gravity)) o.gravity = a.gravity;
  if (!std::isnan(a.compaction_pa)) o.compaction_stress = a.compaction_pa;
  if (!std::isnan(a.dt)) o.dt = a.dt;
  if (!std::isnan(a.max_time)) o.max_collapse_time = a.max_time;
  if (!std::isnan(a.dt_safety)) o.dt_safety = a.dt_safety;
  if (!std::isnan(a.rest_energy_ratio)) o.rest_energy_ratio = a.rest_energy_ratio;
  if (!std::isnan(a.rest_window)) o.rest_window = a.rest_window;
  return o;
}

std::vector<uint64_t> lab_seed_list(const LabArguments& a) {
  std::vector<uint64_t> seeds;
  for (int k = 0; k < a.seeds; ++k) seeds.push_back(a.seed + static_cast<uint64_t>(k));
  return seeds;
}

void prepare_lab_folder(const std::filesystem::path& dir, const material::DemMaterial& material,
                        const std::string& material_file) {
  std::filesystem::create_directories(dir);
  material::write_material_file(material, dir / "material.toml", "Material of this run, as read from " + material_file);
}

lab::PropertySpread read_ucs_for_ratio(const std::string& ucs_summary, const material::DemMaterial& material,
                                       const std::string& material_file) {
  const lab::LabSummaryFile s = lab::read_lab_summary(ucs_summary);
  if (s.test != "ucs") throw std::runtime_error("a summary of the '" + s.test + "' test, not of 'ucs'");
  const auto it = s.summary.find("ucs");
  if (it == s.summary.end() || it->second.count == 0 || !std::isfinite(it->second.mean))
    throw std::runtime_error("no measured 'ucs' in its summary (status " + s.status + ")");
  const std::filesystem::path beside = std::filesystem::path(ucs_summary).parent_path() / "material.toml";
  if (std::filesystem::exists(beside)) {
    if (!(material::read_material_file(beside) == material))
      throw std::runtime_error("its material (" + beside.string() + ") differs from " + material_file);
  } else if (s.material != material.name) {
    throw std::runtime_error("material '" + s.material + "', this run is of '" + material.name + "'");
  }
  return it->second;
}

double add_ucs_ratio(lab::LabSeedsResult& r, const lab::PropertySpread& ucs, const std::string& ucs_summary) {
  const auto t = r.summary.find("tensile_strength");
  if (t == r.summary.end()) return std::nan("");
  lab::PropertySpread q = lab::ratio_spread(ucs, t->second, "mean ucs of " + ucs_summary + " / mean tensile_strength");
  r.summary["ucs_to_tensile_ratio"] = q;
  return q.mean;
}

}  // namespace demcal::cli
