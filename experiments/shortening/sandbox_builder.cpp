#include "experiments/shortening/sandbox_builder.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include "experiments/scene/config_error.h"
#include "experiments/scene/output_files.h"
#include "experiments/scene/particle_row.h"
#include "experiments/shortening/random_fill.h"
#include "experiments/scene/wall_clock.h"

namespace demcal::shortening {

using scene::seconds_since;

namespace {

using Clock = std::chrono::steady_clock;

// A row of wall particles: touching, by the scene's [[particle_row]] rule, or `count` spread
// evenly from p1 to p2 (walls.bottom_count, side_count).
void add_row(WorldSetup& s, Vec2 p1, Vec2 p2, double r, int group, int material,
             std::optional<int64_t> count) {
  const std::vector<Vec2> centres = count ? scene::particle_row_centres_count(p1, p2, *count)
                                          : scene::particle_row_centres(p1, p2, r);
  for (const Vec2& centre : centres) {
    ParticleInit p;
    p.position = centre;
    p.radius = r;
    p.material = material;
    p.group = group;
    s.particles.push_back(p);
  }
}

bool is_rock_group(const std::string& g) { return g.empty() || g == "rock"; }

std::string fmt_m(double v) {
  char b[48];
  std::snprintf(b, sizeof(b), "%g m", v);
  return b;
}

}  // namespace

WorldSetup sandbox_world_setup(const SandboxConfig& c, const std::vector<scene::ParticleRecord>& rock,
                               const SandboxWorldOptions& o) {
  WorldSetup s;
  const bool strata = !o.strata.empty();
  if (strata && o.strata.size() != rock.size())
    throw std::invalid_argument("sandbox_world_setup: one layer index per rock particle");
  // The shortening's damping replaces the materials' own.
  auto with_damping = [&](biaxial::DemMaterial m) {
    if (o.damping) m.damping = *o.damping;
    if (o.damping_coefficient) m.damping_coefficient = *o.damping_coefficient;
    if (o.dashpot_coefficient) m.dashpot_coefficient = *o.dashpot_coefficient;
    return m;
  };
  const biaxial::DemMaterial m = with_damping(c.material);
  s.options.mass_model = m.mass_model;
  s.options.thickness = stress_thickness(c, rock);
  s.options.gravity = {0.0, -c.gravity};
  s.options.threads = o.threads;
  s.options.max_step_fraction = o.max_step_fraction;
  s.options.lost_particles = LostParticlePolicy::kRemove;
  s.options.auto_domain = false;
  const double W = c.box.width, H = c.box.height;
  const double rb = c.walls.base_radius(), rs = c.walls.side_row_radius();
  const bool moving_base = o.base_speed > 0.0;
  const double travel = moving_base ? o.base_travel : 0.0;
  // A tight domain: a particle that escapes the box (under or over a wall) is removed at once,
  // before it can fall or fly freely (a free-falling particle would end the run at the
  // step-size check and force a neighbour rebuild every step). A moving base reaches `travel`
  // beyond both side walls.
  const double margin = 2.0 * std::max(std::max(rb, rs), m.max_radius());
  s.options.domain = {{-margin - travel, -margin}, {W + margin + travel, 2.0 * H}};

  // Materials: 0 the rock (the lowest layer with a stratigraphy), 1 the walls, 2-3 walls of
  // their own friction, then the other layers.
  std::vector<biaxial::DemMaterial> layer_m;
  for (const StratigraphyLayer& l : c.stratigraphy.layers) layer_m.push_back(with_damping(l.material));
  Material rock_m = strata ? layer_m[0].contact_material(layer_m[0].friction)
                           : m.contact_material(o.rock_friction);
  rock_m.name = strata ? c.stratigraphy.layers[0].name : "rock";
  Material wall_m = m.contact_material(o.wall_friction);
  wall_m.name = "wall";
  s.materials = {rock_m, wall_m};
  // Walls with a friction of their own get their own material (the base keeps material 1).
  auto wall_material = [&](const std::optional<double>& friction, const char* name) {
    if (!friction || *friction == o.wall_friction) return 1;
    Material w = m.contact_material(*friction);
    w.name = name;
    s.materials.push_back(w);
    return static_cast<int>(s.materials.size()) - 1;
  };
  const int backstop_m = wall_material(o.backstop_friction, "backstop");
  const int far_m = wall_material(o.far_wall_friction, "far_wall");
  const int n_walls = static_cast<int>(s.materials.size()) - 1;  // wall materials 1 .. n_walls
  std::vector<int> material_of_layer;
  if (strata) {
    material_of_layer.push_back(0);
    for (std::size_t k = 1; k < layer_m.size(); ++k) {
      Material lm = layer_m[k].contact_material(layer_m[k].friction);
      lm.name = c.stratigraphy.layers[k].name;
      s.materials.push_back(lm);
      material_of_layer.push_back(static_cast<int>(s.materials.size()) - 1);
    }
    for (const LayerInterface& f : c.stratigraphy.interfaces)
      if (f.friction)
        s.pair_frictions.push_back(
            {material_of_layer[f.lower], material_of_layer[f.upper], *f.friction});
  }
  // A wall's friction is its contacts' friction: where the mixing rule (the smaller of the two)
  // would give the particle's lower friction instead, a pair friction sets the wall's.
  {
    std::vector<int> rock_materials = strata ? material_of_layer : std::vector<int>{0};
    for (int w = 1; w <= n_walls; ++w)
      for (int r : rock_materials)
        if (s.materials[r].friction < s.materials[w].friction)
          s.pair_frictions.push_back({w, r, s.materials[w].friction});
  }

  const uint8_t fixed = kFixX | kFixY | kFixSpin;
  s.groups.resize(4);
  s.groups[kRockGroup].name = "rock";
  s.groups[kBottomGroup].name = "bottom";
  s.groups[kLeftGroup].name = "left";
  s.groups[kRightGroup].name = "right";
  for (int g : {kBottomGroup, kLeftGroup, kRightGroup}) s.groups[g].fix = fixed;
  s.groups[kLeftGroup].velocity = {o.left_wall_speed, 0.0};
  const Vec2 base_velocity{-o.base_speed, 0.0};
  const Vec2 far_velocity = moving_base && o.far_wall_moves_with_base ? base_velocity : Vec2{};
  if (moving_base) s.groups[kBottomGroup].velocity = base_velocity;
  s.groups[kRightGroup].velocity = far_velocity;

  for (std::size_t i = 0; i < rock.size(); ++i) {
    const scene::ParticleRecord& r = rock[i];
    ParticleInit p;
    p.position = r.position;
    p.velocity = r.velocity;
    p.omega = r.omega;
    p.radius = r.radius;
    p.material = strata ? material_of_layer[o.strata[i]] : 0;
    p.group = kRockGroup;
    p.colour = r.colour;
    s.particles.push_back(p);
  }
  const bool particle_base = c.walls.base_wall() == WallKind::kParticles;
  const bool particle_sides = c.walls.kind == WallKind::kParticles;
  if (particle_base)
    add_row(s, {0.0, 0.0}, {W + travel, 0.0}, rb, kBottomGroup, 1, c.walls.bottom_count);
  if (particle_sides) {
    add_row(s, {0.0, rb + rs}, {0.0, H}, rs, kLeftGroup, backstop_m, c.walls.side_count);
    add_row(s, {W, rb + rs}, {W, H}, rs, kRightGroup, far_m, c.walls.side_count);
  }
  if (!particle_base) {
    // A line base extends under the pushed material (and a moving base's whole travel).
    // One-sided (the grains belong above it): a soft grain pressed through is pushed back, not
    // out below (bitwise a two-sided wall until a centre crosses; solver/line_wall.h).
    s.walls.push_back(LineWall{"bottom", {-0.5 * W - travel, 0.0}, {1.5 * W + travel, 0.0},
                               moving_base ? base_velocity : Vec2{}, 1, +1, {}});
  }
  if (!particle_sides) {
    // Line side walls stand on the base (on its row's tops, for a particle base).
    // One-sided too: the grains belong right of the left wall and left of the right wall.
    s.walls.push_back(LineWall{"left", {0.0, rb}, {0.0, H}, {o.left_wall_speed, 0.0}, backstop_m, -1, {}});
    s.walls.push_back(LineWall{"right", {W, rb}, {W, H}, far_velocity, far_m, +1, {}});
  }
  if (!o.pool_radii.empty()) {
    // The sediment: the named layer's material, else the top layer's (or the sandbox's).
    const int layer = strata ? sediment_layer(c) : -1;
    const int pool_material = layer >= 0 ? material_of_layer[layer] : 0;
    // Parked on a grid above the box (they are made inactive before the first step).
    double r_pool = 0.0;
    for (double r : o.pool_radii) r_pool = std::max(r_pool, r);
    const double spacing = 2.0 * r_pool;
    const int per_row = std::max(1, static_cast<int>(W / spacing));
    const int rows = std::max(1, static_cast<int>((0.9 * H) / spacing));
    for (std::size_t k = 0; k < o.pool_radii.size(); ++k) {
      ParticleInit p;
      const int col = static_cast<int>(k % per_row);
      const int row = static_cast<int>((k / per_row) % rows);
      p.position = {spacing * (col + 0.5), H + spacing * (row + 1.0)};
      p.radius = o.pool_radii[k];
      p.material = pool_material;
      p.group = kRockGroup;
      p.colour = c.surface.sedimentation.colour;
      s.particles.push_back(p);
    }
  }
  return s;
}

void apply_layers(const SandboxLayers& layers, std::vector<scene::ParticleRecord>& rock,
                  const SandboxStratigraphy* strata) {
  for (scene::ParticleRecord& p : rock) {
    p.colour = layers.rock_colour;
    if (strata) {
      const int k = strata->layer_at(p.position.y);
      if (k >= 0 && strata->layers[k].colour) p.colour = *strata->layers[k].colour;
    }
    for (const MarkerLayer& l : layers.layers)
      if (p.position.y >= l.bottom && p.position.y < l.top) {
        p.colour = l.colour;
        break;
      }
  }
}

double stress_thickness(const SandboxConfig& c, const std::vector<scene::ParticleRecord>& rock) {
  const biaxial::DemMaterial& m = c.material;
  if (m.thickness_rule == biaxial::ThicknessRule::kGiven) return m.thickness;
  double r2 = 0.0, r3 = 0.0, top = 0.0;
  for (const auto& p : rock) {
    r2 += p.radius * p.radius;
    r3 += p.radius * p.radius * p.radius;
    top = std::max(top, p.position.y + p.radius);
  }
  if (r2 <= 0.0 || top <= 0.0) return 0.0;
  const double phi = M_PI * r2 / (c.box.width * top);
  return 4.0 / 3.0 * (r3 / r2) * phi;
}

InitialModelResult generate_initial_model(const SandboxConfig& c, std::FILE* progress,
                                          int threads) {
  InitialModelResult out;
  const Clock::time_point t0 = Clock::now();
  const double rb = c.walls.base_radius(), rs = c.walls.side_row_radius();
  const FillRegion region{{rs, rb}, {c.box.width - rs, c.generation.height.value_or(c.box.height)}};
  const FillResult fill = random_fill(region, c.material.sizes, c.generation.max_failed_tries,
                                      c.generation.max_particles, c.generation.seed);
  if (!fill.ok()) {
    out.status = InitialModelResult::Status::kInvalidInput;
    out.message = c.file.string() + ": generation: " + fill.error;
    return out;
  }
  out.settling.generated = static_cast<int64_t>(fill.discs.size());
  out.settling.fill_tries = fill.tries;
  if (progress)
    std::fprintf(progress, "generation: %zu discs placed in %lld tries (stopped by %s)\n",
                 fill.discs.size(), static_cast<long long>(fill.tries),
                 fill.hit_max_particles ? "generation.max_particles"
                                        : "generation.max_failed_tries");
  std::vector<scene::ParticleRecord> rock;
  for (const FilledDisc& d : fill.discs) {
    scene::ParticleRecord r;
    r.position = d.position;
    r.radius = d.radius;
    rock.push_back(r);
  }
  SandboxWorldOptions wo;
  wo.threads = threads >= 0 ? threads : c.threads;
  wo.max_step_fraction = c.settling.max_step_fraction;
  World world(sandbox_world_setup(c, rock, wo));
  world.set_time_step(c.settling.dt);
  const int n_rock = static_cast<int>(rock.size());
  auto rock_active = [&] {
    int64_t n = 0;
    for (int i = 0; i < n_rock; ++i) n += world.active(i) ? 1 : 0;
    return n;
  };
  double stepping = 0.0;
  for (std::size_t k = 0; k < c.settling.stages.size(); ++k) {
    const SettlingStage& st = c.settling.stages[k];
    int64_t deleted = 0;
    if (st.delete_above) {
      std::vector<int> doomed;
      const auto& pos = world.positions();
      for (int i = 0; i < n_rock; ++i)
        if (world.active(i) && pos[i].y > *st.delete_above) doomed.push_back(i);
      deleted = world.remove_particles(doomed);
    }
    const int64_t before = rock_active();
    const Clock::time_point ts = Clock::now();
    for (int64_t s = 0; s < st.steps; ++s) {
      if (!world.step()) {
        out.status = InitialModelResult::Status::kUnstable;
        out.message = "settling stage " + std::to_string(k + 1) + " went unstable: " +
                      world.status().message;
        return out;
      }
      out.settling.particle_steps += world.num_active();
    }
    stepping += seconds_since(ts);
    out.settling.steps += st.steps;
    const int64_t after = rock_active();
    out.settling.lost += before - after;
    out.settling.stage_deleted.push_back(deleted);
    out.settling.stage_particles.push_back(after);
    if (progress)
      std::fprintf(progress, "settling stage %zu: deleted %lld above %s, %lld steps, %lld rock "
                             "particles, %.1f s\n",
                   k + 1, static_cast<long long>(deleted),
                   st.delete_above ? (fmt_m(*st.delete_above)).c_str() : "-",
                   static_cast<long long>(st.steps), static_cast<long long>(after),
                   seconds_since(ts));
  }
  out.settling.stepping_time_s = stepping;
  const auto& pos = world.positions();
  const auto& vel = world.velocities();
  double ke = 0.0;
  for (int i = 0; i < n_rock; ++i) {
    if (!world.active(i)) continue;
    scene::ParticleRecord r;
    r.position = pos[i];
    r.radius = world.radii()[i];
    out.rock.push_back(r);
    ke += 0.5 * world.masses()[i] * dot(vel[i], vel[i]);
  }
  out.settling.max_kinetic_energy_end_J = ke;
  apply_layers(c.layers, out.rock, &c.stratigraphy);
  out.settling.wall_time_s = seconds_since(t0);
  out.source = "generated: random fill seed " + std::to_string(c.generation.seed) + ", " +
               std::to_string(c.settling.stages.size()) + " settling stages";
  return out;
}

InitialModelResult read_initial_model(const SandboxConfig& c, const std::filesystem::path& file) {
  scene::ParticleFileOptions o;
  o.file = file;
  const std::string ext = file.extension().string();
  const bool csv = ext == ".csv";
  o.format = csv ? scene::ParticleFileFormat::kCsv : scene::ParticleFileFormat::kXyr;
  if (!csv) o.offset = {-c.shortening.from_offset.x, -c.shortening.from_offset.y};
  std::vector<scene::ParticleRecord> all = scene::read_particle_file(o);
  InitialModelResult out;
  for (scene::ParticleRecord& p : all) {
    if (!is_rock_group(p.group)) continue;
    // Centres strictly between the walls' centre lines (particles sit in the grooves between
    // wall particles, so their discs may reach past a wall particle's extreme point).
    if (!(p.position.x > 0.0) || !(p.position.x < c.box.width) || !(p.position.y > 0.0) ||
        !(p.position.y < c.box.height))
      throw scene::ConfigError(file.string(), "", p.line,
                               "particle at (" + std::to_string(p.position.x) + ", " +
                                   std::to_string(p.position.y) + ") m (sandbox frame" +
                                   (csv ? "" : ", after subtracting shortening.from_offset") +
                                   ") is not inside the box's walls (0 .. " +
                                   std::to_string(c.box.width) + " m, base y = 0): wrong offset or box? (or "
                                   "a wall particle: the sandbox builds its walls, give the rock only)");
    p.velocity = {};
    p.omega = 0.0;
    p.group.clear();
    out.rock.push_back(p);
  }
  if (out.rock.empty())
    throw scene::ConfigError(file.string(), "", 0, "no rock particle in the file");
  // Two centres closer than half the smaller radius (e.g. a file listed twice, or coincident
  // particles) would give forces without a direction or far beyond any settled overlap.
  {
    double r_max = 0.0;
    for (const auto& p : out.rock) r_max = std::max(r_max, p.radius);
    const double cell = 2.0 * r_max;
    std::map<std::pair<long long, long long>, std::vector<int>> grid;
    for (int i = 0; i < static_cast<int>(out.rock.size()); ++i) {
      const auto& p = out.rock[i];
      const long long cx = static_cast<long long>(std::floor(p.position.x / cell));
      const long long cy = static_cast<long long>(std::floor(p.position.y / cell));
      for (long long gx = cx - 1; gx <= cx + 1; ++gx)
        for (long long gy = cy - 1; gy <= cy + 1; ++gy) {
          auto it = grid.find({gx, gy});
          if (it == grid.end()) continue;
          for (int j : it->second) {
            const auto& q = out.rock[j];
            if (norm(q.position - p.position) < 0.5 * std::min(p.radius, q.radius))
              throw scene::ConfigError(file.string(), "", p.line,
                                       "this particle's centre is within half a radius of the "
                                       "particle on line " + std::to_string(q.line) +
                                       " (duplicated or coincident particles?)");
          }
        }
      grid[{cx, cy}].push_back(i);
    }
  }
  apply_layers(c.layers, out.rock, &c.stratigraphy);
  out.source = file.string();
  return out;
}

std::string initial_model_csv(const std::vector<scene::ParticleRecord>& rock) {
  std::string s = "x[m],y[m],r[m],colour\n";
  s.reserve(rock.size() * 64);
  for (const auto& p : rock) {
    scene::append_number(s, p.position.x);
    s += ',';
    scene::append_number(s, p.position.y);
    s += ',';
    scene::append_number(s, p.radius);
    s += ',';
    scene::append_number(s, p.colour);
    s += '\n';
  }
  return s;
}

}  // namespace demcal::shortening
