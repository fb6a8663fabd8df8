// Shared by the scenario TOML reader (scenario_toml.cpp), the `--set` overrides
// (scenario_toml_set.cpp) and the writer (scenario_toml_writer.cpp); not part of the library's
// interface. Reading is done by visitors over a toml::table: each field looks its key up,
// converts the node and marks it consumed; afterwards every unconsumed node is an unknown key.
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_set>
#include <utility>
#include <vector>

#include "endure/core/errors.hpp"
#include "endure/scenario/fields.hpp"

#include <toml++/toml.h>

namespace endure::scenario_toml_detail {

inline constexpr std::string_view kSetSource = "--set";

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

std::string_view type_name(const toml::node& n);
/// "expected WHAT, got TYPE".
std::string expected(std::string_view what, const toml::node& n);
/// A problem if the array is longer than the input limit allows, else empty.
std::string check_length(const toml::array& a);

// Node -> value conversions; each returns an error message, empty on success.
std::string read_value(const toml::node& n, double& out);
std::string read_value(const toml::node& n, std::int64_t& out);
std::string read_value(const toml::node& n, std::uint64_t& out);
std::string read_value(const toml::node& n, bool& out);
std::string read_value(const toml::node& n, std::string& out);
std::string read_value(const toml::node& n, std::optional<double>& out);
std::string read_value(const toml::node& n, Vec2& out);
std::string read_value(const toml::node& n, Pose& out);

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
  std::optional<std::string> closest(std::string_view key) const;

 private:
  std::vector<std::string> keys_;
  std::vector<std::string> tables_;
};

/// "unknown key", naming what replaced a retired key or the closest known one.
std::string unknown_key_message(const KnownKeys& known, std::string_view key,
                                std::string_view prefix);

/// The node at dotted `key` under `table`, or nullptr if absent (or a parent is not a table).
const toml::node* lookup(const toml::table& table, std::string_view key);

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

/// Refuses over-large or over-nested input before toml++ sees it; true if it may be parsed.
bool check_limits(std::string_view text, const std::string& key, Context& ctx);
std::optional<toml::table> parse_toml(std::string_view text, const std::string& source,
                                      Context& ctx);

[[noreturn]] void throw_problems(Context& ctx);

}  // namespace endure::scenario_toml_detail
