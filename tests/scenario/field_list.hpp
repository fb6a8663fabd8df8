// Test helpers over the fields.hpp visitor: every field of a def as (key path, exact text), so
// that two defs compare field by field with readable diffs, and a visitor that changes one field.
#pragma once

#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "endure/scenario/fields.hpp"

namespace endure::testing {

/// One (key path, value) row per field; doubles in hex-float form, so equal text = equal bits.
class FieldLister {
 public:
  explicit FieldLister(std::vector<std::pair<std::string, std::string>>& rows,
                       std::string prefix = "")
      : rows_(rows), prefix_(std::move(prefix)) {}

  template <class T>
  void field(std::string_view key, const T& value) {
    rows_.emplace_back(prefix_ + std::string(key), text(value));
  }
  template <class E>
  void table_array(std::string_view key, const std::vector<E>& elements) {
    rows_.emplace_back(prefix_ + std::string(key), std::to_string(elements.size()) + " elements");
    for (std::size_t i = 0; i < elements.size(); ++i) {
      FieldLister inner(rows_, prefix_ + std::string(key) + "[" + std::to_string(i) + "].");
      visit_fields(elements[i], inner);
    }
  }

 private:
  static std::string text(double x) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%a", x);
    return buf;
  }
  static std::string text(std::int64_t x) { return std::to_string(x); }
  static std::string text(std::uint64_t x) { return std::to_string(x) + "u"; }
  static std::string text(bool b) { return b ? "true" : "false"; }
  static std::string text(const std::string& s) { return "\"" + s + "\""; }
  // Appending, not operator+ chains: GCC 12 raises a false -Wrestrict on those.
  static std::string text(Vec2 v) {
    std::string out = "[";
    out += text(v.x);
    out += ", ";
    out += text(v.y);
    return out += "]";
  }
  static std::string text(const Pose& p) {
    std::string out = text(Vec2{p.x, p.y});
    out.pop_back();
    out += ", ";
    out += text(p.theta);
    return out += "]";
  }
  static std::string text(const std::optional<double>& x) { return x ? text(*x) : "unset"; }
  template <NamedEnum E>
  static std::string text(E e) {
    return "\"" + std::string(enum_name(e)) + "\"";
  }
  template <class T>
  static std::string text(const std::vector<T>& xs) {
    std::string out = "[";
    for (const auto& x : xs) {
      out += text(x);
      out += ";";
    }
    return out += "]";
  }

  std::vector<std::pair<std::string, std::string>>& rows_;
  std::string prefix_;
};

/// Every field of `def` as (key path, exact value text), in fields.hpp order.
inline std::vector<std::pair<std::string, std::string>> list_fields(const ScenarioDef& def) {
  std::vector<std::pair<std::string, std::string>> rows;
  FieldLister lister(rows);
  visit_fields(def, lister);
  return rows;
}

/// Changes field number `target` (in visiting order, counting each array of tables once and
/// each element field once) to a different value; with target < 0 changes every field.
/// `count` afterwards is the number of fields visited.
class FieldChanger {
 public:
  explicit FieldChanger(long target) : target_(target) {}
  long count = 0;
  std::string changed_key;

  template <class T>
  void field(std::string_view key, T& value) {
    if (hit(key)) change(value);
  }
  template <class E>
  void table_array(std::string_view key, std::vector<E>& elements) {
    const bool grow = hit(key);
    for (E& e : elements) visit_fields(e, *this);
    if (grow) elements.emplace_back();
  }

 private:
  bool hit(std::string_view key) {
    const bool h = target_ < 0 || count == target_;
    if (h && changed_key.empty()) changed_key = std::string(key);
    ++count;
    return h;
  }
  static void change(double& x) { x = x * 0.5 + 0.0625; }
  static void change(std::int64_t& x) { x += 3; }
  static void change(std::uint64_t& x) { x += 7; }
  static void change(bool& b) { b = !b; }
  static void change(std::string& s) { s += "-x"; }
  static void change(Vec2& v) { v.y += 0.03125; }
  static void change(Pose& p) { p.theta += 0.25; }
  static void change(std::optional<double>& x) { x = x ? *x + 1.0 : 0.75; }
  template <NamedEnum E>
  static void change(E& e) {  // the next choice
    const auto& values = EnumNames<E>::values;
    for (std::size_t k = 0; k < values.size(); ++k)
      if (values[k].first == e) {
        e = values[(k + 1) % values.size()].first;
        return;
      }
  }
  template <class T>
  static void change(std::vector<T>& xs) {
    if (xs.empty()) {
      xs.emplace_back();
    } else {
      change(xs.back());
    }
  }

  long target_;
};

/// An override of robot `robot` that sets nothing yet.
inline RobotOverrideDef override_for(std::int64_t robot) {
  RobotOverrideDef o;
  o.robot = robot;
  return o;
}

/// The paper def with every kind of element present (override with every key, initial poses,
/// a disc and a polygon, a robot failure and a station outage), so that visiting it reaches every
/// key in fields.hpp.
inline ScenarioDef rich_def() {
  ScenarioDef d = paper_scenario_def();
  d.robots.initial_poses = {
      {-1.0, 0.5, 0.1}, {-0.5, 0.5, 0.2}, {0.6, -0.2, -0.3}, {1.0, 0.5, 3.0}, {1.0, -0.5, -3.0}};
  RobotOverrideDef o;
  o.robot = 2;
  o.battery_capacity_pct = 80.0;
  o.initial_energy_pct = 70.0;
  o.max_speed_mps = 0.15;
  o.static_drain_pct = 0.05;
  o.move_drain_pct_per_m = 2.5;
  o.carry_drain_pct = 0.2;
  o.charge_pct = 1.0;
  d.robots.overrides = {o};
  d.obstacles.discs = {{{0.4, 0.4}, 0.15}};
  d.obstacles.polygons = {{{{-0.4, -0.45}, {0.4, -0.45}, {0.4, -0.35}, {-0.4, -0.35}}}};
  d.faults.robot_failures = {{3, 12.5}};
  d.faults.robot_failure_rate_per_s = 0.001;
  d.faults.station_outages = {{1, 20.0, 80.0}};
  return d;
}

}  // namespace endure::testing
