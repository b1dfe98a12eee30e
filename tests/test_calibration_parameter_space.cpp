// The calibration's parameter space (calibration/parameter_space.h): keys of a material file,
// bounds, linear and log maps to the unit cube, and their errors.
#include <cmath>

#include <catch2/catch.hpp>

#include "biaxial_support.h"
#include "calibration/parameter_space.h"

using demcal::calibration::material_value;
using demcal::calibration::Parameter;
using demcal::calibration::ParameterSpace;
using demcal::calibration::Scaling;
using demcal::calibration::set_material_value;
using demcal::testing::paper_material;

TEST_CASE("every listed material key reads and writes its field", "[calibration]") {
  const auto base = paper_material();
  CHECK(material_value(base, "bonds.tensile_strength") == 1.0e7);
  CHECK(material_value(base, "bonds.shear_strength") == 2.0e7);
  CHECK(material_value(base, "contact.friction") == 0.3);
  CHECK(material_value(base, "contact.shear_modulus") == 2.9e9);
  CHECK(material_value(base, "stress.thickness") == 90.0);
  for (const auto& info : demcal::calibration::material_parameter_names()) {
    auto m = base;
    const double v = material_value(m, info.name) + 1.25;
    set_material_value(m, info.name, v);
    CHECK(material_value(m, info.name) == v);
    // Only that field changed.
    for (const auto& other : demcal::calibration::material_parameter_names())
      if (std::string(other.name) != info.name)
        CHECK(material_value(m, other.name) == material_value(base, other.name));
  }
  CHECK_THROWS_WITH(material_value(base, "bonds.tensile"),
                    Catch::Contains("unknown material parameter 'bonds.tensile'") &&
                        Catch::Contains("bonds.tensile_strength"));
}

TEST_CASE("linear and log maps to the unit cube invert each other and hit the bounds exactly",
          "[calibration]") {
  ParameterSpace s;
  s.parameters = {{"bonds.tensile_strength", 1e6, 1e8, Scaling::kLog},
                  {"contact.friction", 0.1, 0.9, Scaling::kLinear}};
  std::string why;
  REQUIRE(s.IsValid(&why));
  const auto mid = s.from_unit({0.5, 0.5});
  CHECK(mid[0] == Approx(1e7).epsilon(1e-14));  // geometric middle
  CHECK(mid[1] == Approx(0.5).epsilon(1e-15));
  CHECK(s.from_unit({0.0, 0.0}) == std::vector<double>{1e6, 0.1});
  CHECK(s.from_unit({1.0, 1.0}) == std::vector<double>{1e8, 0.9});
  CHECK(s.from_unit({-3.0, 7.0}) == std::vector<double>{1e6, 0.9});  // clamped
  for (double u : {0.0, 0.1, 0.37, 0.5, 0.99, 1.0}) {
    const auto back = s.to_unit(s.from_unit({u, u}));
    CHECK(back[0] == Approx(u).margin(1e-14));
    CHECK(back[1] == Approx(u).margin(1e-14));
  }
  const auto base = paper_material();
  const auto m = s.apply(base, {2e7, 0.45});
  CHECK(m.bond.tensile_strength == 2e7);
  CHECK(m.friction == 0.45);
  CHECK(s.values_of(m) == std::vector<double>{2e7, 0.45});
  std::string valid;
  CHECK(m.IsValid(&valid));
}

TEST_CASE("invalid parameter spaces name the parameter and the problem", "[calibration]") {
  auto problem = [](std::vector<Parameter> p) {
    ParameterSpace s;
    s.parameters = std::move(p);
    std::string why;
    CHECK_FALSE(s.IsValid(&why));
    return why;
  };
  CHECK(problem({}).find("at least one") != std::string::npos);
  CHECK(problem({{"bonds.strength", 1, 2, Scaling::kLinear}}).find("'bonds.strength': not a material key") !=
        std::string::npos);
  CHECK(problem({{"contact.friction", 0.5, 0.5, Scaling::kLinear}}).find("lower must be < upper") !=
        std::string::npos);
  CHECK(problem({{"contact.friction", 0.0, 0.5, Scaling::kLog}}).find("log scaling needs lower > 0") !=
        std::string::npos);
  CHECK(problem({{"contact.friction", 0.1, INFINITY, Scaling::kLinear}}).find("finite") != std::string::npos);
  CHECK(problem({{"contact.friction", 0.1, 0.5, Scaling::kLinear}, {"contact.friction", 0.2, 0.4, Scaling::kLinear}})
            .find("listed twice") != std::string::npos);
}
