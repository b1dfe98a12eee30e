#include "experiments/scene/particle_file.h"

#define CSV_IO_NO_THREAD
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wstringop-truncation"  // in the library's error messages
#include <libfccp/csv.h>
#pragma GCC diagnostic pop

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "experiments/scene/config_error.h"

namespace demcal::scene {

namespace {

// The columns a particle file may carry, in the order of ParticleColumns below.
const std::array<std::string, 8> kColumnNames = {"x",  "y",     "r",     "vx",
                                                 "vy", "omega", "group", "colour"};
enum Column { kX, kY, kR, kVx, kVy, kOmega, kGroup, kColour, kIgnored };

int column_index(const std::string& name) {
  for (std::size_t k = 0; k < kColumnNames.size(); ++k)
    if (kColumnNames[k] == name) return static_cast<int>(k);
  if (name == "id" || name == "type" || name == "skip") return kIgnored;
  return -1;
}

std::string known_columns() {
  std::string s;
  for (const std::string& c : kColumnNames) s += (s.empty() ? "" : ", ") + c;
  return s + " (id, type and skip are ignored)";
}

std::string trim(std::string s) {
  const auto not_space = [](unsigned char c) { return !std::isspace(c); };
  s.erase(s.begin(), std::find_if(s.begin(), s.end(), not_space));
  s.erase(std::find_if(s.rbegin(), s.rend(), not_space).base(), s.end());
  return s;
}

// "x[m]" -> "x"; quotes removed.
std::string canonical_column(std::string h) {
  h = trim(h);
  if (h.size() >= 2 && h.front() == '"' && h.back() == '"') h = h.substr(1, h.size() - 2);
  const auto bracket = h.find('[');
  if (bracket != std::string::npos && h.back() == ']') h = trim(h.substr(0, bracket));
  return h;
}

bool parse_double(std::string_view token, double& out) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), out);
  return ec == std::errc() && end == token.data() + token.size();
}

bool parse_int(std::string_view token, int& out) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), out);
  return ec == std::errc() && end == token.data() + token.size();
}

// Checks and converts one particle given in file units.
ParticleRecord to_si(const ParticleFileOptions& o, const std::string& file, int line, double x,
                     double y, double r, double vx, double vy, double omega) {
  auto fail = [&](const std::string& column, const std::string& problem) {
    throw ConfigError(file, column, line, problem);
  };
  const double values[] = {x, y, r, vx, vy, omega};
  for (int k = 0; k < 6; ++k)
    if (!std::isfinite(values[k])) fail(kColumnNames[k], "is not a finite number");
  if (!(r > 0.0)) {
    std::ostringstream m;
    m << "the radius must be > 0 (got " << r << ")";
    fail("r", m.str());
  }
  ParticleRecord p;
  p.position = Vec2{o.scale * x + o.offset.x, o.scale * y + o.offset.y};
  p.velocity = Vec2{o.scale * vx, o.scale * vy};
  p.omega = omega;
  p.radius = o.scale * r;
  p.colour = o.default_colour;
  p.line = line;
  return p;
}

std::vector<ParticleRecord> read_csv(const ParticleFileOptions& o) {
  const std::string file = o.file.string();
  // The header first, read here so that units in brackets and unknown columns are handled.
  std::ifstream probe(o.file);
  if (!probe) throw ConfigError(file, "", 0, "cannot open the particle file");
  std::string header;
  int header_line = 0;
  while (std::getline(probe, header)) {
    ++header_line;
    const std::string t = trim(header);
    if (!t.empty() && t[0] != '#') break;
    header.clear();
  }
  if (trim(header).empty())
    throw ConfigError(file, "", 0, "the particle file is empty (no header line)");
  std::array<std::string, 8> names = kColumnNames;  // spelling of each column in this file
  std::array<bool, 8> present{};
  std::size_t start = 0;
  while (start <= header.size()) {
    std::size_t comma = header.find(',', start);
    if (comma == std::string::npos) comma = header.size();
    const std::string raw = trim(header.substr(start, comma - start));
    const std::string name = canonical_column(raw);
    const int c = column_index(name);
    if (c < 0)
      throw ConfigError(file, name, header_line,
                        "unknown column in the header; known columns: " + known_columns());
    if (c != kIgnored) {
      if (present[c]) throw ConfigError(file, name, header_line, "column given twice");
      present[c] = true;
      names[c] = raw.size() >= 2 && raw.front() == '"' ? raw.substr(1, raw.size() - 2) : raw;
    }
    start = comma + 1;
  }
  for (int c : {kX, kY, kR})
    if (!present[c])
      throw ConfigError(file, kColumnNames[c], header_line, "required column missing from the header");

  // Cells are read as text and converted with std::from_chars, which (unlike the library's
  // own conversion) reads back exactly the shortest decimals that the snapshots write.
  std::vector<ParticleRecord> out;
  io::CSVReader<8, io::trim_chars<' ', '\t', '\r'>, io::double_quote_escape<',', '"'>,
                io::throw_on_overflow, io::single_and_empty_line_comment<'#'>>
      in(file);
  try {
    in.read_header(io::ignore_extra_column | io::ignore_missing_column, names[0], names[1],
                   names[2], names[3], names[4], names[5], names[6], names[7]);
    std::array<char*, 8> cell{};
    for (;;) {
      cell.fill(nullptr);
      if (!in.read_row(cell[0], cell[1], cell[2], cell[3], cell[4], cell[5], cell[6], cell[7]))
        break;
      const int line = static_cast<int>(in.get_file_line());
      double v[6] = {0, 0, 0, 0, 0, 0};  // x y r vx vy omega
      for (int c = 0; c < 6; ++c)
        if (present[c] && !parse_double(cell[c], v[c]))
          throw ConfigError(file, kColumnNames[c], line,
                            "\"" + std::string(cell[c]) + "\" is not a number");
      ParticleRecord p = to_si(o, file, line, v[0], v[1], v[2], v[3], v[4], v[5]);
      if (present[kGroup]) p.group = cell[kGroup];
      if (present[kColour] && !parse_int(cell[kColour], p.colour))
        throw ConfigError(file, "colour", line,
                          "\"" + std::string(cell[kColour]) + "\" is not an integer colour");
      out.push_back(std::move(p));
    }
  } catch (const io::error::base& e) {
    throw ConfigError(file, "", static_cast<int>(in.get_file_line()), e.what());
  }
  if (out.empty()) throw ConfigError(file, "", 0, "the particle file has a header but no particle");
  return out;
}

std::vector<ParticleRecord> read_whitespace(const ParticleFileOptions& o,
                                            const std::vector<int>& columns, bool xyr) {
  const std::string file = o.file.string();
  std::ifstream in(o.file);
  if (!in) throw ConfigError(file, "", 0, "cannot open the particle file");
  std::vector<ParticleRecord> out;
  std::string text;
  std::vector<std::string_view> tokens;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    tokens.clear();
    std::size_t k = 0;
    while (k < text.size()) {
      while (k < text.size() && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
      const std::size_t b = k;
      while (k < text.size() && !std::isspace(static_cast<unsigned char>(text[k]))) ++k;
      if (k > b) tokens.emplace_back(text.data() + b, k - b);
    }
    if (tokens.empty() || tokens[0].front() == '#') continue;
    if (xyr ? (tokens.size() < 3 || tokens.size() > 4) : tokens.size() != columns.size())
      throw ConfigError(file, "", line,
                        "expected " +
                            (xyr ? std::string("3 or 4 values (x y r [colour])")
                                 : std::to_string(columns.size()) + " values (one per column)") +
                            ", found " + std::to_string(tokens.size()));
    double v[6] = {0, 0, 0, 0, 0, 0};  // x y r vx vy omega
    int colour = o.default_colour;
    std::string group;
    for (std::size_t t = 0; t < tokens.size(); ++t) {
      const int c = xyr ? (t < 3 ? static_cast<int>(t) : kColour) : columns[t];
      if (c == kIgnored) continue;
      if (c == kGroup) {
        group = std::string(tokens[t]);
      } else if (c == kColour) {
        if (!parse_int(tokens[t], colour))
          throw ConfigError(file, "colour", line,
                            "\"" + std::string(tokens[t]) + "\" is not an integer colour");
      } else if (!parse_double(tokens[t], v[c])) {
        throw ConfigError(file, kColumnNames[c], line,
                          "\"" + std::string(tokens[t]) + "\" is not a number");
      }
    }
    ParticleRecord p = to_si(o, file, line, v[0], v[1], v[2], v[3], v[4], v[5]);
    p.colour = colour;
    p.group = group;
    out.push_back(std::move(p));
  }
  if (out.empty()) throw ConfigError(file, "", 0, "the particle file holds no particle");
  return out;
}

}  // namespace

const char* to_string(ParticleFileFormat f) {
  switch (f) {
    case ParticleFileFormat::kCsv: return "csv";
    case ParticleFileFormat::kXyr: return "xyr";
    case ParticleFileFormat::kColumns: return "columns";
  }
  return "?";
}

bool ParticleFileOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(scale > 0.0) || !std::isfinite(scale)) return fail("scale must be > 0 and finite");
  if (!is_finite(offset)) return fail("offset must be finite");
  if (format != ParticleFileFormat::kColumns) {
    if (!columns.empty()) return fail("columns are only used by the \"columns\" format");
    return true;
  }
  std::map<std::string, int> seen;
  for (const std::string& c : columns) {
    const int k = column_index(c);
    if (k < 0) return fail("unknown column \"" + c + "\"; known columns: " + known_columns());
    if (k != kIgnored && seen[c]++) return fail("column \"" + c + "\" given twice");
  }
  for (const char* need : {"x", "y", "r"})
    if (!seen.count(need)) return fail(std::string("columns must include \"") + need + "\"");
  return true;
}

std::vector<ParticleRecord> read_particle_file(const ParticleFileOptions& options) {
  std::string err;
  if (!options.IsValid(&err)) throw ConfigError(options.file.string(), "", 0, err);
  if (!std::filesystem::is_regular_file(options.file))
    throw ConfigError(options.file.string(), "", 0, "the particle file does not exist");
  switch (options.format) {
    case ParticleFileFormat::kCsv: return read_csv(options);
    case ParticleFileFormat::kXyr: return read_whitespace(options, {}, true);
    case ParticleFileFormat::kColumns: {
      std::vector<int> cols;
      for (const std::string& c : options.columns) cols.push_back(column_index(c));
      return read_whitespace(options, cols, false);
    }
  }
  return {};
}

}  // namespace demcal::scene
