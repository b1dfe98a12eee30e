// ConfigError: the one exception type for invalid input (scene files, particle files, command
// line values). It carries the file, the key (dotted path such as `material[1].density`, or a
// column of a particle file) and the line, so that every message can point at the cause.
//
// Library code throws ConfigError before any step runs; the command line turns it into exit
// code 2 (see docs/scene-format.md). A run that fails while stepping is not an input error: it
// is reported by RunSummary instead.
#pragma once

#include <stdexcept>
#include <string>

namespace demcal::scene {

class ConfigError : public std::runtime_error {
 public:
  /// file: the file at fault (may be empty); key: dotted key path or column (may be empty);
  /// line: 1-based line in file, 0 when unknown; problem: what is wrong and what to do.
  ConfigError(std::string file, std::string key, int line, std::string problem);

  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }
  int line() const { return line_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_, key_, problem_;
  int line_ = 0;
};

}  // namespace demcal::scene
