// The keyword options of the module's calls (demcal.biaxial, analyze, ucs, ...): each option
// a setter on the command's argument struct, so that Python and the command line fill the
// same struct and share its translation (apps/*_options.h).
#pragma once

#include <pybind11/pybind11.h>

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <string>

namespace demcal::python {

template <typename Arguments>
using Setters = std::map<std::string, std::function<void(Arguments&, const pybind11::handle&)>>;

/// Applies every keyword argument through its setter; an unknown one is a TypeError naming it
/// (`what`: the call, e.g. "biaxial").
template <typename Arguments>
void apply_kwargs(const std::string& what, const Setters<Arguments>& setters, Arguments& a,
                  const pybind11::kwargs& kwargs) {
  for (const auto& item : kwargs) {
    const std::string key = pybind11::str(item.first);
    const auto it = setters.find(key);
    if (it == setters.end())
      throw pybind11::type_error(what + ": unknown option '" + key + "' (docs/python.md lists them)");
    it->second(a, item.second);
  }
}

/// The command line's checks of an option (CLI::PositiveNumber, NonNegativeNumber, Range):
/// a ValueError naming `what` and `key` for v outside [lo, hi] ((lo, hi] when lo_open). NaN
/// is "not given" and passes.
inline void check_range(const std::string& what, const char* key, double v, double lo, double hi, bool lo_open) {
  if (std::isnan(v)) return;
  if ((lo_open ? v > lo : v >= lo) && v <= hi) return;
  std::string range = (lo_open ? "> " : ">= ") + std::to_string(lo);
  if (std::isfinite(hi)) range = "in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  throw pybind11::value_error(what + ": " + key + " = " + std::to_string(v) + ": must be " + range);
}
inline void check_positive(const std::string& what, const char* key, double v) {
  check_range(what, key, v, 0.0, std::numeric_limits<double>::infinity(), true);
}
inline void check_non_negative(const std::string& what, const char* key, double v) {
  check_range(what, key, v, 0.0, std::numeric_limits<double>::infinity(), false);
}

}  // namespace demcal::python
