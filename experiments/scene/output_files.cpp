#include "experiments/scene/output_files.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace demcal::scene {

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) throw std::runtime_error("could not write all of " + tmp.string());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot rename " + tmp.string() + " to " + path.string() + ": " +
                                   ec.message());
}

void append_number(std::string& out, double v) {
  if (!std::isfinite(v)) {
    out += std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  out.append(buf, r.ptr);
}

void append_number(std::string& out, int64_t v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  out.append(buf, r.ptr);
}

std::string step_file_name(std::string_view prefix, int64_t step, std::string_view extension) {
  char digits[32];
  std::snprintf(digits, sizeof(digits), "%010lld", static_cast<long long>(step));
  std::string name(prefix);
  name += "_";
  name += digits;
  name += ".";
  name += extension;
  return name;
}

std::optional<int64_t> step_of_file_name(std::string_view name, std::string_view prefix,
                                         std::string_view extension) {
  const std::size_t digits = 10;
  if (name.size() != prefix.size() + 1 + digits + 1 + extension.size()) return std::nullopt;
  if (name.substr(0, prefix.size()) != prefix || name[prefix.size()] != '_') return std::nullopt;
  if (name.substr(name.size() - extension.size()) != extension ||
      name[name.size() - extension.size() - 1] != '.')
    return std::nullopt;
  const std::string_view number = name.substr(prefix.size() + 1, digits);
  int64_t step = 0;
  const auto r = std::from_chars(number.data(), number.data() + number.size(), step);
  if (r.ec != std::errc() || r.ptr != number.data() + number.size()) return std::nullopt;
  return step;
}

}  // namespace demcal::scene
