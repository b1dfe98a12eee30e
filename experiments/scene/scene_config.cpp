// Implementation of load_scene(): one function per section of the scene format, in the order
// of docs/scene-format.md. Every key is read through TableReader, so an unknown key, a wrong
// type or a non-finite number is reported with its file and line.
#include "experiments/scene/scene_config.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include "experiments/scene/config_error.h"
#include "experiments/scene/contact_keys.h"
#include "experiments/scene/particle_file.h"
#include "experiments/scene/particle_row.h"
#include "experiments/scene/toml_reader.h"

namespace demcal::scene {

namespace {

using ojson = nlohmann::ordered_json;

std::filesystem::path resolve_path(const std::filesystem::path& scene_dir, const std::string& p) {
  std::filesystem::path q(p);
  if (q.is_relative()) q = scene_dir / q;
  return q.lexically_normal();
}

std::string quoted_list(const std::map<std::string, int>& names) {
  std::string s;
  for (const auto& [name, index] : names) s += (s.empty() ? "\"" : ", \"") + name + "\"";
  return s.empty() ? "none" : s;
}

DampingType damping_from(const std::string& s) {
  if (s == "local") return DampingType::kLocal;
  if (s == "viscous") return DampingType::kViscous;
  return DampingType::kNone;
}

Box read_box(TableReader t) {
  Box b{t.vec2("lo", "m"), t.vec2("hi", "m")};
  if (!(b.hi.x > b.lo.x && b.hi.y > b.lo.y)) t.fail("hi", "hi must be greater than lo in x and y");
  return b;
}

// Group and wall names label CSV columns and cells: no separators, quotes or spaces.
bool is_plain_name(const std::string& name) {
  if (name.empty()) return false;
  for (unsigned char c : name)
    if (std::isspace(c) || std::iscntrl(c) || c == ',' || c == '"' || c == '\'') return false;
  return true;
}
const char* kPlainName = "must be a non-empty name without spaces, commas or quotes (it labels "
                         "CSV columns and cells)";

int to_int(TableReader& t, std::string_view key, int64_t v) {
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    t.fail(key, "is out of the range of a 32-bit integer");
  return static_cast<int>(v);
}

// Moves the particles that match every selector of a [[group]] entry into that group.
struct GroupSelector {
  TableReader table;
  int group = 0;
  std::vector<int64_t> ids;
  std::optional<Box> region;
  std::vector<int64_t> colours;
  bool any() const { return !ids.empty() || region || !colours.empty(); }
};

class SceneReader {
 public:
  SceneReader(TomlDocument doc, const std::filesystem::path& scene_file) : doc_(std::move(doc)) {
    d_.scene_file = scene_file;
    dir_ = scene_file.parent_path();
  }

  SceneDescription read() {
    TableReader root = doc_.root();
    TableReader sim = root.table("simulation");
    read_simulation(sim);
    read_stop(root, sim);
    read_materials(root);
    read_groups(root);
    read_particles(root);
    read_walls(root);
    read_bonds(root);
    read_output(root);
    // Stray keys first: a misspelt key is a likelier cause of the errors below than the rest.
    doc_.check_all_read();
    apply_selectors();
    check_groups();
    check_stop_group();
    check_domain(root);
    std::string err;
    if (!d_.setup.options.IsValid(&err)) sim.fail_table(err);
    d_.resolved = doc_.resolved();
    d_.units = doc_.units();
    return std::move(d_);
  }

 private:
  // --- [simulation] ---------------------------------------------------------------------------
  void read_simulation(TableReader s) {
    WorldOptions& o = d_.setup.options;
    const std::string mass_model = s.choice("mass_model", {"sphere", "disc", "areal"});
    o.mass_model = mass_model == "sphere" ? MassModel::kSphere
                   : mass_model == "disc" ? MassModel::kDisc
                                          : MassModel::kAreal;
    if (o.mass_model == MassModel::kDisc && !s.has("thickness"))
      s.fail("thickness", "missing required key: the disc mass model needs the out-of-plane "
                          "thickness [m]");
    o.thickness = s.number_or("thickness", 0.0, "m");
    if (o.mass_model == MassModel::kDisc && !(o.thickness > 0.0))
      s.fail("thickness", "must be > 0 [m] for the disc mass model");
    if (o.thickness < 0.0) s.fail("thickness", "must be >= 0 [m]");

    TimeStepControl& ts = d_.time_step;
    const bool has_dt = s.has("dt"), has_safety = s.has("dt_safety");
    if (has_dt && has_safety)
      s.fail("dt_safety", "give either dt [s] or dt_safety [-], not both");
    if (!has_dt && !has_safety)
      s.fail("dt", "missing required key: give dt [s] or dt_safety [-] (a fraction of the "
                   "critical time step)");
    if (has_dt) {
      ts.dt = s.number("dt", "s");
      if (!(ts.dt > 0.0)) s.fail("dt", "must be > 0 [s]");
      ts.location = {s.key_path("dt"), s.line_of("dt")};
    } else {
      ts.dt_safety = s.number("dt_safety", "-");
      if (!(ts.dt_safety > 0.0)) s.fail("dt_safety", "must be > 0");
      ts.location = {s.key_path("dt_safety"), s.line_of("dt_safety")};
    }
    ts.max_dt_ratio = s.number_or("max_dt_ratio", 2.0, "-");
    if (!(ts.max_dt_ratio > 0.0)) s.fail("max_dt_ratio", "must be > 0");

    if (auto steps = s.maybe_integer("steps")) {
      if (*steps < 0) s.fail("steps", "must be >= 0");
      d_.stop.steps = *steps;
    }
    if (auto end_time = s.maybe_number("end_time", "s")) {
      if (!(*end_time > 0.0)) s.fail("end_time", "must be > 0 [s]");
      d_.stop.end_time = *end_time;
    }

    o.gravity = s.vec2_or("gravity", Vec2{}, "m/s^2");
    o.rotation = s.boolean_or("rotation", true);
    o.skin = s.number_or("skin", 0.0, "m");
    if (o.skin < 0.0) s.fail("skin", "must be >= 0 [m] (0 = automatic)");
    o.threads = to_int(s, "threads", s.integer_or("threads", 0));
    if (o.threads < 0) s.fail("threads", "must be >= 0 (0 = the OpenMP default)");
    o.vector_pairs = s.boolean_or("vector_pairs", true);

    if (s.has("domain") && s.has("domain_margin"))
      s.fail("domain_margin", "give either domain or domain_margin, not both");
    if (auto dom = s.maybe_table("domain")) {
      o.auto_domain = false;
      o.domain = read_box(*dom);
      domain_line_ = s.line_of("domain");
    } else {
      o.auto_domain = true;
      o.domain_margin = s.number_or("domain_margin", 0.5, "-");
      if (o.domain_margin < 0.0) s.fail("domain_margin", "must be >= 0");
    }
    o.lost_particles = s.choice_or("lost_particles", "stop", {"stop", "remove"}) == "stop"
                           ? LostParticlePolicy::kStop
                           : LostParticlePolicy::kRemove;
    o.max_step_fraction = s.number_or("max_step_fraction", 0.25, "radius");
    if (!(o.max_step_fraction > 0.0)) s.fail("max_step_fraction", "must be > 0 [radius]");
    o.energy_growth_factor = s.number_or("energy_growth_factor", 1e4, "-");
    if (!(o.energy_growth_factor > 1.0)) s.fail("energy_growth_factor", "must be > 1");
    o.check_every = to_int(s, "check_every", s.integer_or("check_every", 100));
    if (o.check_every < 1) s.fail("check_every", "must be >= 1 [steps]");
  }

  // --- [stop] ---------------------------------------------------------------------------------
  void read_stop(TableReader root, TableReader sim) {
    if (auto st = root.maybe_table("stop")) {
      d_.stop.group = st->string("group");
      d_.stop.displacement = st->number("displacement", "m");
      if (!(d_.stop.displacement > 0.0)) st->fail("displacement", "must be > 0 [m]");
      stop_table_ = st;
    }
    if (!d_.stop.any())
      sim.fail("steps", "no stop condition: give simulation.steps, simulation.end_time [s] "
                        "or a [stop] table");
  }

  // --- [[material]] ---------------------------------------------------------------------------
  void read_materials(TableReader root) {
    std::vector<TableReader> tables = root.tables("material");
    if (tables.empty()) root.fail("material", "missing: define at least one [[material]]");
    const bool areal = d_.setup.options.mass_model == MassModel::kAreal;
    for (TableReader& t : tables) {
      Material m;
      m.name = t.string("name");
      if (!is_plain_name(m.name)) t.fail("name", kPlainName);  // the default group name
      if (material_index_.count(m.name))
        t.fail("name", "material \"" + m.name + "\" is defined twice");
      const std::string law = t.choice("contact", {"hertz_mindlin", "linear"});
      if (law == "hertz_mindlin") {
        m.contact = ContactLaw::kHertzMindlin;
        m.shear_modulus = t.number("shear_modulus", "Pa");
        m.poisson_ratio = t.number("poisson_ratio", "-");
      } else {
        m.contact = ContactLaw::kLinear;
        const bool given = t.has("normal_stiffness") || t.has("shear_stiffness");
        const bool scale_free = t.has("effective_modulus") || t.has("stiffness_ratio");
        const char* forms = "give normal_stiffness and shear_stiffness [N/m], or "
                            "effective_modulus [Pa] and stiffness_ratio [-]";
        if (given && scale_free)
          t.fail(t.has("effective_modulus") ? "effective_modulus" : "stiffness_ratio",
                 std::string("either, not both: ") + forms);
        if (given || !scale_free) {
          if (!given)
            t.fail("normal_stiffness",
                   std::string("missing required key: the linear contact needs its springs: ") + forms);
          m.linear_stiffness = LinearStiffness::kGiven;
          m.normal_stiffness = t.number("normal_stiffness", "N/m");
          m.shear_stiffness = t.number("shear_stiffness", "N/m");
        } else {
          m.linear_stiffness = LinearStiffness::kScaleFree;
          m.effective_modulus = t.number("effective_modulus", "Pa");
          if (!(m.effective_modulus > 0.0)) t.fail("effective_modulus", "must be > 0 [Pa]");
          m.stiffness_ratio = t.number("stiffness_ratio", "-");
          if (!(m.stiffness_ratio > 0.0)) t.fail("stiffness_ratio", "must be > 0 [-]");
        }
      }
      m.density = t.number("density", areal ? "kg/m^2" : "kg/m^3");
      m.friction = t.number("friction", "-");
      m.damping = damping_from(t.choice_or("damping", "none", {"none", "local", "viscous"}));
      if (m.damping != DampingType::kNone)
        m.damping_coefficient = t.number("damping_coefficient", "-");
      read_dashpot_rolling_rotation(t, m);
      std::string err;
      if (!m.IsValid(&err)) t.fail_table("material \"" + m.name + "\": " + err);
      const auto& materials = d_.setup.materials;
      if (!materials.empty() && m.contact != materials.front().contact)
        t.fail("contact", "all materials of a scene must use the same contact law (\"" +
                              m.name + "\" differs from \"" + materials.front().name + "\")");
      if (!materials.empty() && m.contact == ContactLaw::kLinear &&
          m.linear_stiffness != materials.front().linear_stiffness)
        t.fail(m.linear_stiffness == LinearStiffness::kGiven ? "normal_stiffness" : "effective_modulus",
               "all linear materials of a scene give their springs the same way (k_n, k_s or "
               "the scale-free E*, kappa): \"" + m.name + "\" differs from \"" +
                   materials.front().name + "\"");
      material_index_[m.name] = static_cast<int>(materials.size());
      d_.setup.materials.push_back(m);
    }
  }

  int material_of(TableReader& t) {
    const std::string name = t.string("material");
    const auto it = material_index_.find(name);
    if (it == material_index_.end())
      t.fail("material", "unknown material \"" + name + "\" (defined: " +
                             quoted_list(material_index_) + ")");
    return it->second;
  }

  // --- [[group]] (declared groups; their selectors run after all particles are read) ----------
  void read_groups(TableReader root) {
    for (TableReader& t : root.tables("group")) {
      Group g;
      g.name = t.string("name");
      if (!is_plain_name(g.name)) t.fail("name", kPlainName);
      if (group_index_.count(g.name)) t.fail("name", "group \"" + g.name + "\" is declared twice");
      for (const std::string& f : t.strings_or("fix", {})) {
        const uint8_t flag = f == "x" ? kFixX : f == "y" ? kFixY : f == "spin" ? kFixSpin : 0;
        if (!flag) t.fail("fix", "\"" + f + "\" is not one of \"x\", \"y\", \"spin\"");
        if (g.fix & flag) t.fail("fix", "\"" + f + "\" is listed twice");
        g.fix |= flag;
      }
      g.velocity = t.vec2_or("velocity", Vec2{}, "m/s");
      g.spin = t.number_or("spin", 0.0, "rad/s");
      if (t.has("damping")) {
        g.damping_override = true;
        g.damping = damping_from(t.choice("damping", {"none", "local", "viscous"}));
        if (g.damping != DampingType::kNone) {
          g.damping_coefficient = t.number("damping_coefficient", "-");
          if (!(g.damping_coefficient >= 0.0 && g.damping_coefficient < 1.0))
            t.fail("damping_coefficient", "must be in [0, 1)");
        }
      }
      GroupSelector sel{t, static_cast<int>(d_.setup.groups.size()), {}, std::nullopt, {}};
      if (t.has("ids")) {
        sel.ids = t.integers_or("ids", {});
        if (sel.ids.empty()) t.fail("ids", "must list at least one particle id");
      }
      if (auto region = t.maybe_table("region")) sel.region = read_box(*region);
      if (t.has("colours")) {
        sel.colours = t.integers_or("colours", {});
        if (sel.colours.empty()) t.fail("colours", "must list at least one colour");
      }
      if (sel.any()) selectors_.push_back(sel);
      group_index_[g.name] = static_cast<int>(d_.setup.groups.size());
      declared_groups_.push_back(t);
      d_.setup.groups.push_back(g);
    }
  }

  // A group named by particles: a declared one, or a new free group.
  int group_named(const std::string& name) {
    const auto it = group_index_.find(name);
    if (it != group_index_.end()) return it->second;
    const int g = static_cast<int>(d_.setup.groups.size());
    group_index_[name] = g;
    Group free_group;
    free_group.name = name;
    d_.setup.groups.push_back(free_group);
    return g;
  }

  // The group key of a [[particle]] or [[particle_row]] entry (default: the material's name).
  int group_of(TableReader& t, int material) {
    const std::string name = t.string_or("group", d_.setup.materials[material].name);
    if (!is_plain_name(name)) t.fail("group", kPlainName);
    return group_named(name);
  }

  // --- particles ------------------------------------------------------------------------------
  void read_particles(TableReader root) {
    struct Entry {
      TableReader table;
      int kind;  // 0 = [[particles]], 1 = [[particle]], 2 = [[particle_row]]
    };
    std::vector<Entry> entries;
    for (TableReader& t : root.tables("particles")) entries.push_back({t, 0});
    for (TableReader& t : root.tables("particle")) entries.push_back({t, 1});
    for (TableReader& t : root.tables("particle_row")) entries.push_back({t, 2});
    // True file order (toml++ keeps each array's order but not the order across arrays).
    std::stable_sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
      return a.table.line() != b.table.line() ? a.table.line() < b.table.line()
                                              : a.table.column() < b.table.column();
    });
    for (Entry& e : entries) {
      const int first = static_cast<int>(d_.setup.particles.size());
      ParticleSource src{e.table.path(), e.table.line(), first, 0, ""};
      if (e.kind == 0) src.file = read_particle_file_entry(e.table);
      else if (e.kind == 1) read_particle_entry(e.table);
      else read_particle_row(e.table);
      src.count = static_cast<int>(d_.setup.particles.size()) - first;
      d_.sources.push_back(src);
    }
    if (d_.setup.particles.empty())
      root.fail_table("the scene has no particles: add [[particles]] (a file), [[particle]] or "
                      "[[particle_row]] entries");
  }

  std::string read_particle_file_entry(TableReader t) {
    ParticleFileOptions o;
    const std::string file = t.string("file");
    o.file = resolve_path(dir_, file);
    std::string format;
    if (t.has("format")) {
      format = t.choice("format", {"csv", "xyr", "columns"});
    } else if (o.file.extension() == ".csv") {
      format = "csv";
      t.record("format", format);
    } else {
      t.fail("format", "missing: the format of \"" + file + "\" cannot be told from its "
                       "extension; set format = \"csv\", \"xyr\" or \"columns\"");
    }
    o.format = format == "csv"   ? ParticleFileFormat::kCsv
               : format == "xyr" ? ParticleFileFormat::kXyr
                                 : ParticleFileFormat::kColumns;
    if (o.format == ParticleFileFormat::kColumns) {
      if (!t.has("columns"))
        t.fail("columns", "missing required key: the \"columns\" format needs columns = [...]");
      o.columns = t.strings_or("columns", {});
    }
    o.scale = t.number_or("scale", 1.0, "m per file unit");
    if (!(o.scale > 0.0)) t.fail("scale", "must be > 0");
    o.offset = t.vec2_or("offset", Vec2{}, "m");
    o.default_colour = to_int(t, "colour", t.integer_or("colour", 0));
    std::string err;
    if (!o.IsValid(&err)) t.fail("columns", err);
    const int material = material_of(t);
    const std::string group = t.string_or("group", d_.setup.materials[material].name);
    if (!std::filesystem::is_regular_file(o.file))
      t.fail("file", "cannot open the particle file \"" + o.file.string() +
                         "\" (a relative path resolves against the scene file's folder)");
    if (!is_plain_name(group)) t.fail("group", kPlainName);
    const int default_group = group_named(group);
    for (const ParticleRecord& r : read_particle_file(o)) {
      if (!r.group.empty() && !is_plain_name(r.group))
        throw ConfigError(o.file.string(), "group", r.line, kPlainName);
      ParticleInit p;
      p.position = r.position;
      p.velocity = r.velocity;
      p.omega = r.omega;
      p.radius = r.radius;
      p.material = material;
      p.colour = r.colour;
      p.group = r.group.empty() ? default_group : group_named(r.group);
      d_.setup.particles.push_back(p);
    }
    return o.file.string();
  }

  void read_particle_entry(TableReader t) {
    ParticleInit p;
    p.position = Vec2{t.number("x", "m"), t.number("y", "m")};
    p.radius = t.number("r", "m");
    if (!(p.radius > 0.0)) t.fail("r", "the radius must be > 0 [m]");
    p.velocity = Vec2{t.number_or("vx", 0.0, "m/s"), t.number_or("vy", 0.0, "m/s")};
    p.omega = t.number_or("omega", 0.0, "rad/s");
    p.material = material_of(t);
    p.group = group_of(t, p.material);
    p.colour = to_int(t, "colour", t.integer_or("colour", 0));
    d_.setup.particles.push_back(p);
  }

  void read_particle_row(TableReader t) {
    const Vec2 p1 = t.vec2("p1", "m"), p2 = t.vec2("p2", "m");
    const double r = t.number("r", "m");
    if (!(r > 0.0)) t.fail("r", "the radius must be > 0 [m]");
    const int material = material_of(t);
    const int group = group_of(t, material);
    const int colour = to_int(t, "colour", t.integer_or("colour", 0));
    if (particle_row_count(p1, p2, r) > 100000001)
      t.fail("r", "the row would hold more than 1e8 particles");
    for (const Vec2& centre : particle_row_centres(p1, p2, r)) {
      ParticleInit p;
      p.position = centre;
      p.radius = r;
      p.material = material;
      p.group = group;
      p.colour = colour;
      d_.setup.particles.push_back(p);
    }
  }

  void apply_selectors() {
    auto& ps = d_.setup.particles;
    for (GroupSelector& s : selectors_) {
      std::vector<char> in_ids;
      if (!s.ids.empty()) {
        in_ids.assign(ps.size(), 0);
        for (int64_t id : s.ids) {
          if (id < 0 || id >= static_cast<int64_t>(ps.size()))
            s.table.fail("ids", "particle id " + std::to_string(id) + " does not exist (ids are 0 .. " +
                                    std::to_string(ps.size() - 1) + ")");
          in_ids[id] = 1;
        }
      }
      const std::set<int64_t> colours(s.colours.begin(), s.colours.end());
      int moved = 0;
      for (std::size_t i = 0; i < ps.size(); ++i) {
        if (!in_ids.empty() && !in_ids[i]) continue;
        if (s.region && !s.region->contains(ps[i].position)) continue;
        if (!colours.empty() && !colours.count(ps[i].colour)) continue;
        ps[i].group = s.group;
        ++moved;
      }
      if (moved == 0)
        s.table.fail_table("the selectors (ids, region, colours) of group \"" +
                           d_.setup.groups[s.group].name + "\" select no particle");
    }
  }

  void check_groups() {
    std::vector<int> count(d_.setup.groups.size(), 0);
    for (const ParticleInit& p : d_.setup.particles) ++count[p.group];
    for (std::size_t g = 0; g < declared_groups_.size(); ++g)
      if (count[g] == 0)
        declared_groups_[g].fail_table("group \"" + d_.setup.groups[g].name +
                                       "\" has no particle: no particle entry names it and it "
                                       "has no selector (ids, region, colours) that selects one");
  }

  // --- [[wall]] -------------------------------------------------------------------------------
  void read_walls(TableReader root) {
    std::set<std::string> names;
    int k = 0;
    for (TableReader& t : root.tables("wall")) {
      LineWall w;
      w.name = t.string_or("name", "wall" + std::to_string(k++));
      if (!is_plain_name(w.name)) t.fail("name", kPlainName);
      if (!names.insert(w.name).second) t.fail("name", "wall \"" + w.name + "\" is defined twice");
      if (group_index_.count(w.name))
        t.fail("name", "\"" + w.name + "\" is also a group name; wall and group names label the "
                       "force columns of timeseries.csv and must differ");
      w.p1 = t.vec2("p1", "m");
      w.p2 = t.vec2("p2", "m");
      if (w.p1 == w.p2) t.fail("p2", "the wall has zero length (p1 == p2)");
      w.material = material_of(t);
      w.velocity = t.vec2_or("velocity", Vec2{}, "m/s");
      d_.setup.walls.push_back(w);
    }
  }

  // --- [bonds] --------------------------------------------------------------------------------
  void read_bonds(TableReader root) {
    auto b = root.maybe_table("bonds");
    if (!b) return;
    BondRule rule;
    if (!b->has("groups"))
      b->fail("groups", "missing required key: list the groups whose particles may bond");
    const std::vector<std::string> groups = b->strings_or("groups", {});
    if (groups.empty()) b->fail("groups", "must list at least one group");
    for (const std::string& g : groups) {
      const auto it = group_index_.find(g);
      if (it == group_index_.end())
        b->fail("groups", "unknown group \"" + g + "\" (groups: " + quoted_list(group_index_) + ")");
      rule.groups.push_back(it->second);
    }
    rule.gap_tolerance = b->number_or("gap_tolerance", 0.0, "m");
    if (rule.gap_tolerance < 0.0) b->fail("gap_tolerance", "must be >= 0 [m]");
    BondParameters& p = rule.parameters;
    const bool parallel = b->choice_or("model", "contact", {"contact", "parallel"}) == "parallel";
    auto reject = [&](std::initializer_list<const char*> keys, const std::string& why) {
      for (const char* key : keys)
        if (b->has(key)) b->fail(key, why);
    };
    if (!parallel) {
      reject({"radius_multiplier", "normal_stiffness", "shear_stiffness", "cohesion",
              "friction_angle_deg", "thickness"},
             "is a key of the parallel bond (model = \"parallel\"), not of the contact bond");
      p.youngs_modulus = b->number("youngs_modulus", "Pa");
      p.shear_modulus = b->number("shear_modulus", "Pa");
      p.tensile_strength = b->number("tensile_strength", "Pa");
      p.shear_strength = b->number("shear_strength", "Pa");
      p.length = b->choice_or("length", "sum_of_radii", {"sum_of_radii", "bonding_distance"}) ==
                         "sum_of_radii"
                     ? BondLength::kSumOfRadii
                     : BondLength::kBondingDistance;
      p.shear_criterion = b->choice_or("shear_criterion", "strength", {"strength", "coulomb"}) ==
                                  "strength"
                              ? BondShearCriterion::kStrength
                              : BondShearCriterion::kCoulomb;
      p.compressive_strength = b->number_or("compressive_strength", 0.0, "Pa");
      if (!(p.compressive_strength >= 0.0))
        b->fail("compressive_strength", "must be >= 0 [Pa] (0: never crushed)");
    } else {
      reject({"youngs_modulus", "shear_modulus", "shear_strength", "length", "shear_criterion",
              "compressive_strength"},
             "is a key of the contact bond, not of the parallel bond (model = \"parallel\")");
      p.model = BondModel::kParallel;
      p.radius_multiplier = b->number_or("radius_multiplier", 1.0, "-");
      if (!(p.radius_multiplier > 0.0)) b->fail("radius_multiplier", "must be > 0 [-]");
      p.normal_stiffness_area = b->number("normal_stiffness", "Pa/m");
      if (!(p.normal_stiffness_area > 0.0)) b->fail("normal_stiffness", "must be > 0 [Pa/m]");
      p.shear_stiffness_area = b->number("shear_stiffness", "Pa/m");
      if (!(p.shear_stiffness_area > 0.0)) b->fail("shear_stiffness", "must be > 0 [Pa/m]");
      p.tensile_strength = b->number("tensile_strength", "Pa");
      if (!(p.tensile_strength >= 0.0)) b->fail("tensile_strength", "must be >= 0 [Pa]");
      p.cohesion = b->number("cohesion", "Pa");
      if (!(p.cohesion >= 0.0)) b->fail("cohesion", "must be >= 0 [Pa]");
      const double angle_deg = b->number_or("friction_angle_deg", 0.0, "deg");
      if (!(angle_deg >= 0.0 && angle_deg < 90.0))
        b->fail("friction_angle_deg", "must be in [0, 90) [deg]");
      p.friction_angle = radians_from_degrees(angle_deg);
      // The cement is as thick as the slice: simulation.thickness when it is given (> 0).
      const double slice = d_.setup.options.thickness;
      p.thickness = b->number_or("thickness", slice > 0.0 ? slice : 1.0, "m");
      if (!(p.thickness > 0.0)) b->fail("thickness", "must be > 0 [m]");
    }
    if (auto region = b->maybe_table("region")) {
      rule.use_region = true;
      rule.region = read_box(*region);
    }
    std::string err;
    if (!p.IsValid(&err)) b->fail_table(err);
    d_.bonds = rule;
    d_.bonds_location = {"bonds", b->line()};
  }

  // --- [output] -------------------------------------------------------------------------------
  void read_output(TableReader root) {
    OutputControl& out = d_.output;
    const std::string default_dir = "out/" + d_.scene_file.stem().string();
    auto t = root.maybe_table("output");
    if (!t) {
      out.dir = resolve_path(dir_, default_dir);
      out.snapshot_every = out.every;
      root.record("output", ojson{{"dir", default_dir},
                                  {"every", out.every},
                                  {"snapshot_every", out.snapshot_every},
                                  {"vtk", out.vtk},
                                  {"checkpoint_every", out.checkpoint_every}});
    } else {
      out.dir = resolve_path(dir_, t->string_or("dir", default_dir));
      out.every = t->integer_or("every", 100, "steps");
      if (out.every < 1) t->fail("every", "must be >= 1 [steps]");
      out.snapshot_every = t->integer_or("snapshot_every", out.every, "steps");
      if (out.snapshot_every < 0) t->fail("snapshot_every", "must be >= 0 (0 = first and last only)");
      out.vtk = t->boolean_or("vtk", true);
      out.checkpoint_every = t->integer_or("checkpoint_every", 0, "steps");
      if (out.checkpoint_every < 0)
        t->fail("checkpoint_every", "must be >= 0 (0 = only at the end)");
    }
  }

  void check_stop_group() {
    if (stop_table_ && !group_index_.count(d_.stop.group))
      stop_table_->fail("group", "unknown group \"" + d_.stop.group + "\" (groups: " +
                                     quoted_list(group_index_) + ")");
  }

  // --- checks that need everything --------------------------------------------------------------
  void check_domain(TableReader root) {
    const WorldOptions& o = d_.setup.options;
    if (o.auto_domain) return;
    for (std::size_t i = 0; i < d_.setup.particles.size(); ++i)
      if (!o.domain.contains(d_.setup.particles[i].position))
        throw ConfigError(root.file(), "simulation.domain", domain_line_,
                          "particle " + std::to_string(i) + " (from " + source_of(i) +
                              ") lies outside the domain");
  }

  std::string source_of(std::size_t id) const {
    for (const ParticleSource& s : d_.sources)
      if (id >= static_cast<std::size_t>(s.first_id) &&
          id < static_cast<std::size_t>(s.first_id + s.count))
        return s.key + ", line " + std::to_string(s.line);
    return "?";
  }

  TomlDocument doc_;
  SceneDescription d_;
  std::filesystem::path dir_;
  std::map<std::string, int> material_index_;
  std::map<std::string, int> group_index_;
  std::vector<TableReader> declared_groups_;
  std::vector<GroupSelector> selectors_;
  std::optional<TableReader> stop_table_;
  int domain_line_ = 0;
};

}  // namespace

SceneDescription parse_scene(std::string_view toml_text, const std::filesystem::path& scene_file) {
  return SceneReader(TomlDocument::parse_string(toml_text, scene_file.string()), scene_file).read();
}

SceneDescription load_scene(const std::filesystem::path& scene_file) {
  return SceneReader(TomlDocument::parse_file(scene_file), scene_file).read();
}

}  // namespace demcal::scene
