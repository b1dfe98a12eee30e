#include "experiments/scene/toml_reader.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <unordered_set>

#include "experiments/scene/config_error.h"

namespace demcal::scene {

using ojson = nlohmann::ordered_json;

struct TomlState {
  std::string file;
  toml::table root;
  std::unordered_set<const toml::node*> read;
  std::map<const toml::table*, std::set<std::string>> known;  // keys asked for, per table
  ojson resolved = ojson::object();
  ojson units = ojson::object();
};

namespace {

int line_of_node(const toml::node& n) { return static_cast<int>(n.source().begin.line); }

std::string type_name(const toml::node& n) {
  std::ostringstream s;
  s << n.type();
  return s.str();
}

std::string join_allowed(const std::vector<std::string>& allowed) {
  std::string s;
  for (std::size_t k = 0; k < allowed.size(); ++k) s += (k ? ", \"" : "\"") + allowed[k] + "\"";
  return s;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string join_path(const std::string& base, std::string_view key) {
  return base.empty() ? std::string(key) : base + "." + std::string(key);
}

struct Unread {
  std::string path;
  int line = 0;
  std::string suggestion;
};

void collect_unread(const TomlState& st, const toml::table& t, const std::string& path,
                    std::vector<Unread>& out) {
  const auto known = st.known.find(&t);
  for (auto&& [k, v] : t) {
    const std::string key(k.str());
    const std::string kp = join_path(path, key);
    if (!st.read.count(&v)) {
      Unread u{kp, line_of_node(v), ""};
      if (known != st.known.end()) {
        std::size_t best = 3;  // suggest only close matches
        for (const std::string& cand : known->second) {
          const std::size_t d = edit_distance(key, cand);
          if (d < best && !t.contains(cand)) {
            best = d;
            u.suggestion = cand;
          }
        }
      }
      out.push_back(u);
      continue;
    }
    if (const toml::table* sub = v.as_table()) {
      collect_unread(st, *sub, kp, out);
    } else if (const toml::array* arr = v.as_array()) {
      for (std::size_t i = 0; i < arr->size(); ++i) {
        const toml::table* el = (*arr)[i].as_table();
        if (!el) continue;
        const std::string ep = kp + "[" + std::to_string(i) + "]";
        if (!st.read.count(el)) out.push_back(Unread{ep, line_of_node(*el), ""});
        else collect_unread(st, *el, ep, out);
      }
    }
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// TableReader
// ---------------------------------------------------------------------------------------------

TableReader::TableReader(std::shared_ptr<TomlState> state, const toml::table* table,
                         std::string path, std::string unit_prefix, ojson::json_pointer mirror)
    : state_(std::move(state)),
      table_(table),
      path_(std::move(path)),
      unit_prefix_(std::move(unit_prefix)),
      mirror_(std::move(mirror)) {
  state_->read.insert(table_);
  ojson& m = state_->resolved[mirror_];
  if (m.is_null()) m = ojson::object();
}

const std::string& TableReader::file() const { return state_->file; }

std::string TableReader::key_path(std::string_view key) const { return join_path(path_, key); }

int TableReader::line() const {
  if (table_ == &state_->root) return 0;
  return line_of_node(*table_);
}

int TableReader::column() const { return static_cast<int>(table_->source().begin.column); }

int TableReader::line_of(std::string_view key) const {
  const toml::node* n = table_->get(key);
  return n ? line_of_node(*n) : line();
}

bool TableReader::has(std::string_view key) const {
  state_->known[table_].insert(std::string(key));
  return table_->contains(key);
}

const toml::node* TableReader::node(std::string_view key) const {
  state_->known[table_].insert(std::string(key));
  return table_->get(key);
}

void TableReader::fail(std::string_view key, const std::string& problem) const {
  throw ConfigError(state_->file, key_path(key), line_of(key), problem);
}

void TableReader::fail_table(const std::string& problem) const {
  throw ConfigError(state_->file, path_.empty() ? "(top level)" : path_, line(), problem);
}

void TableReader::fail_missing(std::string_view key, const std::string& what) const {
  std::string problem = "missing required key (" + what + ")";
  for (auto&& [k, v] : *table_) {
    const std::string present(k.str());
    if (!state_->read.count(&v) && edit_distance(present, std::string(key)) <= 2) {
      problem += "; the table has a key '" + present + "' (line " +
                 std::to_string(line_of_node(v)) + "): a misspelling?";
      break;
    }
  }
  fail(key, problem);
}

void TableReader::mark_read(std::string_view key, const ojson& value, std::string_view unit) {
  if (const toml::node* n = table_->get(key)) state_->read.insert(n);
  record(key, value, unit);
}

void TableReader::record(std::string_view key, const ojson& value, std::string_view unit) {
  state_->resolved[mirror_ / std::string(key)] = value;
  if (!unit.empty()) state_->units[join_path(unit_prefix_, key)] = std::string(unit);
}

double TableReader::to_number(std::string_view key, const toml::node& n) const {
  double v = 0.0;
  if (const auto* i = n.as_integer()) v = static_cast<double>(i->get());
  else if (const auto* f = n.as_floating_point()) v = f->get();
  else fail(key, "must be a number, not a " + type_name(n));
  if (!std::isfinite(v)) fail(key, "must be a finite number (nan and inf are not allowed)");
  return v;
}

std::optional<double> TableReader::maybe_number(std::string_view key, std::string_view unit) {
  const toml::node* n = node(key);
  if (!n) return std::nullopt;
  const double v = to_number(key, *n);
  mark_read(key, v, unit);
  return v;
}

double TableReader::number(std::string_view key, std::string_view unit) {
  if (auto v = maybe_number(key, unit)) return *v;
  fail_missing(key, unit.empty() ? "a number" : "a number [" + std::string(unit) + "]");
}

double TableReader::number_or(std::string_view key, double fallback, std::string_view unit) {
  if (auto v = maybe_number(key, unit)) return *v;
  record(key, fallback, unit);
  return fallback;
}

std::optional<int64_t> TableReader::maybe_integer(std::string_view key, std::string_view unit) {
  const toml::node* n = node(key);
  if (!n) return std::nullopt;
  const auto* i = n->as_integer();
  if (!i) fail(key, "must be an integer, not a " + type_name(*n));
  const int64_t v = i->get();
  mark_read(key, v, unit);
  return v;
}

int64_t TableReader::integer(std::string_view key, std::string_view unit) {
  if (auto v = maybe_integer(key, unit)) return *v;
  fail_missing(key, "an integer");
}

int64_t TableReader::integer_or(std::string_view key, int64_t fallback, std::string_view unit) {
  if (auto v = maybe_integer(key, unit)) return *v;
  record(key, fallback, unit);
  return fallback;
}

bool TableReader::boolean_or(std::string_view key, bool fallback) {
  const toml::node* n = node(key);
  if (!n) {
    record(key, fallback);
    return fallback;
  }
  const auto* b = n->as_boolean();
  if (!b) fail(key, "must be true or false, not a " + type_name(*n));
  mark_read(key, b->get());
  return b->get();
}

std::optional<std::string> TableReader::maybe_string(std::string_view key) {
  const toml::node* n = node(key);
  if (!n) return std::nullopt;
  const auto* s = n->as_string();
  if (!s) fail(key, "must be a string, not a " + type_name(*n));
  mark_read(key, s->get());
  return s->get();
}

std::string TableReader::string(std::string_view key) {
  if (auto v = maybe_string(key)) return *v;
  fail_missing(key, "a string");
}

std::string TableReader::string_or(std::string_view key, const std::string& fallback) {
  if (auto v = maybe_string(key)) return *v;
  record(key, fallback);
  return fallback;
}

std::string TableReader::choice(std::string_view key, const std::vector<std::string>& allowed) {
  const toml::node* n = node(key);
  if (!n) fail_missing(key, "one of " + join_allowed(allowed));
  const std::string v = string(key);
  if (std::find(allowed.begin(), allowed.end(), v) == allowed.end())
    fail(key, "\"" + v + "\" is not one of " + join_allowed(allowed));
  return v;
}

std::string TableReader::choice_or(std::string_view key, const std::string& fallback,
                                   const std::vector<std::string>& allowed) {
  if (!has(key)) {
    record(key, fallback);
    return fallback;
  }
  return choice(key, allowed);
}

std::optional<Vec2> TableReader::maybe_vec2(std::string_view key, std::string_view unit) {
  const toml::node* n = node(key);
  if (!n) return std::nullopt;
  const auto* a = n->as_array();
  if (!a || a->size() != 2)
    fail(key, "must be an array of two numbers [x, y]" +
                  (unit.empty() ? std::string() : " in [" + std::string(unit) + "]"));
  const Vec2 v{to_number(key, (*a)[0]), to_number(key, (*a)[1])};
  mark_read(key, ojson::array({v.x, v.y}), unit);
  return v;
}

Vec2 TableReader::vec2(std::string_view key, std::string_view unit) {
  if (auto v = maybe_vec2(key, unit)) return *v;
  fail_missing(key, "an array [x, y] of numbers [" + std::string(unit) + "]");
}

Vec2 TableReader::vec2_or(std::string_view key, const Vec2& fallback, std::string_view unit) {
  if (auto v = maybe_vec2(key, unit)) return *v;
  record(key, ojson::array({fallback.x, fallback.y}), unit);
  return fallback;
}

std::vector<std::string> TableReader::strings_or(std::string_view key,
                                                 const std::vector<std::string>& fallback) {
  const toml::node* n = node(key);
  if (!n) {
    record(key, fallback);
    return fallback;
  }
  const auto* a = n->as_array();
  if (!a) fail(key, "must be an array of strings, not a " + type_name(*n));
  std::vector<std::string> out;
  for (const toml::node& e : *a) {
    const auto* s = e.as_string();
    if (!s) fail(key, "must be an array of strings (found a " + type_name(e) + ")");
    out.push_back(s->get());
  }
  mark_read(key, out, "");
  return out;
}

std::vector<int64_t> TableReader::integers_or(std::string_view key,
                                              const std::vector<int64_t>& fallback) {
  const toml::node* n = node(key);
  if (!n) {
    record(key, fallback);
    return fallback;
  }
  const auto* a = n->as_array();
  if (!a) fail(key, "must be an array of integers, not a " + type_name(*n));
  std::vector<int64_t> out;
  for (const toml::node& e : *a) {
    const auto* i = e.as_integer();
    if (!i) fail(key, "must be an array of integers (found a " + type_name(e) + ")");
    out.push_back(i->get());
  }
  mark_read(key, out, "");
  return out;
}

std::vector<double> TableReader::numbers_or(std::string_view key, const std::vector<double>& fallback,
                                            std::string_view unit) {
  const toml::node* n = node(key);
  if (!n) {
    record(key, fallback, unit);
    return fallback;
  }
  const auto* a = n->as_array();
  if (!a) fail(key, "must be an array of numbers, not a " + type_name(*n));
  std::vector<double> out;
  for (const toml::node& e : *a) {
    if (!e.as_integer() && !e.as_floating_point())
      fail(key, "must be an array of numbers (found a " + type_name(e) + ")");
    out.push_back(to_number(key, e));
  }
  mark_read(key, out, unit);
  return out;
}

std::optional<TableReader> TableReader::maybe_table(std::string_view key) {
  const toml::node* n = node(key);
  if (!n) return std::nullopt;
  const toml::table* t = n->as_table();
  if (!t) {
    if (n->is_array_of_tables())
      fail(key, "must be a single table: write [" + key_path(key) + "], not [[" +
                    key_path(key) + "]]");
    fail(key, "must be a table, not a " + type_name(*n));
  }
  return TableReader(state_, t, key_path(key), join_path(unit_prefix_, key),
                     mirror_ / std::string(key));
}

TableReader TableReader::table(std::string_view key) {
  if (auto t = maybe_table(key)) return *t;
  fail_missing(key, "a table [" + key_path(key) + "]");
}

std::vector<TableReader> TableReader::tables(std::string_view key) {
  const toml::node* n = node(key);
  std::vector<TableReader> out;
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a) {
    if (n->is_table())
      fail(key, "must be an array of tables: write [[" + key_path(key) + "]], not [" +
                    key_path(key) + "]");
    fail(key, "must be an array of tables ([[" + key_path(key) + "]]), not a " + type_name(*n));
  }
  state_->read.insert(n);
  state_->resolved[mirror_ / std::string(key)] = ojson::array();
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::table* t = (*a)[i].as_table();
    if (!t) fail(key, "must be an array of tables (element " + std::to_string(i) + " is a " +
                          type_name((*a)[i]) + ")");
    out.push_back(TableReader(state_, t, key_path(key) + "[" + std::to_string(i) + "]",
                              join_path(unit_prefix_, key), mirror_ / std::string(key) / i));
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// TomlDocument
// ---------------------------------------------------------------------------------------------

TomlDocument TomlDocument::parse_string(std::string_view text, const std::string& file_name) {
  auto st = std::make_shared<TomlState>();
  st->file = file_name;
  try {
    st->root = toml::parse(text, std::string_view(file_name));
  } catch (const toml::parse_error& e) {
    throw ConfigError(file_name, "", static_cast<int>(e.source().begin.line),
                      "invalid TOML: " + std::string(e.description()));
  }
  return TomlDocument(std::move(st));
}

TomlDocument TomlDocument::parse_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(file.string(), "", 0, "cannot open the file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_string(text.str(), file.string());
}

TableReader TomlDocument::root() {
  return TableReader(state_, &state_->root, "", "", ojson::json_pointer());
}

void TomlDocument::check_all_read() const {
  std::vector<Unread> unread;
  collect_unread(*state_, state_->root, "", unread);
  if (unread.empty()) return;
  const Unread& u = unread.front();
  std::string problem = "unknown key, or a key that the other settings leave unused";
  if (!u.suggestion.empty()) problem += " (did you mean '" + u.suggestion + "'?)";
  problem += "; see docs/scene-format.md";
  if (unread.size() > 1) {
    problem += "; other keys never read:";
    for (std::size_t k = 1; k < unread.size(); ++k)
      problem += " '" + unread[k].path + "' (line " + std::to_string(unread[k].line) + ")";
  }
  throw ConfigError(state_->file, u.path, u.line, problem);
}

const ojson& TomlDocument::resolved() const { return state_->resolved; }
const ojson& TomlDocument::units() const { return state_->units; }
const std::string& TomlDocument::file_name() const { return state_->file; }

}  // namespace demcal::scene
