#include "figure_script.h"

#include <cstdlib>

namespace demcal::cli {

namespace {

std::string python_interpreter() {
  if (const char* p = std::getenv("DEMCAL_PYTHON"); p && *p) return p;
  if (std::filesystem::exists("/usr/bin/python3")) return "/usr/bin/python3";
  return "python3";
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

bool run_figure_script(const std::string& script, const std::vector<std::string>& args, std::ostream& err) {
  const std::filesystem::path path = std::filesystem::path(DEMCAL_SOURCE_DIR) / script;
  if (!std::filesystem::exists(path)) {
    err << "warning: no figures: " << path.string() << " not found\n";
    return false;
  }
  std::string cmd = shell_quote(python_interpreter()) + " " + shell_quote(path.string());
  for (const std::string& a : args) {
    cmd += ' ';
    cmd += shell_quote(a);
  }
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    err << "warning: the figures could not be drawn (" << cmd << " returned " << rc
        << "); the results are written\n";
    return false;
  }
  return true;
}

}  // namespace demcal::cli
