// Running the figure scripts of reports/ (Debian python3-matplotlib) from a command. The
// interpreter is $DEMCAL_PYTHON, else /usr/bin/python3 (Debian's, which has matplotlib), else
// python3 on the PATH. A figure that cannot be drawn is a warning, never a failure: the
// results are already written.
#pragma once

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

namespace demcal::cli {

/// Runs `script` (relative to the source tree, e.g. "reports/biaxial/plot_biaxial.py") with
/// `args`. Returns false, with a warning on `err`, when it could not.
bool run_figure_script(const std::string& script, const std::vector<std::string>& args, std::ostream& err);

}  // namespace demcal::cli
