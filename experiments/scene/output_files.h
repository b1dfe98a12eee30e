// Small helpers shared by the writers of a run's output folder: atomic whole-file writes,
// exact number formatting and the names of step-numbered files.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace demcal::scene {

/// Writes `content` to `path` + ".tmp" and renames it over `path`, so that a reader never sees
/// a half-written file. Throws std::runtime_error when the file cannot be written.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

/// Appends the shortest decimal text that reads back as exactly `v` (std::to_chars); "nan",
/// "inf" and "-inf" for non-finite values.
void append_number(std::string& out, double v);
void append_number(std::string& out, int64_t v);
inline void append_number(std::string& out, int v) { append_number(out, static_cast<int64_t>(v)); }

/// "<prefix>_<step, zero-padded to 10 digits>.<extension>", e.g. particles_0000000100.csv.
std::string step_file_name(std::string_view prefix, int64_t step, std::string_view extension);

/// The step of a file named by step_file_name(prefix, step, extension), if it is one.
std::optional<int64_t> step_of_file_name(std::string_view name, std::string_view prefix,
                                         std::string_view extension);

}  // namespace demcal::scene
