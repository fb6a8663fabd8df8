// Sweep file reader (toml++). Nested tables under [grid] and [[runs]] flatten to dotted scenario
// keys (comms.comm_range_m = [...]); a quoted key ("policy.deadlock_avoidance") is taken as it
// is, which lets `policy = [...]` sit beside policy.* keys without a TOML table conflict.
#include "endure/io/sweep_toml.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "endure/core/errors.hpp"
#include "endure/io/toml_limits.hpp"

namespace endure {
namespace {

struct Problems {
  std::string file;
  std::vector<InputProblem> list;
  void add(std::string key, std::string message) {
    list.push_back({file, std::move(key), std::move(message)});
  }
};

std::string line_of(const toml::node& n) {
  return n.source().begin.line > 0 ? " (line " + std::to_string(n.source().begin.line) + ")" : "";
}

std::string quote_string(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

std::string quote_key(const std::string& k) {
  const bool bare = !k.empty() && std::all_of(k.begin(), k.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
  return bare ? k : quote_string(k);
}

/// A node as TOML value text for apply_override; empty if it cannot be one (a date).
std::string value_text(const toml::node& n) {
  if (const auto* s = n.as_string()) return quote_string(s->get());
  if (const auto* i = n.as_integer()) return std::to_string(i->get());
  if (const auto* b = n.as_boolean()) return b->get() ? "true" : "false";
  if (const auto* f = n.as_floating_point()) {
    // Shortest round-trip text, kept a float for TOML (a bare "2" would read as an integer).
    std::string t = fmt::format("{}", f->get());
    if (t.find_first_of(".eEn") == std::string::npos) t += ".0";
    return t;
  }
  if (const auto* a = n.as_array()) {
    std::string out = "[";
    for (std::size_t k = 0; k < a->size(); ++k) {
      const std::string v = value_text(*a->get(k));
      if (v.empty()) return "";
      out += (k > 0 ? ", " : "") + v;
    }
    return out + "]";
  }
  if (const auto* t = n.as_table()) {
    std::string out = "{";
    bool first = true;
    for (const auto& [key, value] : *t) {
      const std::string v = value_text(value);
      if (v.empty()) return "";
      out += (first ? "" : ", ") + quote_key(std::string(key.str())) + " = " + v;
      first = false;
    }
    return out + "}";
  }
  return "";
}

/// `policy` alone is short for policy.name.
std::string scenario_key(const std::string& key) {
  return key == "policy" ? "policy.name" : key;
}

/// Flattens nested tables into (dotted key, leaf node) pairs.
void flatten(const toml::table& t, const std::string& prefix,
             std::vector<std::pair<std::string, const toml::node*>>& out) {
  for (const auto& [key, value] : t) {
    const std::string k =
        prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
    if (const auto* sub = value.as_table())
      flatten(*sub, k, out);
    else
      out.emplace_back(k, &value);
  }
}

void read_seeds(const toml::node* n, SweepDef& def, Problems& p) {
  if (!n) {
    p.add("seeds", "missing: give a count (seeds = 10 means 1..10) or a list of seeds");
    return;
  }
  if (const auto* i = n->as_integer()) {
    if (i->get() < 1 || i->get() > 1'000'000) {
      p.add("seeds",
            "must be between 1 and 1000000, got " + std::to_string(i->get()) + line_of(*n));
      return;
    }
    for (std::int64_t s = 1; s <= i->get(); ++s) def.seeds.push_back(static_cast<std::uint64_t>(s));
    return;
  }
  const auto* a = n->as_array();
  if (!a || a->empty()) {
    p.add("seeds", "expected a positive integer or a non-empty array of seeds" + line_of(*n));
    return;
  }
  std::set<std::uint64_t> seen;  // not a linear search: a 1 MB file lists ~150,000 seeds
  for (std::size_t k = 0; k < a->size(); ++k) {
    const auto* i = a->get(k)->as_integer();
    if (!i || i->get() < 0) {
      p.add(fmt::format("seeds[{}]", k), "expected a non-negative integer" + line_of(*a->get(k)));
      continue;
    }
    const auto s = static_cast<std::uint64_t>(i->get());
    if (!seen.insert(s).second)
      p.add(fmt::format("seeds[{}]", k), fmt::format("seed {} is listed twice", s));
    def.seeds.push_back(s);
  }
}

void read_iterations(const toml::node* n, SweepDef& def, Problems& p) {
  if (!n) {
    p.add("iterations", "missing: give a run length in iterations (or a list of them)");
    return;
  }
  std::set<std::int64_t> seen;  // a length listed twice would run every point twice
  auto one = [&](const toml::node& v, const std::string& key) {
    const auto* i = v.as_integer();
    if (!i || i->get() < 0)
      p.add(key, "expected a non-negative integer (iterations of 0.033 s)" + line_of(v));
    else if (!seen.insert(i->get()).second)
      p.add(key, fmt::format("run length {} is listed twice", i->get()) + line_of(v));
    else
      def.iterations.push_back(i->get());
  };
  if (const auto* a = n->as_array()) {
    if (a->empty()) p.add("iterations", "empty list" + line_of(*n));
    for (std::size_t k = 0; k < a->size(); ++k) one(*a->get(k), fmt::format("iterations[{}]", k));
  } else {
    one(*n, "iterations");
  }
}

void read_grid(const toml::node* n, SweepDef& def, Problems& p) {
  if (!n) return;
  const auto* t = n->as_table();
  if (!t) {
    p.add("grid", "expected a table [grid] of key = [values]" + line_of(*n));
    return;
  }
  std::vector<std::pair<std::string, const toml::node*>> leaves;
  flatten(*t, "", leaves);
  for (const auto& [key, node] : leaves) {
    const std::string where = "grid." + key;
    const auto* a = node->as_array();
    if (!a || a->empty()) {
      p.add(where, "expected a non-empty array of values to sweep over" + line_of(*node));
      continue;
    }
    SweepAxis axis{scenario_key(key), {}};
    if (std::any_of(def.grid.begin(), def.grid.end(),
                    [&](const SweepAxis& g) { return g.key == axis.key; })) {
      p.add(where, "the key is swept twice (policy is short for policy.name)");
      continue;
    }
    std::set<std::string> seen;  // a value listed twice would run its points twice
    for (std::size_t k = 0; k < a->size(); ++k) {
      const std::string v = value_text(*a->get(k));
      if (v.empty())
        p.add(fmt::format("{}[{}]", where, k), "unsupported value (dates are not scenario values)");
      else if (!seen.insert(v).second)
        p.add(fmt::format("{}[{}]", where, k),
              "the value " + v + " is listed twice" + line_of(*a->get(k)));
      else
        axis.values.push_back(v);
    }
    def.grid.push_back(std::move(axis));
  }
}

void read_runs(const toml::node* n, SweepDef& def, Problems& p) {
  if (!n) return;
  const auto* a = n->as_array();
  if (!a || a->empty() || !a->is_array_of_tables()) {
    p.add("runs", "expected a non-empty array of tables [[runs]]" + line_of(*n));
    return;
  }
  for (std::size_t r = 0; r < a->size(); ++r) {
    const auto& t = *a->get(r)->as_table();
    SweepRunDef run;
    std::vector<std::pair<std::string, const toml::node*>> leaves;
    flatten(t, "", leaves);
    for (const auto& [key, node] : leaves) {
      const std::string where = fmt::format("runs[{}].{}", r, key);
      if (key == "name") {
        if (const auto* s = node->as_string())
          run.name = s->get();
        else
          p.add(where, "expected a string" + line_of(*node));
        continue;
      }
      const std::string v = value_text(*node);
      if (v.empty())
        p.add(where, "unsupported value (dates are not scenario values)");
      else
        run.overrides.push_back(scenario_key(key) + "=" + v);
    }
    def.runs.push_back(std::move(run));
  }
  std::set<std::string> names;
  for (std::size_t r = 0; r < def.runs.size(); ++r)
    if (!def.runs[r].name.empty() && !names.insert(def.runs[r].name).second)
      p.add(fmt::format("runs[{}].name", r), "\"" + def.runs[r].name + "\" is used twice");
}

void read_set(const toml::node* n, SweepDef& def, Problems& p) {
  if (!n) return;
  const auto* a = n->as_array();
  if (!a) {
    p.add("set", "expected an array of \"key=value\" strings" + line_of(*n));
    return;
  }
  for (std::size_t k = 0; k < a->size(); ++k) {
    const auto* s = a->get(k)->as_string();
    if (!s || s->get().find('=') == std::string::npos)
      p.add(fmt::format("set[{}]", k), "expected a \"key=value\" string");
    else
      def.set.push_back(s->get());
  }
}

/// Refuses sweeps too big to plan (sweep_toml.hpp: kMaxSweepRuns and the override bounds).
/// Counted in floating point so that a huge grid cannot overflow the check itself.
void check_size(const SweepDef& def, Problems& p) {
  double points = static_cast<double>(std::max<std::size_t>(def.runs.size(), 1));
  for (const SweepAxis& a : def.grid) points *= static_cast<double>(a.values.size());
  const double runs =
      points * static_cast<double>(def.seeds.size()) * static_cast<double>(def.iterations.size());
  std::size_t longest_entry = 0;
  for (const SweepRunDef& r : def.runs) longest_entry = std::max(longest_entry, r.overrides.size());
  const double keys = static_cast<double>(def.set.size() + longest_entry + def.grid.size());
  if (runs > static_cast<double>(kMaxSweepRuns))
    p.add("",
          fmt::format("the sweep expands to {:.0f} runs; the limit is {}", runs, kMaxSweepRuns));
  else if (points * keys > static_cast<double>(kMaxSweepPointOverrides))
    p.add("", fmt::format("the sweep has {:.0f} points of up to {:.0f} keys each ({:.0f} overrides "
                          "to check); the limit is {}",
                          points, keys, points * keys, kMaxSweepPointOverrides));
  else if (runs * keys > static_cast<double>(kMaxSweepRunOverrides))
    p.add("", fmt::format("the sweep has {:.0f} runs of up to {:.0f} keys each; the limit is {} "
                          "keys in all",
                          runs, keys, kMaxSweepRunOverrides));
}

}  // namespace

SweepDef parse_sweep_toml(std::string_view text, const std::string& source_name,
                          const std::string& base_dir) {
  Problems p{source_name, {}};
  if (auto problem = toml_limit_problem(text, kMaxSweepFileBytes))
    throw InputError(source_name, "", *problem);
  toml::table doc;
  try {
    doc = toml::parse(text, std::string_view(source_name));
  } catch (const toml::parse_error& e) {
    const auto& at = e.source().begin;
    throw InputError(source_name, "",
                     fmt::format("malformed TOML at line {}, column {}: {}", at.line, at.column,
                                 e.description()));
  }
  static const std::vector<std::string> kKeys = {"scenario",   "set",  "seeds",
                                                 "iterations", "grid", "runs"};
  for (const auto& [key, value] : doc)
    if (std::find(kKeys.begin(), kKeys.end(), std::string(key.str())) == kKeys.end())
      p.add(std::string(key.str()),
            "unknown key" + line_of(value) +
                "; expected one of scenario, set, seeds, iterations, grid, runs");

  SweepDef def;
  def.source = source_name;
  if (const toml::node* s = doc.get("scenario")) {
    if (const auto* str = s->as_string()) {
      const std::filesystem::path path(str->get());
      def.scenario_file = str->get() == "paper" ? ""
                          : path.is_absolute()  ? path.string()
                                                : (std::filesystem::path(base_dir) / path).string();
    } else {
      p.add("scenario",
            "expected a file name (relative to the sweep file) or \"paper\"" + line_of(*s));
    }
  }
  read_set(doc.get("set"), def, p);
  read_seeds(doc.get("seeds"), def, p);
  read_iterations(doc.get("iterations"), def, p);
  read_grid(doc.get("grid"), def, p);
  read_runs(doc.get("runs"), def, p);
  if (p.list.empty()) check_size(def, p);
  if (!p.list.empty()) throw InputError(std::move(p.list));
  return def;
}

SweepDef load_sweep_file(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw InputError(path, "", "no such file");
  if (std::filesystem::is_directory(status))
    throw InputError(path, "", "is a folder, not a sweep file");
  if (!std::filesystem::is_regular_file(status))
    throw InputError(path, "", "not a regular file (a device, FIFO or socket), not a sweep file");
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxSweepFileBytes)
    throw InputError(path, "",
                     fmt::format("file is {} bytes; the limit is {}", size, kMaxSweepFileBytes));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  const std::filesystem::path p(path);
  return parse_sweep_toml(text.str(), path, p.has_parent_path() ? p.parent_path().string() : ".");
}

}  // namespace endure
