// The extension module demcal._core; the package demcal (demcal/__init__.py) re-exports it.
// Errors: scene::ConfigError (input found wrong) becomes demcal.ConfigError, a ValueError whose
// attributes file, key, line and problem are those of the C++ error (the message names them
// too); std::invalid_argument becomes ValueError, other std::exceptions RuntimeError.
#include <pybind11/pybind11.h>

#include "demcal_version.h"
#include "experiments/scene/config_error.h"
#include "py_bindings.h"

namespace py = pybind11;

PYBIND11_MODULE(_core, m) {
  m.doc() = "demcal: 2D DEM calibration toolkit (C++ core); see docs/python.md";
  m.attr("__version__") = DEMCAL_VERSION;
  static py::exception<demcal::scene::ConfigError> config_error(m, "ConfigError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const demcal::scene::ConfigError& e) {
      py::object err = py::reinterpret_borrow<py::object>(config_error)(e.what());
      err.attr("file") = e.file();
      err.attr("key") = e.key();
      err.attr("line") = e.line();
      err.attr("problem") = e.problem();
      PyErr_SetObject(config_error.ptr(), err.ptr());
    }
  });
  demcal::python::register_material(m);
  demcal::python::register_scene(m);
  demcal::python::register_biaxial(m);
  demcal::python::register_objective(m);
  demcal::python::register_analysis(m);
  demcal::python::register_shortening(m);
  demcal::python::register_lab(m);
  demcal::python::register_campaign(m);
}
