// Shared by the laboratory-test tests (tests/test_lab_*.cpp).
#pragma once

#include <cmath>

#include <catch2/catch.hpp>

#include "experiments/lab/lab_test.h"

namespace demcal::testing {

/// Every number of an ok result is finite, every property has a unit, and a result that is
/// not ok says why.
inline void check_lab_result_sane(const demcal::lab::LabResult& r) {
  INFO(demcal::lab::to_string(r.status) << ": " << r.message);
  for (const auto& [name, p] : r.properties) {
    INFO(name);
    if (r.ok()) CHECK(std::isfinite(p.value));
    CHECK_FALSE(p.unit.empty());
  }
  for (const auto& row : r.curve.rows)
    for (double v : row) CHECK(std::isfinite(v));
  if (!r.ok()) CHECK_FALSE(r.message.empty());
  CHECK(r.seconds >= 0.0);
}

}  // namespace demcal::testing
