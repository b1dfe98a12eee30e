#include "calibration/evaluation_log.h"

#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "experiments/scene/output_files.h"

namespace demcal::calibration {

namespace {

std::string number(double v) {
  std::string s;
  scene::append_number(s, v);  // shortest round trip; "nan", "inf"
  return s;
}

double parse_number(const std::string& text, const std::string& where) {
  if (text == "nan") return std::nan("");
  if (text == "inf") return INFINITY;
  if (text == "-inf") return -INFINITY;
  double v = 0.0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size())
    throw std::runtime_error(where + ": '" + text + "' is not a number");
  return v;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

std::string clean_message(std::string m) {
  for (char& c : m)
    if (c == ',') c = ';';
    else if (c == '\n' || c == '\r') c = ' ';
  return m;
}

}  // namespace

EvaluationLog::EvaluationLog(std::filesystem::path file, std::vector<LogColumn> parameters,
                             std::vector<LogColumn> observables, bool resume, const std::string& comment,
                             bool seed_statistics)
    : file_(std::move(file)),
      parameters_(std::move(parameters)),
      observables_(std::move(observables)),
      seed_statistics_(seed_statistics) {
  const bool exists = std::filesystem::exists(file_);
  if (exists && !resume)
    throw std::runtime_error(file_.string() + ": a log exists already (resume the campaign, or choose "
                                              "another output folder)");
  if (exists) read_back();
  out_.open(file_, std::ios::app | std::ios::binary);
  if (!out_) throw std::runtime_error("cannot write " + file_.string());
  if (!exists) {
    out_ << "# demcal calibration log" << (comment.empty() ? "" : "; " + clean_message(comment)) << "\n"
         << header() << "\n";
    out_.flush();
    if (!out_) throw std::runtime_error("error while writing " + file_.string());
  }
}

std::string EvaluationLog::header() const {
  // Appended piece by piece (GCC 12 warns falsely on "," + std::string, PR 105651).
  std::string h = "index[-],status";
  auto column = [&h](const std::string& prefix, const std::string& name, const std::string& unit) {
    h += ',';
    h += prefix;
    h += name;
    h += '[';
    h += unit;
    h += ']';
  };
  for (const LogColumn& c : parameters_) column("", c.name, c.unit);
  for (const LogColumn& c : observables_) column("", c.name, c.unit);
  for (const LogColumn& c : observables_) column("r_", c.name, "-");
  if (seed_statistics_)
    for (const LogColumn& c : observables_) column("std_", c.name, c.unit);
  h += ",objective[-],wall_time_s[s],message";
  return h;
}

void EvaluationLog::read_back() {
  std::ifstream in(file_, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + file_.string());
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // A last line without its line break was being written when the process died: dropped.
  const std::size_t end = text.rfind('\n');
  text = end == std::string::npos ? std::string() : text.substr(0, end + 1);
  std::istringstream lines(text);
  std::string line;
  int number_of_line = 0;
  bool header_seen = false;
  const std::size_t np = parameters_.size(), no = observables_.size();
  const std::size_t columns = 2 + np + (seed_statistics_ ? 3 : 2) * no + 3;
  while (std::getline(lines, line)) {
    ++number_of_line;
    const std::string where = file_.string() + ":" + std::to_string(number_of_line);
    if (line.empty() || line[0] == '#') continue;
    if (!header_seen) {
      if (line != header())
        throw std::runtime_error(where + ": the log's header is not this campaign's (expected '" + header() +
                                 "'): the parameters or targets changed; start a new campaign");
      header_seen = true;
      continue;
    }
    const std::vector<std::string> cells = split(line);
    if (cells.size() != columns)
      throw std::runtime_error(where + ": " + std::to_string(cells.size()) + " values, the header has " +
                               std::to_string(columns));
    EvaluationRecord r;
    std::size_t k = 0;
    r.index = static_cast<int>(parse_number(cells[k++], where));
    r.status = cells[k++];
    for (std::size_t p = 0; p < np; ++p) r.parameters.push_back(parse_number(cells[k++], where));
    for (std::size_t o = 0; o < no; ++o) r.observables.push_back(parse_number(cells[k++], where));
    for (std::size_t o = 0; o < no; ++o) r.residuals.push_back(parse_number(cells[k++], where));
    if (seed_statistics_)
      for (std::size_t o = 0; o < no; ++o) r.observable_std.push_back(parse_number(cells[k++], where));
    r.objective = parse_number(cells[k++], where);
    r.wall_time_s = parse_number(cells[k++], where);
    r.message = cells[k++];
    r.dt_reruns = dt_reruns_in_message(r.message);
    records_.push_back(std::move(r));
  }
  if (!header_seen && number_of_line > 0)
    throw std::runtime_error(file_.string() + ": no header line (expected '" + header() + "')");
}

int dt_reruns_in_message(const std::string& message) {
  static const std::string key = "dt reruns: ";
  const std::size_t at = message.rfind(key);
  if (at == std::string::npos) return 0;
  try {
    return std::stoi(message.substr(at + key.size()));
  } catch (const std::exception&) {
    return 0;
  }
}

std::optional<EvaluationRecord> EvaluationLog::find(const std::vector<double>& parameters) const {
  for (const EvaluationRecord& r : records_)
    if (r.parameters == parameters) return r;
  return std::nullopt;
}

const EvaluationRecord& EvaluationLog::append(EvaluationRecord r) {
  if (r.parameters.size() != parameters_.size() || r.observables.size() != observables_.size() ||
      r.residuals.size() != observables_.size() ||
      (seed_statistics_ && r.observable_std.size() != observables_.size()))
    throw std::invalid_argument("EvaluationLog::append: the record does not have the log's columns");
  r.index = static_cast<int>(records_.size());
  std::string line = std::to_string(r.index);
  auto cell = [&line](const std::string& text) {
    line += ',';
    line += text;
  };
  cell(clean_message(r.status));
  for (double v : r.parameters) cell(number(v));
  for (double v : r.observables) cell(number(v));
  for (double v : r.residuals) cell(number(v));
  if (seed_statistics_)
    for (double v : r.observable_std) cell(number(v));
  cell(number(r.objective));
  cell(number(r.wall_time_s));
  cell(clean_message(r.message));
  line += '\n';
  out_ << line;
  out_.flush();
  if (!out_) throw std::runtime_error("error while writing " + file_.string());
  r.status = clean_message(r.status);
  r.message = clean_message(r.message);
  records_.push_back(std::move(r));
  return records_.back();
}

}  // namespace demcal::calibration
