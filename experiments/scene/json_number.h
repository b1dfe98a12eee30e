// A number for a JSON output: the value when it is finite, null otherwise (a failed fit, an
// undefined observable), so that readers see "no value" instead of a NaN JSON cannot hold.
#pragma once

#include <cmath>

#include <nlohmann/json.hpp>

namespace demcal::scene {

inline nlohmann::ordered_json json_number(double value) {
  return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr);
}

}  // namespace demcal::scene
