// Material files: a DemMaterial (dem_material.h) as TOML, read strictly and written back.
//
// The format (data/materials/li2022.toml is the annotated example):
//
//   name = "li2022"
//   [contact]                       # particle contact, Hertz-Mindlin (PFC form)
//   shear_modulus = 2.9e9           # G [Pa]
//   poisson_ratio = 0.2             # nu [-]
//   density = 2500.0                # [kg/m^3]
//   friction = 0.3                  # working friction [-]
//   damping = "local"               # "local", "viscous" or "none"
//   damping_coefficient = 0.4       # [-] (required unless damping = "none")
//   [bonds]
//   youngs_modulus = 2.0e8          # E_b [Pa]
//   shear_modulus = 2.0e8           # G_b [Pa]
//   tensile_strength = 1.0e7        # T [Pa] (>= 0; 0 = bonds break at once: unbonded)
//   shear_strength = 2.0e7          # C [Pa] (>= 0)
//   length = "sum_of_radii"         # or "bonding_distance"         (optional)
//   shear_criterion = "strength"    # or "coulomb"                  (optional)
//   gap_tolerance = 0.0             # [m]                           (optional)
//   [particles]
//   mass_model = "sphere"           # or "disc"
//   sizes = [{ radius = 60.0, fraction = 0.5 }, { radius = 80.0, fraction = 0.5 }]
//   [stress]
//   thickness_rule = "given"        # or "packing"
//   thickness = 90.0                # [m] (only with "given")
//
// Reading is strict (experiments/scene/toml_reader.h): an unknown or unused key, a wrong type
// or a value out of range throws scene::ConfigError naming the file, the key and the line.
// Writing gives a file in the same format, with every number in its shortest round-trip form
// and its unit in a comment, so read_material_file(write_material_file(m)) == m exactly: the
// calibration writes such files and the biaxial command accepts them as they are.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <string>
#include <string_view>

#include "experiments/biaxial/dem_material.h"

namespace demcal::biaxial {

/// Reads a material file. Throws scene::ConfigError (file, key, line) on any problem.
DemMaterial read_material_file(const std::filesystem::path& file);
/// The same from text; `file_name` is what messages call it.
DemMaterial parse_material(std::string_view toml_text, const std::string& file_name);

/// Writes `material` in the format above. `header` (may be empty) becomes leading comment
/// lines (each line prefixed with "# "). Throws std::invalid_argument when the material is
/// not valid (DemMaterial::IsValid).
void write_material(const DemMaterial& material, std::ostream& out, const std::string& header = "");
/// Writes to a file; throws std::runtime_error when the file cannot be written.
void write_material_file(const DemMaterial& material, const std::filesystem::path& file,
                         const std::string& header = "");

}  // namespace demcal::biaxial
