#include "calibration/peaks_csv.h"

#define CSV_IO_NO_THREAD
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wstringop-truncation"  // in the library's error messages
#include <libfccp/csv.h>
#pragma GCC diagnostic pop

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <memory>
#include <optional>
#include <string_view>
#include <system_error>

namespace demcal::calibration {

namespace {

struct Unit {
  const char* name;
  double to_pa;
};
constexpr Unit kUnits[] = {{"Pa", 1.0}, {"kPa", 1e3}, {"MPa", 1e6}, {"GPa", 1e9}};
constexpr const char* kKnownUnits = "[Pa], [kPa], [MPa] or [GPa]";

std::string trim(std::string_view s) {
  const auto space = [](unsigned char c) { return std::isspace(c) != 0; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return std::string(s);
}

// The comment rule of io::single_and_empty_line_comment<'#'> used for the data rows: a line
// whose first character is '#', or that holds only spaces and tabs.
bool is_comment(const std::string& line) {
  if (!line.empty() && line[0] == '#') return true;
  return line.find_first_not_of(" \t\r") == std::string::npos;
}

// One header cell: the cell as the CSV reader will see it (trimmed, unquoted), the name
// before the bracket and the unit inside it (has_unit false when there is no bracket).
struct HeaderCell {
  std::string cell;
  std::string name;
  std::string unit;
  bool has_unit = false;
  bool malformed_unit = false;  ///< a '[' without a closing ']' at the end
};

HeaderCell parse_header_cell(std::string_view raw) {
  HeaderCell h;
  h.cell = trim(raw);
  if (h.cell.size() >= 2 && h.cell.front() == '"' && h.cell.back() == '"')
    h.cell = h.cell.substr(1, h.cell.size() - 2);
  const auto bracket = h.cell.find('[');
  if (bracket == std::string::npos) {
    h.name = trim(h.cell);
    return h;
  }
  h.name = trim(std::string_view(h.cell).substr(0, bracket));
  h.has_unit = true;
  if (h.cell.back() != ']' || h.cell.find(']') != h.cell.size() - 1) {
    h.malformed_unit = true;
    return h;
  }
  h.unit = trim(std::string_view(h.cell).substr(bracket + 1, h.cell.size() - bracket - 2));
  return h;
}

std::optional<double> unit_factor(const std::string& unit) {
  for (const Unit& u : kUnits)
    if (unit == u.name) return u.to_pa;
  return std::nullopt;
}

// A plain decimal number (from_chars grammar, optional leading '+'); "nan"/"inf" parse here
// and are rejected by the caller as non-finite.
bool parse_double(std::string_view token, double& out) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), out);
  return ec == std::errc() && end == token.data() + token.size();
}

std::string compose(const std::string& file, int line, const std::string& column,
                    const std::string& problem) {
  std::string m = file;
  if (line > 0) m.append(":").append(std::to_string(line));
  m.append(": ");
  if (!column.empty()) m.append("'").append(column).append("': ");
  return m.append(problem);
}

PeaksCsv& fail(PeaksCsv& out, int line, const std::string& column, const std::string& problem) {
  out.states.clear();
  out.lines.clear();
  out.error_line = line;
  out.error_column = column;
  out.problem = problem;
  out.message = compose(out.file, line, column, problem);
  return out;
}

}  // namespace

PeaksCsv read_peaks_csv(const std::filesystem::path& path) {
  PeaksCsv out;
  out.file = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    return fail(out, 0, "",
                "no such file (a PEAKS.csv with columns sigma3[unit] and "
                "sigma1[unit] or deviator[unit] was expected)");
  if (std::filesystem::is_directory(path, ec))
    return fail(out, 0, "", "is a directory, not a PEAKS.csv file");
  std::ifstream probe(path);
  if (!probe) return fail(out, 0, "", "cannot open the file for reading");

  // The header: the first line that is not a comment. Read here, so that the units and the
  // choice between sigma1 and deviator are known before the rows are read.
  std::string header;
  int header_line = 0;
  bool found = false;
  for (std::string line; std::getline(probe, line);) {
    ++header_line;
    if (!is_comment(line)) {
      header = line;
      found = true;
      break;
    }
  }
  if (!found)
    return fail(out, 0, "",
                "the file is empty (no header line; expected e.g. "
                "\"sigma3[MPa],deviator[MPa]\")");

  std::optional<HeaderCell> sigma3, sigma1, deviator;
  for (std::size_t start = 0; start <= header.size();) {
    std::size_t comma = header.find(',', start);
    if (comma == std::string::npos) comma = header.size();
    HeaderCell cell = parse_header_cell(std::string_view(header).substr(start, comma - start));
    start = comma + 1;
    std::optional<HeaderCell>* slot = cell.name == "sigma3"     ? &sigma3
                                      : cell.name == "sigma1"   ? &sigma1
                                      : cell.name == "deviator" ? &deviator
                                                                : nullptr;
    if (!slot) continue;  // other columns are allowed and ignored
    if (slot->has_value())
      return fail(out, header_line, cell.name, "column given twice in the header");
    if (!cell.has_unit)
      return fail(out, header_line, cell.cell,
                  "missing unit: write the unit in brackets, " + std::string(kKnownUnits) +
                      ", e.g. \"" + cell.name + "[MPa]\"");
    if (cell.malformed_unit)
      return fail(
          out, header_line, cell.cell,
          "malformed unit: expected NAME[UNIT] with UNIT one of " + std::string(kKnownUnits));
    if (!unit_factor(cell.unit))
      return fail(out, header_line, cell.cell,
                  "unknown unit [" + cell.unit + "]: use " + std::string(kKnownUnits) +
                      " (case-sensitive)");
    *slot = std::move(cell);
  }
  if (!sigma3)
    return fail(out, header_line, "sigma3",
                "required column missing from the header \"" + trim(header) +
                    "\" (expected sigma3[unit] and sigma1[unit] or deviator[unit])");
  if (!sigma1 && !deviator)
    return fail(out, header_line, "sigma1",
                "the header \"" + trim(header) +
                    "\" has neither a sigma1 nor a deviator column (sigma1 = sigma3 + deviator)");
  if (sigma1 && deviator)
    return fail(out, header_line, deviator->cell,
                "give either sigma1 or deviator, not both (the two could disagree)");
  const HeaderCell& major = sigma1 ? *sigma1 : *deviator;
  out.sigma3_column = sigma3->cell;
  out.sigma1_column = major.cell;
  out.from_deviator = !sigma1;
  const double sigma3_to_pa = *unit_factor(sigma3->unit);
  const double major_to_pa = *unit_factor(major.unit);

  using Reader =
      io::CSVReader<2, io::trim_chars<' ', '\t', '\r'>, io::double_quote_escape<',', '"'>,
                    io::throw_on_overflow, io::single_and_empty_line_comment<'#'>>;
  std::unique_ptr<Reader> reader;
  const auto current_line = [&] { return reader ? static_cast<int>(reader->get_file_line()) : 0; };
  try {
    reader = std::make_unique<Reader>(out.file);
    Reader& in = *reader;
    in.read_header(io::ignore_extra_column, sigma3->cell, major.cell);
    std::string sigma3_text, major_text;
    while (in.read_row(sigma3_text, major_text)) {
      const int line = static_cast<int>(in.get_file_line());
      double values[2];
      const std::string* texts[2] = {&sigma3_text, &major_text};
      const std::string* columns[2] = {&sigma3->cell, &major.cell};
      for (int k = 0; k < 2; ++k) {
        if (texts[k]->empty()) return fail(out, line, *columns[k], "missing value");
        if (!parse_double(*texts[k], values[k]))
          return fail(out, line, *columns[k], "\"" + *texts[k] + "\" is not a number");
        if (!std::isfinite(values[k]))
          return fail(out, line, *columns[k], "\"" + *texts[k] + "\" is not a finite number");
      }
      const double s3 = values[0] * sigma3_to_pa;
      const double s1 = out.from_deviator ? s3 + values[1] * major_to_pa : values[1] * major_to_pa;
      out.states.push_back({s3, s1});
      out.lines.push_back(line);
    }
  } catch (const io::error::too_few_columns&) {
    return fail(out, current_line(), "", "too few values: the row has fewer cells than the header");
  } catch (const io::error::too_many_columns&) {
    return fail(out, current_line(), "", "too many values: the row has more cells than the header");
  } catch (const io::error::base& e) {
    return fail(out, current_line(), "", e.what());
  }
  if (out.states.empty()) return fail(out, header_line, "", "no data row after the header");
  return out;
}

}  // namespace demcal::calibration
