// `--set KEY=VALUE` overrides of a ScenarioDef (scenario_toml.hpp): the value is parsed as TOML
// and the key found by walking visit_fields() (scenario/fields.hpp).
#include <algorithm>
#include <charconv>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "endure/io/scenario_toml.hpp"
#include "endure/io/scenario_toml_internal.hpp"

#include <toml++/toml.h>

namespace endure {
namespace {

using namespace scenario_toml_detail;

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

}  // namespace

using scenario_toml_detail::Context;
using scenario_toml_detail::kSetSource;
using scenario_toml_detail::throw_problems;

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

}  // namespace endure
