// The parts of the Python module (module.cpp registers them). One file per concept:
// py_material.cpp (material files), py_scene.cpp (scenes, runs and stepping a World),
// py_biaxial.cpp (the biaxial suite), py_objective.cpp (a campaign's objective),
// py_analysis.cpp (the analyses of a shortening run's snapshots), py_shortening.cpp (the
// sandbox run), py_lab.cpp (the UCS, Brazilian and repose tests),
// py_campaign.cpp (calibration campaigns).
#pragma once
#include <pybind11/pybind11.h>

namespace demcal::python {

void register_material(pybind11::module_& m);
void register_scene(pybind11::module_& m);
void register_biaxial(pybind11::module_& m);
void register_objective(pybind11::module_& m);
void register_analysis(pybind11::module_& m);
void register_shortening(pybind11::module_& m);
void register_lab(pybind11::module_& m);
void register_campaign(pybind11::module_& m);

}  // namespace demcal::python
