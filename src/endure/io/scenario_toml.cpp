// Scenario TOML reader (toml++ 3.3), and the conversions and key checks it shares with the
// `--set` overrides (scenario_toml_set.cpp). The reader, `--set` and the writer
// (scenario_toml_writer.cpp) all walk the ScenarioDef through visit_fields()
// (scenario/fields.hpp), so none of them lists a key itself.
#include "endure/io/scenario_toml.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "endure/core/errors.hpp"
#include "endure/io/scenario_toml_internal.hpp"
#include "endure/io/toml_limits.hpp"
#include "endure/scenario/fields.hpp"

#include <toml++/toml.h>

namespace endure {
namespace scenario_toml_detail {
namespace {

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

}  // namespace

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

std::string read_value(const toml::node& n, std::optional<double>& out) {
  double x = 0.0;
  std::string err = read_value(n, x);
  if (err.empty()) out = x;
  return err;
}

/// A fixed-length array of numbers, e.g. [x, y] (shape names it in messages).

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

std::optional<std::string> KnownKeys::closest(std::string_view key) const {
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

[[noreturn]] void throw_problems(Context& ctx) {
  throw InputError(std::move(ctx.problems));
}

}  // namespace scenario_toml_detail

namespace {

using namespace scenario_toml_detail;

ScenarioDef base_def(const toml::node* base, Context& ctx) {
  if (!base) return ScenarioDef{};
  const auto* name = base->as_string();
  if (name && name->get() == "paper") return paper_scenario_def();
  ctx.add("base",
          "expected \"paper\" (or no base: start from the built-in defaults)" + ctx.where(*base));
  return ScenarioDef{};
}

}  // namespace

using scenario_toml_detail::Context;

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

}  // namespace endure
