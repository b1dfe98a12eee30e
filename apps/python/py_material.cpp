// demcal.Material and its readers: the material files of docs/materials.md, read with the
// same strict parser as the command line (experiments/material/material_file.h), so a wrong
// key raises demcal.ConfigError naming the file, the key and the line.
//
//   m = demcal.read_material("data/materials/li2022.toml")
//   m = demcal.material(name="sand", contact={"shear_modulus": 2.9e9, ...}, ...)
//   m.write("out.toml"); text = m.to_toml()
//
// material(**kwargs) builds the TOML document from the keyword arguments (tables from dicts,
// arrays from lists) and parses it as a file called "<keyword arguments>": same keys, same
// units (SI; angles in degrees where the key says _deg), same checks.
#include <pybind11/pybind11.h>
#include <pybind11/stl/filesystem.h>

#include <sstream>
#include <stdexcept>
#include <string>
#include <toml++/toml.h>

#include "experiments/material/material_file.h"
#include "py_bindings.h"

namespace py = pybind11;

namespace demcal::python {

namespace {

toml::array to_toml_array(const py::handle& seq, const std::string& key);

// A Python value as a TOML node; `key` names it in errors.
void insert_value(toml::table& t, const std::string& k, const py::handle& v, const std::string& key);

toml::table to_toml_table(const py::dict& d, const std::string& prefix) {
  toml::table t;
  for (const auto& item : d) {
    const std::string k = py::str(item.first);
    insert_value(t, k, item.second, prefix.empty() ? k : prefix + "." + k);
  }
  return t;
}

void insert_value(toml::table& t, const std::string& k, const py::handle& v, const std::string& key) {
  if (py::isinstance<py::bool_>(v)) {
    t.insert(k, v.cast<bool>());
  } else if (py::isinstance<py::int_>(v)) {
    t.insert(k, v.cast<int64_t>());
  } else if (py::isinstance<py::float_>(v)) {
    t.insert(k, v.cast<double>());
  } else if (py::isinstance<py::str>(v)) {
    t.insert(k, v.cast<std::string>());
  } else if (py::isinstance<py::dict>(v)) {
    t.insert(k, to_toml_table(v.cast<py::dict>(), key));
  } else if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    t.insert(k, to_toml_array(v, key));
  } else {
    throw py::type_error("key '" + key + "': a " +
                         std::string(py::str(v.get_type().attr("__name__"))) +
                         " is not a TOML value (use bool, int, float, str, dict or list)");
  }
}

toml::array to_toml_array(const py::handle& seq, const std::string& key) {
  toml::array a;
  for (const auto& v : seq) {
    if (py::isinstance<py::dict>(v)) {
      a.push_back(to_toml_table(v.cast<py::dict>(), key));
    } else {
      toml::table one;
      insert_value(one, "v", v, key);
      a.push_back(*one.get("v"));
    }
  }
  return a;
}

std::string material_text(const material::DemMaterial& m, const std::string& header) {
  std::ostringstream out;
  material::write_material(m, out, header);
  return out.str();
}

}  // namespace

py::object json_to_python(const nlohmann::ordered_json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

material::DemMaterial material_argument(const py::handle& arg, std::string* name) {
  if (py::isinstance<material::DemMaterial>(arg)) {
    material::DemMaterial m = arg.cast<material::DemMaterial>();
    *name = "<python: demcal.Material '" + m.name + "'>";
    return m;
  }
  *name = arg.cast<std::filesystem::path>().string();
  return material::read_material_file(*name);
}

void register_material(py::module_& m) {
  py::class_<material::DemMaterial>(m, "Material",
                                    "A DEM material (docs/materials.md): contact, bonds, particle sizes.")
      .def_property_readonly("name", [](const material::DemMaterial& x) { return x.name; })
      .def("to_toml", &material_text, py::arg("header") = "",
           "The material file's text (what write() writes).")
      .def(
          "write",
          [](const material::DemMaterial& x, const std::filesystem::path& file,
             const std::string& header) { material::write_material_file(x, file, header); },
          py::arg("file"), py::arg("header") = "", "Writes the material file.")
      .def("__eq__", [](const material::DemMaterial& a, const material::DemMaterial& b) {
        return material_text(a, "") == material_text(b, "");
      })
      .def("__repr__", [](const material::DemMaterial& x) {
        return "<demcal.Material '" + x.name + "'>";
      });
  m.def("read_material", &material::read_material_file, py::arg("file"),
        "Reads a material file (TOML); raises ConfigError naming the file, key and line.");
  m.def("parse_material", &material::parse_material, py::arg("text"),
        py::arg("file_name") = "<string>", "Parses material TOML text.");
  m.def(
      "material",
      [](py::kwargs kwargs) {
        std::ostringstream text;
        text << to_toml_table(kwargs, "");
        return material::parse_material(text.str(), "<keyword arguments>");
      },
      "A material from keyword arguments, as the keys of a material file: "
      "material(name=..., contact={...}, bonds={...}, particles={...}, stress={...}).");
  m.def(
      "_to_toml",
      [](const py::dict& d) {
        std::ostringstream text;
        text << to_toml_table(d, "");
        return text.str();
      },
      py::arg("table"), "A dict (of bool, int, float, str, dict and list) as TOML text (toml++).");
}

}  // namespace demcal::python
