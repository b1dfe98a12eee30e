#include "experiments/scene/resolved_scene.h"

#include <cmath>

#include "demcal_version.h"

namespace demcal::scene {

nlohmann::ordered_json resolved_scene_json(const SceneDescription& scene,
                                           const PreparedWorld& prepared) {
  using ojson = nlohmann::ordered_json;
  ojson j;
  j["demcal_version"] = DEMCAL_VERSION;
  j["scene_file"] = scene.scene_file.string();
  j["note"] = "scene: every key with the value used (defaults filled in); units: the unit of "
              "each numeric key (path without array indices); see docs/scene-format.md";
  j["scene"] = scene.resolved;
  j["units"] = scene.units;
  ojson sources = ojson::array();
  for (const ParticleSource& s : scene.sources) {
    ojson e{{"entry", s.key}, {"line", s.line}, {"first_id", s.first_id}, {"count", s.count}};
    if (!s.file.empty()) e["file"] = s.file;
    sources.push_back(e);
  }
  j["particle_sources"] = sources;
  ojson groups = ojson::array();
  std::vector<int> count(scene.setup.groups.size(), 0);
  for (const ParticleInit& p : scene.setup.particles) ++count[p.group];
  for (std::size_t g = 0; g < scene.setup.groups.size(); ++g)
    groups.push_back({{"index", g}, {"name", scene.setup.groups[g].name}, {"particles", count[g]}});
  j["groups"] = groups;
  j["derived"] = {
      {"dt_s", prepared.dt},
      {"dt_critical_s", std::isfinite(prepared.dt_critical) ? ojson(prepared.dt_critical) : ojson()},
      {"particles", scene.setup.particles.size()},
      {"bonds_created", prepared.bonds_created},
      {"output_dir", scene.output.dir.string()}};
  return j;
}

}  // namespace demcal::scene
