#include "experiments/shortening/sandbox_config.h"

#include <cmath>
#include <limits>

#include "experiments/material/material_file.h"
#include "experiments/scene/config_error.h"
#include "experiments/scene/toml_reader.h"

namespace demcal::shortening {

using scene::ConfigError;
using scene::TableReader;

const char* to_string(WallKind kind) {
  return kind == WallKind::kLines ? "lines" : "particles";
}

namespace {

// Steps of a shortening distance at the wall's step length; nullopt when not (close to) whole.
std::optional<int64_t> whole_steps(double distance, double per_step) {
  const double s = distance / per_step;
  const double r = std::round(s);
  if (r < 1.0 || std::abs(s - r) > 1e-6 * std::max(1.0, r)) return std::nullopt;
  return static_cast<int64_t>(r);
}

}  // namespace

const char* to_string(ShorteningDriver d) {
  return d == ShorteningDriver::kBase ? "base" : "backstop";
}

int64_t SandboxConfig::shortening_steps() const {
  return static_cast<int64_t>(std::llround(shortening.total / shortening_per_step()));
}
int64_t SandboxConfig::steps_per_output() const {
  return static_cast<int64_t>(std::llround(shortening.output_every / shortening_per_step()));
}
int64_t SandboxConfig::steps_per_checkpoint() const {
  return static_cast<int64_t>(std::llround(shortening.checkpoint_every / shortening_per_step()));
}

bool SandboxConfig::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  std::string err;
  if (!material.IsValid(&err)) return fail("material: " + err);
  if (!(box.width > 0.0) || !(box.height > 0.0)) return fail("box.width and box.height must be > 0");
  if (!(walls.bottom_radius > 0.0) || !(walls.side_radius > 0.0))
    return fail("walls.bottom_radius and walls.side_radius must be > 0");
  if (!(walls.friction >= 0.0)) return fail("walls.friction must be >= 0");
  // A counted row: its discs must not overlap, and its gaps must hold the smallest grain.
  auto counted_row = [&](const char* key, int64_t n, double span, double r) -> std::string {
    const double spacing = span / static_cast<double>(n - 1);
    char b[200];
    if (spacing < 2.0 * r * (1.0 - 1e-9)) {
      std::snprintf(b, sizeof(b), "walls.%s: %lld particles of radius %g m overlap over %g m "
                    "(spacing %g m < 2r)", key, static_cast<long long>(n), r, span, spacing);
      return b;
    }
    if (spacing - 2.0 * r >= 2.0 * material.min_radius()) {
      std::snprintf(b, sizeof(b), "walls.%s: gaps of %g m between the wall particles let the "
                    "smallest grain (radius %g m) through", key, spacing - 2.0 * r,
                    material.min_radius());
      return b;
    }
    return "";
  };
  if (walls.bottom_count) {
    if (shortening.driver == ShorteningDriver::kBase)
      return fail("walls.bottom_count: not with shortening.moving = \"base\" (the moving base's "
                  "row spans its travel)");
    const std::string e = counted_row("bottom_count", *walls.bottom_count, box.width, walls.bottom_radius);
    if (!e.empty()) return fail(e);
  }
  if (walls.side_count) {
    const std::string e = counted_row("side_count", *walls.side_count,
                                      box.height - walls.base_radius() - walls.side_radius,
                                      walls.side_radius);
    if (!e.empty()) return fail(e);
  }
  if (!(walls.base() >= 0.0) || !(walls.backstop() >= 0.0) || !(walls.far_wall() >= 0.0))
    return fail("walls.base_friction, backstop_friction and far_wall_friction must be >= 0");
  if (box.width < 4.0 * material.max_radius() || box.height < 4.0 * material.max_radius())
    return fail("box.width and box.height must hold at least 4 of the largest particles");
  if (generation.max_failed_tries < 1) return fail("generation.max_failed_tries must be >= 1");
  if (generation.max_particles < 1) return fail("generation.max_particles must be >= 1");
  if (!(settling.dt > 0.0)) return fail("settling.dt must be > 0");
  if (!(settling.max_step_fraction > 0.0) || settling.max_step_fraction > 1.0)
    return fail("settling.max_step_fraction must be in (0, 1]");
  for (const SettlingStage& s : settling.stages) {
    if (s.steps < 0) return fail("settling.stage: steps must be >= 0");
    if (s.delete_above && !(*s.delete_above > 0.0))
      return fail("settling.stage: delete_above must be > 0");
  }
  for (const MarkerLayer& l : layers.layers)
    if (!(l.top > l.bottom)) return fail("layers.layer: top must be above bottom");
  if (!(shortening.wall_speed > 0.0)) return fail("shortening.wall_speed must be > 0");
  if (!(shortening.dt > 0.0)) return fail("shortening.dt must be > 0");
  if (!(shortening.total >= 0.0)) return fail("shortening.total must be >= 0");
  const double per_step = shortening_per_step();
  if (shortening.total > 0.0 && !whole_steps(shortening.total, per_step))
    return fail("shortening.total is not a whole number of steps of wall_speed x dt = " +
                std::to_string(per_step) + " m");
  if (!whole_steps(shortening.output_every, per_step))
    return fail("shortening.output_every is not a whole number (>= 1) of steps of wall_speed x dt");
  if (!whole_steps(shortening.checkpoint_every, per_step))
    return fail("shortening.checkpoint_every is not a whole number (>= 1) of steps of wall_speed x dt");
  if (shortening.timeseries_every < 1) return fail("shortening.timeseries_every must be >= 1");
  if (!(shortening.max_dt_ratio > 0.0)) return fail("shortening.max_dt_ratio must be > 0");
  for (const StratigraphyLayer& l : stratigraphy.layers)
    if (const std::string why = unshareable(l.material, material); !why.empty())
      return fail("stratigraphy.layer '" + l.name + "': " + why +
                  " from the sandbox's material: one scene has one of each");
  if (shortening.damping_coefficient && !shortening.damping && stratigraphy.layers.empty() &&
      material.damping == DampingType::kNone)
    return fail("shortening.damping_coefficient is given but no damping is in use: give "
                "shortening.damping");
  if (threads < 0) return fail("threads must be >= 0");
  if (!(gravity >= 0.0)) return fail("gravity must be >= 0");
  return true;
}

int sediment_layer(const SandboxConfig& c) {
  const auto& layers = c.stratigraphy.layers;
  if (layers.empty()) return -1;
  for (std::size_t k = 0; k < layers.size(); ++k)
    if (layers[k].name == c.surface.sedimentation.layer) return static_cast<int>(k);
  return static_cast<int>(layers.size()) - 1;
}

void replace_material(SandboxConfig& c, const std::filesystem::path& material_file,
                      const biaxial::DemMaterial& material) {
  c.material_file = material_file;
  c.material = material;
  for (StratigraphyLayer& l : c.stratigraphy.layers)
    if (!l.own_material) {
      l.material_file = material_file;
      l.material = material;
    }
  std::string e;
  if (!c.IsValid(&e)) throw ConfigError(material_file.string(), "", 0, e);
}

SandboxConfig read_sandbox_config(const std::filesystem::path& file) {
  scene::TomlDocument doc = scene::TomlDocument::parse_file(file);
  TableReader root = doc.root();
  SandboxConfig c;
  c.file = file;
  const std::filesystem::path dir = file.parent_path();
  c.name = root.string_or("name", file.stem().string());
  c.material_file = dir / root.string("material");
  c.material = biaxial::read_material_file(c.material_file);
  const int64_t threads = root.integer_or("threads", 0);
  if (threads < 0 || threads > 4096) root.fail("threads", "must be in [0, 4096] (0 = OpenMP default)");
  c.threads = static_cast<int>(threads);
  c.gravity = root.number_or("gravity", c.gravity, "m/s^2");

  if (auto t = root.maybe_table("box")) {
    c.box.width = t->number_or("width", c.box.width, "m");
    c.box.height = t->number_or("height", c.box.height, "m");
  }
  if (auto t = root.maybe_table("walls")) {
    const std::string kind = t->choice_or("kind", "particles", {"particles", "lines"});
    c.walls.kind = kind == "lines" ? WallKind::kLines : WallKind::kParticles;
    if (t->has("base")) {
      const std::string base = t->choice("base", {"particles", "line"});
      c.walls.base_kind = base == "line" ? WallKind::kLines : WallKind::kParticles;
    }
    if (c.walls.base_wall() == WallKind::kParticles)
      c.walls.bottom_radius = t->number_or("bottom_radius", c.walls.bottom_radius, "m");
    if (c.walls.kind == WallKind::kParticles)
      c.walls.side_radius = t->number_or("side_radius", c.walls.side_radius, "m");
    auto count = [&](const char* key, std::optional<int64_t>* field) {
      *field = t->maybe_integer(key);
      if (*field && (**field < 2 || **field > 100000000)) t->fail(key, "must be in [2, 1e8] [-]");
    };
    if (c.walls.base_wall() == WallKind::kParticles) count("bottom_count", &c.walls.bottom_count);
    if (c.walls.kind == WallKind::kParticles) count("side_count", &c.walls.side_count);
    c.walls.friction = t->number_or("friction", c.walls.friction, "-");
    for (auto [key, field] : {std::pair{"base_friction", &c.walls.base_friction},
                              std::pair{"backstop_friction", &c.walls.backstop_friction},
                              std::pair{"far_wall_friction", &c.walls.far_wall_friction}}) {
      *field = t->maybe_number(key, "-");
      if (*field && !(**field >= 0.0)) t->fail(key, "must be >= 0 [-]");
    }
  }
  if (auto t = root.maybe_table("generation")) {
    const int64_t tries = t->integer_or("max_failed_tries", c.generation.max_failed_tries);
    if (tries < 1 || tries > 100000000) t->fail("max_failed_tries", "must be in [1, 1e8]");
    c.generation.max_failed_tries = static_cast<int>(tries);
    const int64_t seed = t->integer_or("seed", static_cast<int64_t>(c.generation.seed));
    if (seed < 0) t->fail("seed", "must be >= 0");
    c.generation.seed = static_cast<uint64_t>(seed);
    c.generation.max_particles = t->integer_or("max_particles", c.generation.max_particles);
    c.generation.height = t->maybe_number("height", "m");
    if (c.generation.height && !(*c.generation.height > 0.0 && *c.generation.height <= c.box.height))
      t->fail("height", "must be in (0, box.height] [m]");
  }
  if (auto t = root.maybe_table("settling")) {
    c.settling.dt = t->number_or("dt", c.settling.dt, "s");
    c.settling.max_step_fraction =
        t->number_or("max_step_fraction", c.settling.max_step_fraction, "radius");
    std::vector<TableReader> stages = t->tables("stage");
    if (t->has("stage")) {
      if (stages.empty()) t->fail("stage", "give at least one [[settling.stage]]");
      c.settling.stages.clear();
      for (TableReader& s : stages) {
        SettlingStage st;
        st.delete_above = s.maybe_number("delete_above", "m");
        st.steps = s.integer("steps", "steps");
        if (st.steps < 0) s.fail("steps", "must be >= 0");
        if (st.delete_above && !(*st.delete_above > 0.0)) s.fail("delete_above", "must be > 0");
        c.settling.stages.push_back(st);
      }
    }
  }
  if (auto t = root.maybe_table("layers")) {
    c.layers.rock_colour = static_cast<int>(t->integer_or("rock_colour", c.layers.rock_colour));
    if (t->has("layer")) {
      c.layers.layers.clear();
      for (TableReader& l : t->tables("layer")) {
        MarkerLayer m;
        m.bottom = l.number("bottom", "m");
        m.top = l.number_or("top", std::numeric_limits<double>::infinity(), "m");
        m.colour = static_cast<int>(l.integer("colour"));
        if (!(m.top > m.bottom)) l.fail("top", "must be above bottom");
        c.layers.layers.push_back(m);
      }
    }
  }
  if (auto t = root.maybe_table("shortening")) {
    SandboxShortening& s = c.shortening;
    s.driver = t->choice_or("moving", "backstop", {"backstop", "base"}) == "base"
                   ? ShorteningDriver::kBase
                   : ShorteningDriver::kBackstop;
    if (t->has("damping")) {
      const std::string d = t->choice("damping", {"local", "viscous", "none"});
      s.damping = d == "local" ? DampingType::kLocal
                  : d == "viscous" ? DampingType::kViscous
                                   : DampingType::kNone;
    }
    s.damping_coefficient = t->maybe_number("damping_coefficient", "-");
    if (s.damping_coefficient && !(*s.damping_coefficient >= 0.0 && *s.damping_coefficient < 1.0))
      t->fail("damping_coefficient", "must be in [0, 1) [-]");
    s.dashpot_coefficient = t->maybe_number("dashpot_coefficient", "N s/m");
    if (s.dashpot_coefficient && !(*s.dashpot_coefficient >= 0.0 && std::isfinite(*s.dashpot_coefficient)))
      t->fail("dashpot_coefficient", "must be a finite number >= 0 [N s/m]");
    s.wall_speed = t->number_or("wall_speed", s.wall_speed, "m/s");
    s.total = t->number_or("total", s.total, "m");
    s.dt = t->number_or("dt", s.dt, "s");
    s.output_every = t->number_or("output_every", s.output_every, "m");
    s.checkpoint_every = t->number_or("checkpoint_every", s.output_every, "m");
    s.timeseries_every = t->integer_or("timeseries_every", s.timeseries_every, "steps");
    s.max_dt_ratio = t->number_or("max_dt_ratio", s.max_dt_ratio, "-");
    s.max_step_fraction = t->number_or("max_step_fraction", s.max_step_fraction, "radius");
    if (!(s.max_step_fraction > 0.0 && s.max_step_fraction <= 1.0))
      t->fail("max_step_fraction", "must be in (0, 1] [radius]");
    s.from_offset = t->vec2_or("from_offset", s.from_offset, "m");
    if (!(s.wall_speed > 0.0)) t->fail("wall_speed", "must be > 0");
    if (!(s.dt > 0.0)) t->fail("dt", "must be > 0");
    if (!(s.total >= 0.0)) t->fail("total", "must be >= 0");
    const double per_step = s.wall_speed * s.dt;
    const std::string step_text = "a whole number (>= 1) of steps of wall_speed x dt = " +
                                  std::to_string(per_step) + " m";
    if (s.total > 0.0 && !whole_steps(s.total, per_step)) t->fail("total", "is not " + step_text);
    if (!whole_steps(s.output_every, per_step)) t->fail("output_every", "is not " + step_text);
    if (!whole_steps(s.checkpoint_every, per_step)) t->fail("checkpoint_every", "is not " + step_text);
    if (s.timeseries_every < 1) t->fail("timeseries_every", "must be >= 1");
  }
  if (auto t = root.maybe_table("stratigraphy"))
    c.stratigraphy = read_stratigraphy(*t, dir, c.material_file, c.material);
  for (const bool sediment : {true, false}) {
    auto t = root.maybe_table(sediment ? "sedimentation" : "erosion");
    if (!t) continue;
    SurfaceProcess p = read_surface_process(*t, sediment);
    const double per_step = c.shortening_per_step();
    for (auto [key, v] : {std::pair{"start", p.start}, std::pair{"every", p.every}}) {
      const double n = v / per_step;
      if (std::abs(n - std::round(n)) > 1e-6 * std::max(1.0, n) || std::round(n) < 1.0)
        t->fail(key, "is not a whole number (>= 1) of steps of wall_speed x dt = " +
                         std::to_string(per_step) + " m");
    }
    if (sediment && !p.layer.empty()) {
      bool found = false;
      for (const StratigraphyLayer& l : c.stratigraphy.layers) found = found || l.name == p.layer;
      if (!found) t->fail("layer", "no [[stratigraphy.layer]] named '" + p.layer + "'");
    }
    (sediment ? c.surface.sedimentation : c.surface.erosion) = p;
  }
  if (auto t = root.maybe_table("analysis")) {
    c.analysis.column_width = t->maybe_number("column_width", "m");
    if (c.analysis.column_width && !(*c.analysis.column_width > 0.0 && std::isfinite(*c.analysis.column_width)))
      t->fail("column_width", "must be a finite length > 0 [m]");
    c.analysis.length_unit = t->choice_or("length_unit", "auto", {"auto", "km", "m"});
  }
  {
    std::optional<TableReader> t = root.maybe_table("output");
    const std::string d = t ? t->string_or("dir", "out/shortening_" + c.name)
                            : "out/shortening_" + c.name;
    c.output.dir = dir / d;
    if (t) {
      c.output.vtk = t->boolean_or("vtk", c.output.vtk);
      c.output.stress = t->boolean_or("stress", c.output.stress);
      c.output.bond_states = t->boolean_or("bond_states", c.output.bond_states);
      c.output.particles_csv = t->boolean_or("particles_csv", c.output.particles_csv);
    }
  }
  doc.check_all_read();
  c.resolved = doc.resolved();
  c.units = doc.units();
  std::string err;
  if (!c.IsValid(&err)) throw ConfigError(file.string(), "", 0, err);
  return c;
}

}  // namespace demcal::shortening
