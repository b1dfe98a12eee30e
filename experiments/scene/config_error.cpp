#include "experiments/scene/config_error.h"

namespace demcal::scene {

namespace {

// "file:line: key: problem", leaving out the parts that are unknown.
std::string compose(const std::string& file, const std::string& key, int line,
                    const std::string& problem) {
  std::string m;
  if (!file.empty()) {
    m.append(file);
    if (line > 0) m.append(":").append(std::to_string(line));
    m.append(": ");
  }
  if (!key.empty()) m.append("'").append(key).append("': ");
  return m.append(problem);
}

}  // namespace

ConfigError::ConfigError(std::string file, std::string key, int line, std::string problem)
    : std::runtime_error(compose(file, key, line, problem)),
      file_(std::move(file)),
      key_(std::move(key)),
      problem_(std::move(problem)),
      line_(line) {}

}  // namespace demcal::scene
