// Where tests find the shared reference data (../shared next to the project root).
// Tests that need it call shared_data_dir(), which fails the test with a clear message when
// the folder is missing instead of skipping silently.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

#include <catch2/catch.hpp>

#include "demcal_version.h"

namespace demcal::testing {

/// ../shared/data/li2022 (or $DEMCAL_SHARED_DIR/data/li2022); FAILs the test when missing.
inline std::filesystem::path li2022_dir() {
  const char* env = std::getenv("DEMCAL_SHARED_DIR");
  const std::filesystem::path shared = env && *env ? env : DEMCAL_SHARED_DIR;
  const auto dir = shared / "data" / "li2022";
  if (!std::filesystem::is_directory(dir))
    FAIL("the reference data folder " << dir.string()
                                      << " is missing: this test needs ../shared/data/li2022 "
                                         "beside the project (CI always has it)");
  return dir;
}

inline std::filesystem::path shared_dir() {
  const char* env = std::getenv("DEMCAL_SHARED_DIR");
  return env && *env ? std::filesystem::path(env) : std::filesystem::path(DEMCAL_SHARED_DIR);
}

}  // namespace demcal::testing
