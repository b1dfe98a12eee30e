// The keyword options of the module's calls (demcal.biaxial, analyze, ucs, ...): each option
// a setter on the command's argument struct, so that Python and the command line fill the
// same struct and share its translation (apps/*_options.h).
#pragma once

#include <pybind11/pybind11.h>

#include <functional>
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

}  // namespace demcal::python
