// The canonical scenario TOML writer (scenario_toml.hpp): every key explicit, in the order of
// visit_fields() (scenario/fields.hpp).
#include <charconv>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "endure/io/scenario_toml.hpp"
#include "endure/scenario/fields.hpp"

namespace endure {
namespace {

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

}  // namespace

std::string to_toml(const ScenarioDef& def) {
  TomlWriter writer;
  visit_fields(def, writer);
  return "# endure scenario, canonical form (every key explicit; see scenarios/paper.toml)\n" +
         writer.str();
}

}  // namespace endure
