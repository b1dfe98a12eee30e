// The parts of the Python module (module.cpp registers them). One file per concept:
// py_material.cpp (material files), py_scene.cpp (scenes, runs and stepping a World),
// py_biaxial.cpp (the biaxial suite), py_objective.cpp (a campaign's objective),
// py_analysis.cpp (the analyses of a shortening run's snapshots), py_shortening.cpp (the
// sandbox run), py_lab.cpp (the UCS, Brazilian and repose tests),
// py_campaign.cpp (calibration campaigns).
#pragma once
#include <pybind11/pybind11.h>

#include <string>

#include <nlohmann/json.hpp>

#include "experiments/material/dem_material.h"

namespace demcal::python {

void register_material(pybind11::module_& m);
void register_scene(pybind11::module_& m);
void register_biaxial(pybind11::module_& m);
void register_objective(pybind11::module_& m);
void register_analysis(pybind11::module_& m);
void register_shortening(pybind11::module_& m);
void register_lab(pybind11::module_& m);
void register_campaign(pybind11::module_& m);

// Shared by the parts:
/// A JSON document (a summary.json) as Python objects (json.loads of its text).
pybind11::object json_to_python(const nlohmann::ordered_json& j);
/// The material argument of a call: a demcal.Material, or the path of a material file (read
/// strictly). `name`: how the outputs name it (the file, or "<python: demcal.Material 'x'>").
material::DemMaterial material_argument(const pybind11::handle& arg, std::string* name);

}  // namespace demcal::python
