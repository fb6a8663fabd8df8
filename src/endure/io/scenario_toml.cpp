// Scenario TOML reader, `--set` overrides and canonical writer (toml++ 3.3). All three walk the
// ScenarioDef through visit_fields() (scenario/fields.hpp), so none of them lists a key itself.
// Reading is done by visitors over a toml::table: each field looks its key up, converts the node
// and marks it consumed; afterwards every unconsumed node is an unknown key.
#include "endure/io/scenario_toml.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <unordered_set>
#include <vector>

#include "endure/core/errors.hpp"
#include "endure/io/toml_limits.hpp"
#include "endure/scenario/fields.hpp"

#include <toml++/toml.h>

namespace endure {
namespace {

constexpr std::string_view kSetSource = "--set";

/// Where problems go, and whether node line numbers mean anything (not for --set values).
struct Context {
  std::string file;
  bool show_lines = true;
  std::vector<InputProblem> problems;

  void add(std::string key, std::string message) {
    problems.push_back({file, std::move(key), std::move(message)});
  }
  std::string where(const toml::node& n) const {
    if (!show_lines || n.source().begin.line == 0) return "";
    return " (line " + std::to_string(n.source().begin.line) + ")";
  }
};

std::string_view type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a floating-point number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    default:
      return "a date/time";
  }
}

std::string expected(std::string_view what, const toml::node& n) {
  return "expected " + std::string(what) + ", got " + std::string(type_name(n));
}

/// Refuses an array longer than kMaxScenarioListLength (a typo guard: every list is per robot,
/// site, obstacle or vertex); returns the problem, empty if the length is fine.
std::string check_length(const toml::array& a) {
  if (a.size() <= kMaxScenarioListLength) return "";
  return "has " + std::to_string(a.size()) + " elements; the limit is " +
         std::to_string(kMaxScenarioListLength);
}

// ---- node -> value conversions; each returns an error message, empty on success ----

std::string read_value(const toml::node& n, double& out) {
  if (const auto* i = n.as_integer()) {
    out = static_cast<double>(i->get());
    return "";
  }
  const auto* f = n.as_floating_point();
  if (!f) return expected("a number", n);
  if (!std::isfinite(f->get())) return "not a finite number";
  out = f->get();
  return "";
}

std::string read_value(const toml::node& n, std::int64_t& out) {
  const auto* i = n.as_integer();
  if (!i) return expected("an integer", n);
  out = i->get();
  return "";
}

std::string read_value(const toml::node& n, std::uint64_t& out) {
  const auto* i = n.as_integer();
  if (!i) return expected("a non-negative integer", n);
  if (i->get() < 0) return "must not be negative, got " + std::to_string(i->get());
  out = static_cast<std::uint64_t>(i->get());
  return "";
}

std::string read_value(const toml::node& n, bool& out) {
  const auto* b = n.as_boolean();
  if (!b) return expected("a boolean (true or false)", n);
  out = b->get();
  return "";
}

std::string read_value(const toml::node& n, std::string& out) {
  const auto* s = n.as_string();
  if (!s) return expected("a string", n);
  out = s->get();
  return "";
}

template <NamedEnum E>
std::string read_name(std::string_view name, E& out) {
  if (const std::optional<E> e = enum_from_name<E>(name)) {
    out = *e;
    return "";
  }
  return "unknown name \"" + std::string(name) + "\"; expected one of " + enum_choices<E>();
}

template <NamedEnum E>
std::string read_value(const toml::node& n, E& out) {
  const auto* s = n.as_string();
  if (!s) return expected("a string, one of " + enum_choices<E>(), n);
  return read_name(s->get(), out);
}

std::string read_value(const toml::node& n, std::optional<double>& out) {
  double x = 0.0;
  std::string err = read_value(n, x);
  if (err.empty()) out = x;
  return err;
}

/// A fixed-length array of numbers, e.g. [x, y] (shape names it in messages).
template <std::size_t N>
std::string read_numbers(const toml::node& n, std::array<double, N>& out, std::string_view shape) {
  const auto* a = n.as_array();
  if (!a) return expected(shape, n);
  if (a->size() != N)
    return "expected " + std::string(shape) + ", got " + std::to_string(a->size()) + " elements";
  for (std::size_t i = 0; i < N; ++i) {
    std::string err = read_value((*a)[i], out[i]);
    if (!err.empty()) return "element " + std::to_string(i) + ": " + err;
  }
  return "";
}

std::string read_value(const toml::node& n, Vec2& out) {
  std::array<double, 2> xy{};
  std::string err = read_numbers(n, xy, "[x, y]");
  if (err.empty()) out = {xy[0], xy[1]};
  return err;
}

std::string read_value(const toml::node& n, Pose& out) {
  std::array<double, 3> p{};
  std::string err = read_numbers(n, p, "[x, y, theta]");
  if (err.empty()) out = {p[0], p[1], p[2]};
  return err;
}

template <class T>
std::string read_value(const toml::node& n, std::vector<T>& out) {
  const auto* a = n.as_array();
  if (!a) return expected("an array", n);
  if (std::string err = check_length(*a); !err.empty()) return err;
  std::vector<T> result(a->size());
  for (std::size_t i = 0; i < a->size(); ++i) {
    std::string err = read_value((*a)[i], result[i]);
    if (!err.empty()) return "element " + std::to_string(i) + ": " + err;
  }
  out = std::move(result);
  return "";
}

// ---- unknown-key suggestions ----

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

/// The keys known in one scope (a ScenarioDef or one element), with every table prefix.
class KnownKeys {
 public:
  void add(std::string_view key) {
    keys_.emplace_back(key);
    for (std::size_t dot = key.find('.'); dot != std::string_view::npos;
         dot = key.find('.', dot + 1))
      tables_.emplace_back(key.substr(0, dot));
  }
  bool is_table(std::string_view path) const {
    return std::find(tables_.begin(), tables_.end(), path) != tables_.end();
  }
  /// The closest known key or table, if it is close enough to be a plausible typo.
  std::optional<std::string> closest(std::string_view key) const {
    std::optional<std::string> best;
    std::size_t best_distance = std::max<std::size_t>(3, key.size() / 2) + 1;
    for (const auto* list : {&keys_, &tables_})
      for (const std::string& k : *list) {
        const std::size_t d = edit_distance(key, k);
        if (d < best_distance) {
          best_distance = d;
          best = k;
        }
      }
    return best;
  }

 private:
  std::vector<std::string> keys_;
  std::vector<std::string> tables_;
};

/// Keys that were replaced, and what replaced them.
constexpr std::array<std::pair<std::string_view, std::string_view>, 2> kReplacedKeys{{
    {"safety.barrier_mode",
     "safety.barrier_solver = \"dense\", \"clustered\" or \"decentralized\""},
    {"safety.barrier_fast_paths",
     "safety.barrier_solver = \"dense\" (false) or \"clustered\" (true)"},
}};

std::string unknown_key_message(const KnownKeys& known, std::string_view key,
                                std::string_view prefix) {
  const std::string full = std::string(prefix) + std::string(key);
  for (const auto& [old_key, replacement] : kReplacedKeys)
    if (full == old_key) return "unknown key; replaced by " + std::string(replacement);
  std::string message = "unknown key";
  if (auto best = known.closest(key))
    message += "; did you mean \"" + std::string(prefix) + *best + "\"?";
  return message;
}

/// The node at dotted `key` under `table`, or nullptr if absent (or a parent is not a table).
const toml::node* lookup(const toml::table& table, std::string_view key) {
  const toml::table* scope = &table;
  while (true) {
    const std::size_t dot = key.find('.');
    const toml::node* n = scope->get(key.substr(0, dot));
    if (!n || dot == std::string_view::npos) return n;
    scope = n->as_table();
    if (!scope) return nullptr;
    key.remove_prefix(dot + 1);
  }
}

template <class E>
void read_table_array(const toml::node& n, std::vector<E>& out, const std::string& path,
                      Context& ctx);

/// Reads the fields of one def (or one array element) from a TOML table. `prefix` is the key
/// path of the table itself, e.g. "sites.treasures[1].", used only in problems.
class TableReader {
 public:
  TableReader(const toml::table& table, std::string prefix, Context& ctx)
      : table_(table), prefix_(std::move(prefix)), ctx_(ctx) {}

  template <class T>
  void field(std::string_view key, T& value) {
    known_.add(key);
    const toml::node* n = lookup(table_, key);
    if (!n) return;
    consumed_.insert(n);
    const std::string err = read_value(*n, value);
    if (!err.empty()) ctx_.add(prefix_ + std::string(key), err + ctx_.where(*n));
  }
  template <class E>
  void table_array(std::string_view key, std::vector<E>& elements) {
    known_.add(key);
    const toml::node* n = lookup(table_, key);
    if (!n) return;
    consumed_.insert(n);
    read_table_array(*n, elements, prefix_ + std::string(key), ctx_);
  }
  /// Marks a node handled outside the visitor (the top-level `base`).
  void consume(const toml::node* n) { consumed_.insert(n); }
  /// Reports every node no field consumed; call after visit_fields().
  void report_unknown() const { report_unknown(table_, ""); }

 private:
  void report_unknown(const toml::table& table, const std::string& path) const {
    for (const auto& [k, node] : table) {
      if (consumed_.count(&node)) continue;
      const std::string key = path + std::string(k.str());
      if (known_.is_table(key)) {
        if (const auto* sub = node.as_table()) {
          report_unknown(*sub, key + ".");
        } else {
          ctx_.add(prefix_ + key, expected("a table", node) + ctx_.where(node));
        }
        continue;
      }
      ctx_.add(prefix_ + key, unknown_key_message(known_, key, prefix_) + ctx_.where(node));
    }
  }

  const toml::table& table_;
  std::string prefix_;
  Context& ctx_;
  KnownKeys known_;
  std::unordered_set<const toml::node*> consumed_;
};

template <class E>
void read_table_array(const toml::node& n, std::vector<E>& out, const std::string& path,
                      Context& ctx) {
  const auto* a = n.as_array();
  if (!a) {
    ctx.add(path, expected("an array of tables", n) + ctx.where(n));
    return;
  }
  if (std::string err = check_length(*a); !err.empty()) {
    ctx.add(path, err + ctx.where(n));
    return;
  }
  std::vector<E> result(a->size());
  for (std::size_t i = 0; i < a->size(); ++i) {
    const std::string element = path + "[" + std::to_string(i) + "]";
    const auto* table = (*a)[i].as_table();
    if (!table) {
      ctx.add(element, expected("a table", (*a)[i]) + ctx.where((*a)[i]));
      continue;
    }
    TableReader reader(*table, element + ".", ctx);
    visit_fields(result[i], reader);
    reader.report_unknown();
  }
  out = std::move(result);
}

// ---- input limits ----

/// Refuses over-large or over-nested input before toml++ sees it; true if it may be parsed.
bool check_limits(std::string_view text, const std::string& key, Context& ctx) {
  if (auto problem = toml_limit_problem(text, kMaxScenarioFileBytes)) {
    ctx.add(key, *problem);
    return false;
  }
  return true;
}

std::optional<toml::table> parse_toml(std::string_view text, const std::string& source,
                                      Context& ctx) {
  try {
    return toml::parse(text, std::string_view(source));
  } catch (const toml::parse_error& e) {
    const auto& at = e.source().begin;
    ctx.add("", "malformed TOML at line " + std::to_string(at.line) + ", column " +
                    std::to_string(at.column) + ": " + std::string(e.description()));
    return std::nullopt;
  }
}

/// The def a file starts from: ScenarioDef{} or, with `base = "paper"`, the paper scenario.
ScenarioDef base_def(const toml::node* base, Context& ctx) {
  if (!base) return ScenarioDef{};
  const auto* name = base->as_string();
  if (name && name->get() == "paper") return paper_scenario_def();
  ctx.add("base",
          "expected \"paper\" (or no base: start from the built-in defaults)" + ctx.where(*base));
  return ScenarioDef{};
}

// ---- --set ----

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r\n") - first + 1);
}

/// The right side of an assignment as a TOML value, or why it is not one.
struct SetValue {
  std::string_view raw;
  std::optional<toml::table> doc;  ///< holds the value under key "v"
  std::string error;
  const toml::node* node() const { return doc ? doc->get("v") : nullptr; }
};

SetValue parse_set_value(std::string_view raw) {
  SetValue value{raw, std::nullopt, ""};
  Context scratch;
  if (!check_limits(raw, "", scratch)) {
    value.error = scratch.problems.front().message;
    return value;
  }
  try {
    const std::string text = "v = " + std::string(raw);
    toml::table doc = toml::parse(std::string_view(text), std::string_view("--set"));
    if (doc.size() == 1 && doc.get("v"))
      value.doc = std::move(doc);
    else
      value.error = "expected a single TOML value";
  } catch (const toml::parse_error& e) {
    value.error = "not a TOML value: " + std::string(e.description());
  }
  return value;
}

/// Finds the field named by `target` (relative to the visited scope) and assigns the value.
class Setter {
 public:
  Setter(std::string_view target, std::string prefix, const SetValue& value, Context& ctx)
      : target_(target), prefix_(std::move(prefix)), value_(value), ctx_(ctx) {}

  template <class T>
  void field(std::string_view key, T& field_value) {
    known_.add(key);
    if (found_ || key != target_) return;
    found_ = true;
    assign(field_value);
  }
  template <class E>
  void table_array(std::string_view key, std::vector<E>& elements) {
    known_.add(key);
    if (found_ || !target_.starts_with(key)) return;
    const std::string_view rest = target_.substr(key.size());
    if (rest.empty()) {
      found_ = true;
      if (const toml::node* n = value_.node())
        read_table_array(*n, elements, path(), ctx_);
      else
        ctx_.add(path(), value_.error);
    } else if (rest.front() == '[') {
      found_ = true;
      set_element(key, rest, elements);
    }
  }

  bool found() const { return found_; }
  const KnownKeys& known() const { return known_; }

 private:
  std::string path() const { return prefix_ + std::string(target_); }

  void assign(std::string& s) {
    // Bare words are strings for string keys: --set policy.name=greedy.
    const toml::node* n = value_.node();
    if (n && n->is_string())
      s = n->as_string()->get();
    else
      s = std::string(value_.raw);
  }
  template <NamedEnum E>
  void assign(E& e) {
    // Bare words name a choice too: --set safety.barrier_solver=dense.
    const toml::node* n = value_.node();
    const std::string name = n && n->is_string() ? n->as_string()->get() : std::string(value_.raw);
    const std::string err = read_name(name, e);
    if (!err.empty()) ctx_.add(path(), err);
  }
  template <class T>
  void assign(T& field_value) {
    const toml::node* n = value_.node();
    if (!n) {
      ctx_.add(path(), value_.error);
      return;
    }
    const std::string err = read_value(*n, field_value);
    if (!err.empty()) ctx_.add(path(), err);
  }

  /// `rest` is "[i]" or "[i].key": one element, or one field of it; i == size appends.
  template <class E>
  void set_element(std::string_view key, std::string_view rest, std::vector<E>& elements) {
    const std::size_t close = rest.find(']');
    std::size_t index = 0;
    const char* digits_end = rest.data() + (close == std::string_view::npos ? 1 : close);
    const auto [end, ec] = std::from_chars(rest.data() + 1, digits_end, index);
    const std::string_view after =
        close == std::string_view::npos ? std::string_view{} : rest.substr(close + 1);
    if (close == std::string_view::npos || ec != std::errc{} || end != digits_end ||
        (!after.empty() && after.front() != '.')) {
      ctx_.add(path(),
               "expected " + std::string(key) + "[index] or " + std::string(key) + "[index].key");
      return;
    }
    if (index > elements.size()) {
      ctx_.add(path(), "index " + std::to_string(index) + " is out of range: the list has " +
                           std::to_string(elements.size()) + " elements (use index " +
                           std::to_string(elements.size()) + " to append)");
      return;
    }
    const bool appended = index == elements.size();
    if (appended) elements.emplace_back();
    const std::size_t before = ctx_.problems.size();
    const std::string element_prefix =
        prefix_ + std::string(key) + "[" + std::to_string(index) + "]";
    if (after.empty()) {
      set_whole_element(elements[index], element_prefix);
    } else {
      Setter inner(after.substr(1), element_prefix + ".", value_, ctx_);
      visit_fields(elements[index], inner);
      if (!inner.found())
        ctx_.add(path(), unknown_key_message(inner.known(), after.substr(1), element_prefix + "."));
    }
    // A failed assignment must not leave a half-made element behind.
    if (appended && ctx_.problems.size() != before) elements.pop_back();
  }

  template <class E>
  void set_whole_element(E& element, const std::string& element_path) {
    const toml::node* n = value_.node();
    const toml::table* table = n ? n->as_table() : nullptr;
    if (!table) {
      ctx_.add(element_path, n ? expected("an inline table", *n) : value_.error);
      return;
    }
    E fresh{};
    TableReader reader(*table, element_path + ".", ctx_);
    visit_fields(fresh, reader);
    reader.report_unknown();
    element = std::move(fresh);
  }

  std::string_view target_;
  std::string prefix_;
  const SetValue& value_;
  Context& ctx_;
  KnownKeys known_;
  bool found_ = false;
};

void apply_one(ScenarioDef& def, std::string_view assignment, Context& ctx) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string_view::npos) {
    ctx.add(std::string(trim(assignment)), "expected key=value");
    return;
  }
  const std::string_view key = trim(assignment.substr(0, eq));
  if (key.empty()) {
    ctx.add("", "missing key before '=' in \"" + std::string(assignment) + "\"");
    return;
  }
  const SetValue value = parse_set_value(trim(assignment.substr(eq + 1)));
  Setter setter(key, "", value, ctx);
  visit_fields(def, setter);
  if (setter.found()) return;
  if (setter.known().is_table(key))
    ctx.add(std::string(key), "names a table, not a value; set one of its keys");
  else
    ctx.add(std::string(key), unknown_key_message(setter.known(), key, ""));
}

// ---- writer ----

std::string format_double(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  std::array<char, 32> buf{};
  const auto result = std::to_chars(buf.data(), buf.data() + buf.size(), x);
  std::string s(buf.data(), result.ptr);
  // TOML reads "5" as an integer; keep floats recognisably floats.
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

std::string format_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
          static constexpr char kHex[] = "0123456789abcdef";
          const auto u = static_cast<unsigned char>(c);
          out += "\\u00";
          out += kHex[u >> 4];
          out += kHex[u & 0xF];
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string format_value(double x) {
  return format_double(x);
}
std::string format_value(std::int64_t x) {
  return std::to_string(x);
}
std::string format_value(std::uint64_t x) {
  return std::to_string(x);
}
std::string format_value(bool b) {
  return b ? "true" : "false";
}
std::string format_value(const std::string& s) {
  return format_string(s);
}
/// "[a, b, ...]" of already formatted parts (appends, avoiding GCC 12's -Wrestrict false alarm
/// on chains of std::string operator+).
std::string bracket(std::initializer_list<std::string> parts) {
  std::string out = "[";
  for (const std::string& p : parts) {
    if (out.size() > 1) out += ", ";
    out += p;
  }
  out += ']';
  return out;
}
template <NamedEnum E>
std::string format_value(E e) {
  return format_string(std::string(enum_name(e)));
}

std::string format_value(Vec2 v) {
  return bracket({format_double(v.x), format_double(v.y)});
}
std::string format_value(const Pose& p) {
  return bracket({format_double(p.x), format_double(p.y), format_double(p.theta)});
}
template <class T>
std::string format_value(const std::vector<T>& xs) {
  std::string out = "[";
  for (std::size_t i = 0; i < xs.size(); ++i) {
    if (i) out += ", ";
    out += format_value(xs[i]);
  }
  out += ']';
  return out;
}

/// `key = value` lines of one array element (element types have no nested arrays of tables).
struct LineWriter {
  std::string out;
  template <class T>
  void field(std::string_view key, const T& value) {
    out += std::string(key) + " = " + format_value(value) + "\n";
  }
  void field(std::string_view key, const std::optional<double>& value) {
    if (value) field(key, *value);  // unset override fields keep the default: leave them out
  }
};

/// Groups dotted keys into [section] tables, each followed by its arrays of tables.
class TomlWriter {
 public:
  template <class T>
  void field(std::string_view key, const T& value) {
    const auto [section, leaf] = split(key);
    LineWriter line;
    line.field(leaf, value);
    find(section).body += line.out;
  }
  template <class E>
  void table_array(std::string_view key, const std::vector<E>& elements) {
    const auto [section, leaf] = split(key);
    Section& s = find(section);
    // Written explicitly, so an empty list stays empty whatever the reader's base.
    if (elements.empty()) s.body += std::string(leaf) + " = []\n";
    for (const E& e : elements) {
      LineWriter lines;
      visit_fields(e, lines);
      s.arrays += "\n[[" + std::string(key) + "]]\n" + lines.out;
    }
  }
  std::string str() const {
    std::string out;
    for (const Section& s : sections_) {
      if (!s.name.empty()) out += "\n[" + s.name + "]\n";
      out += s.body + s.arrays;
    }
    return out;
  }

 private:
  struct Section {
    std::string name;
    std::string body;
    std::string arrays;
  };
  static std::pair<std::string_view, std::string_view> split(std::string_view key) {
    const std::size_t dot = key.rfind('.');
    if (dot == std::string_view::npos) return {{}, key};
    return {key.substr(0, dot), key.substr(dot + 1)};
  }
  Section& find(std::string_view name) {
    for (Section& s : sections_)
      if (s.name == name) return s;
    sections_.push_back({std::string(name), "", ""});
    return sections_.back();
  }
  // Top-level keys come first in fields.hpp, so the unnamed section is written first.
  std::vector<Section> sections_;
};

[[noreturn]] void throw_problems(Context& ctx) {
  throw InputError(std::move(ctx.problems));
}

}  // namespace

ScenarioDef parse_scenario_toml(std::string_view text, const std::string& source_name) {
  Context ctx{source_name, true, {}};
  if (!check_limits(text, "", ctx)) throw_problems(ctx);
  std::optional<toml::table> doc = parse_toml(text, source_name, ctx);
  if (!doc) throw_problems(ctx);
  const toml::node* base = doc->get("base");
  ScenarioDef def = base_def(base, ctx);
  TableReader reader(*doc, "", ctx);
  reader.consume(base);
  visit_fields(def, reader);
  reader.report_unknown();
  if (!ctx.problems.empty()) throw_problems(ctx);
  return def;
}

ScenarioDef load_scenario_file(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw InputError(path, "", "no such file");
  if (!std::filesystem::is_regular_file(status)) throw InputError(path, "", "not a regular file");
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxScenarioFileBytes)
    throw InputError(path, "",
                     "file is " + std::to_string(size) + " bytes; the limit is " +
                         std::to_string(kMaxScenarioFileBytes));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path, "", "read error");
  return parse_scenario_toml(text.str(), path);
}

void apply_override(ScenarioDef& def, std::string_view assignment) {
  Context ctx{std::string(kSetSource), false, {}};
  apply_one(def, assignment, ctx);
  if (!ctx.problems.empty()) throw_problems(ctx);
}

void apply_overrides(ScenarioDef& def, const std::vector<std::string>& assignments) {
  Context ctx{std::string(kSetSource), false, {}};
  for (const std::string& a : assignments) apply_one(def, a, ctx);
  if (!ctx.problems.empty()) throw_problems(ctx);
}

std::string to_toml(const ScenarioDef& def) {
  TomlWriter writer;
  visit_fields(def, writer);
  return "# endure scenario, canonical form (every key explicit; see scenarios/paper.toml)\n" +
         writer.str();
}

}  // namespace endure
