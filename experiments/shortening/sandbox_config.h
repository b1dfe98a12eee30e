// The shortening (sandbox) experiment of Li et al. (2022) as a configuration: the box and its
// walls, the generation and settling of the rock layer, the marker layers, the bonding and the
// shortening itself. read_sandbox_config() reads it from a strict TOML file
// (data/shortening/li2022.toml is the paper's case; docs/shortening.md lists every key).
//
// Frame. Every length of the experiment is in metres in the *sandbox frame*: the origin is the
// centre of the bottom-left wall particle, x to the right, y up. The base (bottom-wall centres)
// is y = 0, the moving left wall starts at x = 0 and the fixed right wall is at x = box.width.
// This is the frame of the paper's published snapshots (in km there); the authors' scripts
// carry a +1000 m offset, which `from_offset` removes from a `--from` particle file.
//
// Conventions: SI units, compression positive (solver/conventions.h). The rock material (contact
// law, bonds, sizes, mass model, stress thickness) comes from a material file
// (experiments/material/material_file.h), so that a calibrated material can be run unchanged.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/material/dem_material.h"
#include "experiments/shortening/stratigraphy.h"
#include "experiments/shortening/surface_processes.h"
#include "solver/world.h"

namespace demcal::shortening {

enum class WallKind {
  kParticles,  ///< rows of touching fixed particles (the paper)
  kLines,      ///< rigid line segments
};
const char* to_string(WallKind kind);  ///< "particles" / "lines"

struct SandboxBox {
  double width = 60000.0;   ///< [m] between the side walls (centres of their particles)
  double height = 15000.0;  ///< [m] generation region above the base, and the side walls' height
};

struct SandboxWalls {
  WallKind kind = WallKind::kParticles;
  /// The base's own kind (`base = "particles"` or `"line"`), when it differs from the side
  /// walls'; unset = `kind`.
  std::optional<WallKind> base_kind;
  double bottom_radius = 40.0;  ///< [m] radius of the bottom row's particles (the paper)
  double side_radius = 80.0;    ///< [m] radius of the side rows' particles (the paper)
  /// Number of particles of the bottom row and of each side row, spread evenly over the row's
  /// span (gaps allowed, smaller than the smallest grain's diameter); unset = touching rows
  /// (751 and 94 on the paper's box). The paper's text says 749 and 92 (brief, section 8).
  std::optional<int64_t> bottom_count, side_count;
  double friction = 0.3;        ///< [-] wall friction during shortening (0 while settling)
  /// Each wall's own friction during shortening [-], when it differs from `friction`: the base
  /// (bottom row or line), the backstop (the moving left wall) and the far (right) wall.
  std::optional<double> base_friction, backstop_friction, far_wall_friction;
  double base() const { return base_friction.value_or(friction); }
  double backstop() const { return backstop_friction.value_or(friction); }
  double far_wall() const { return far_wall_friction.value_or(friction); }
  WallKind base_wall() const { return base_kind.value_or(kind); }
  /// [m] radius of the base row's particles, 0 for a line base.
  double base_radius() const { return base_wall() == WallKind::kParticles ? bottom_radius : 0.0; }
  /// [m] radius of the side rows' particles, 0 for line walls.
  double side_row_radius() const { return kind == WallKind::kParticles ? side_radius : 0.0; }
};

/// Random placement of the material's particle mix in the box (random_fill.h): the sizes in
/// the number fractions, each disc at uniform random positions clear of the walls until it
/// overlaps no other; filling stops at the first disc that fails `max_failed_tries` times (the
/// paper: 2000, giving 25,027 discs in 60 km x 15 km).
struct SandboxGeneration {
  int max_failed_tries = 2000;  ///< tries of one disc before the filling ends
  uint64_t seed = 1;           ///< std::mt19937_64 seed (bitwise reproducible)
  int64_t max_particles = 200000;  ///< safety limit on the count [-]
  /// [m] top of the fill region above the base; unset = box.height. A lower fill falls less
  /// far: soft grains (the sand's 7.5e3 N/m) land without overlaps of most of a radius.
  std::optional<double> height;
};

/// One settling stage: delete the rock particles whose centre is above `delete_above` (when
/// set), then run `steps` steps under gravity with friction 0.
struct SettlingStage {
  std::optional<double> delete_above;  ///< [m] above the base
  int64_t steps = 0;
};

struct SandboxSettling {
  double dt = 0.05;  ///< [s]
  /// Largest move of a particle in one step, in radii, before the run counts as unstable. The
  /// discs of the paper's 15 km box fall freely to about 420 m/s (gravity less the local
  /// damping's 0.4 share): 21 m = 0.35 of a 60 m radius per step of 0.05 s, which is falling,
  /// not instability. The shortening keeps the solver's default of 0.25.
  double max_step_fraction = 0.5;
  std::vector<SettlingStage> stages = {{std::nullopt, 50000}, {6000.0, 5000}, {5000.0, 10000}};
};

/// A marker layer: rock particles with centres in [bottom, top) above the base get `colour`.
struct MarkerLayer {
  double bottom = 0.0;  ///< [m]
  double top = 0.0;     ///< [m]; +infinity for a cap
  int colour = 0;
};

struct SandboxLayers {
  int rock_colour = 4;  ///< the paper's colour of ordinary rock
  /// The paper's layers: 6, 9, 1, 7 at 0.7-1.0, 1.7-2.0, 2.7-3.0, 3.7-4.0 km; cap 5 above 4.7 km.
  std::vector<MarkerLayer> layers = {{700.0, 1000.0, 6},  {1700.0, 2000.0, 9},
                                     {2700.0, 3000.0, 1}, {3700.0, 4000.0, 7},
                                     {4700.0, 1.0e300, 5}};
};

/// What moves during the shortening.
enum class ShorteningDriver {
  kBackstop,  ///< the left wall (backstop) moves right at wall_speed (the paper)
  kBase,      ///< the base moves left at wall_speed under the fixed backstop (a subduction-style
              ///<   pull); the far wall moves with it, so the pile rides the base into the
              ///<   backstop. The base is made long enough for the whole run.
};
const char* to_string(ShorteningDriver d);  ///< "backstop" / "base"

struct SandboxShortening {
  ShorteningDriver driver = ShorteningDriver::kBackstop;  ///< key `moving`
  double wall_speed = 2.0;         ///< [m/s] of the driver (backstop to the right, base to the left)
  double total = 20000.0;          ///< [m] total shortening
  double dt = 0.05;                ///< [s]
  double output_every = 1000.0;    ///< [m] of shortening between snapshots (and at the end)
  double checkpoint_every = 1000.0;///< [m] of shortening between checkpoints
  int64_t timeseries_every = 1000; ///< [steps] between time-series rows
  double max_dt_ratio = 2.0;       ///< dt above this x the critical estimate is an input error
  /// Largest move of a particle in one step, in radii, before the run counts as unstable (the
  /// solver's 0.25 by default). A soft undamped sand squeezes single grains out at many times
  /// the wall speed (data/shortening/li2021_sand.toml: 0.5).
  double max_step_fraction = 0.25;
  Vec2 from_offset{1000.0, 1000.0};///< [m] subtracted from the centres of a --from xyr file
  /// Damping of every layer's material during the shortening in place of the materials' own
  /// (which the settling keeps): e.g. the sand paper's local 0 plus a viscous normal dashpot.
  std::optional<DampingType> damping;           ///< "local", "viscous" or "none"
  std::optional<double> damping_coefficient;    ///< alpha or beta [-]
  std::optional<double> dashpot_coefficient;    ///< constant normal dashpot c_n [N s/m]
};

/// How `demcal analyze` reads this sandbox's snapshots (written into run.json): the surface
/// columns and the length unit of its tables. Defaults: the paper's (200 m columns, km).
struct SandboxAnalysis {
  std::optional<double> column_width;  ///< [m] wedge surface columns; unset = 200 m
  std::string length_unit = "auto";    ///< "km", "m" or "auto" (km for a box >= 1 km wide)
  /// The unit the tables use: "km" or "m".
  std::string unit(double box_width) const {
    if (length_unit != "auto") return length_unit;
    return box_width >= 1000.0 ? "km" : "m";
  }
};

struct SandboxOutput {
  std::filesystem::path dir;  ///< resolved against the config file's folder
  bool vtk = true;            ///< VTK snapshots (particles/) with particles.pvd
  bool stress = true;         ///< snapshots/stress_<step>.csv
  bool bond_states = true;    ///< snapshots/bonds_<step>.csv
  bool particles_csv = true;  ///< particles/particles_<step>.csv (full state, with walls)
};

struct SandboxConfig {
  std::filesystem::path file;          ///< the TOML file
  std::string name = "sandbox";
  std::filesystem::path material_file; ///< resolved
  biaxial::DemMaterial material;       ///< read from material_file (or replaced by --material)
  SandboxBox box;
  SandboxWalls walls;
  SandboxGeneration generation;
  SandboxSettling settling;
  SandboxLayers layers;
  SandboxStratigraphy stratigraphy;    ///< empty: one material (`material`) for the whole pile
  SandboxShortening shortening;
  SandboxSurface surface;              ///< [sedimentation] and [erosion]; off by default
  SandboxAnalysis analysis;
  SandboxOutput output;
  double gravity = 9.8;                ///< [m/s^2] downwards (-y), settling and shortening
  int threads = 0;                     ///< OpenMP threads; 0 = the OpenMP default
  nlohmann::ordered_json resolved;     ///< every key with the value used
  nlohmann::ordered_json units;

  /// Steps of the shortening: total / (speed dt), rounded; and the steps per output interval.
  int64_t shortening_steps() const;
  int64_t steps_per_output() const;
  int64_t steps_per_checkpoint() const;
  double shortening_per_step() const { return shortening.wall_speed * shortening.dt; }

  /// False with a message naming the key when a value is out of range or inconsistent.
  bool IsValid(std::string* error) const;
};

/// The stratigraphy layer whose material the sedimentation's grains get: the one named by
/// sedimentation.layer, else the top layer; -1 without a stratigraphy (the sandbox's material).
int sediment_layer(const SandboxConfig& config);

/// Replaces the sandbox's material (the command's --material): the packing's, and that of every
/// layer that names no material of its own. Throws scene::ConfigError (file `material_file`)
/// when the result is not valid (SandboxConfig::IsValid).
void replace_material(SandboxConfig& config, const std::filesystem::path& material_file,
                      const biaxial::DemMaterial& material);

/// Reads and checks a sandbox file. Throws scene::ConfigError naming the file, key and line.
SandboxConfig read_sandbox_config(const std::filesystem::path& file);

}  // namespace demcal::shortening
