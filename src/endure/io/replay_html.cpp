#include "endure/io/replay_html.hpp"

#include <bit>
#include <cstdint>
#include <limits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "endure/core/errors.hpp"
#include "endure/io/atomic_file.hpp"
#include "endure/io/render.hpp"

namespace endure {

namespace {

// Little-endian byte column, the layout JavaScript typed arrays use on every current browser.
class Column {
 public:
  void u8(std::uint32_t v) { bytes_.push_back(static_cast<char>(v & 0xffU)); }
  void i16(std::int32_t v) { le(static_cast<std::uint16_t>(static_cast<std::int16_t>(v)), 2); }
  void u16(std::uint32_t v) { le(v, 2); }
  void i32(std::int64_t v) { le(static_cast<std::uint32_t>(static_cast<std::int32_t>(v)), 4); }
  void f32(double v) { le(std::bit_cast<std::uint32_t>(static_cast<float>(v)), 4); }
  const std::string& bytes() const { return bytes_; }

 private:
  void le(std::uint32_t v, int n) {
    for (int k = 0; k < n; ++k) bytes_.push_back(static_cast<char>((v >> (8 * k)) & 0xffU));
  }
  std::string bytes_;
};

std::string base64(const std::string& in) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  std::size_t k = 0;
  for (; k + 2 < in.size(); k += 3) {
    const std::uint32_t v =
        (static_cast<std::uint32_t>(static_cast<unsigned char>(in[k])) << 16) |
        (static_cast<std::uint32_t>(static_cast<unsigned char>(in[k + 1])) << 8) |
        static_cast<std::uint32_t>(static_cast<unsigned char>(in[k + 2]));
    out += kAlphabet[(v >> 18) & 63U];
    out += kAlphabet[(v >> 12) & 63U];
    out += kAlphabet[(v >> 6) & 63U];
    out += kAlphabet[v & 63U];
  }
  if (k < in.size()) {
    std::uint32_t v = static_cast<std::uint32_t>(static_cast<unsigned char>(in[k])) << 16;
    if (k + 1 < in.size())
      v |= static_cast<std::uint32_t>(static_cast<unsigned char>(in[k + 1])) << 8;
    out += kAlphabet[(v >> 18) & 63U];
    out += kAlphabet[(v >> 12) & 63U];
    out += k + 1 < in.size() ? kAlphabet[(v >> 6) & 63U] : '=';
    out += '=';
  }
  return out;
}

// JSON inside a <script> element must not contain "</" (it could close the element).
std::string script_safe(std::string json) {
  for (std::size_t at = json.find("</"); at != std::string::npos; at = json.find("</", at + 3))
    json.replace(at, 2, "<\\/");
  return json;
}

// The per-frame columns the viewer reads, each as one typed array.
struct Columns {
  Column iteration, pose, energy, state, alive, carrying, task_kind, task_target, available,
      edge_offset, edges, occupant, charging, queue_offset, queue, delivered, value, deaths;
};

Columns make_columns(const Recording& rec) {
  Columns c;
  std::int64_t edge_count = 0;
  std::int64_t queue_count = 0;
  c.edge_offset.i32(0);
  c.queue_offset.i32(0);
  for (const RecordingFrame& f : rec.frames) {
    if (f.iteration > std::numeric_limits<std::int32_t>::max())
      throw InputError("", "", "the viewer shows runs of at most 2^31 iterations");
    c.iteration.i32(f.iteration);
    for (std::size_t i = 0; i < f.pose.size(); ++i) {
      c.pose.f32(f.pose[i].x);
      c.pose.f32(f.pose[i].y);
      c.pose.f32(f.pose[i].theta);
      c.energy.f32(f.energy_pct[i]);
      c.state.u8(static_cast<std::uint32_t>(f.state[i]));
      c.alive.u8(f.alive[i]);
      c.carrying.i16(f.carrying[i]);
      c.task_kind.u8(static_cast<std::uint32_t>(f.task_kind[i]));
      c.task_target.i16(f.task_target[i]);
    }
    for (std::uint8_t a : f.treasure_available) c.available.u8(a);
    for (const auto& [a, b] : f.edges) {
      c.edges.u16(static_cast<std::uint32_t>(a));
      c.edges.u16(static_cast<std::uint32_t>(b));
    }
    edge_count += static_cast<std::int64_t>(f.edges.size());
    c.edge_offset.i32(edge_count);
    for (const RecordedStation& s : f.stations) {
      c.occupant.i16(s.occupant);
      c.charging.u8(s.occupant_charging ? 1 : 0);
      for (std::int32_t q : s.queue) c.queue.i16(q);
      queue_count += static_cast<std::int64_t>(s.queue.size());
      c.queue_offset.i32(queue_count);
    }
    c.delivered.i32(f.treasures_delivered);
    c.value.f32(f.treasure_value_delivered);
    c.deaths.i16(static_cast<std::int32_t>(f.deaths));
  }
  return c;
}

void append_field(std::string& out, std::string_view key, const Column& column) {
  out += fmt::format(",\n\"{}\":\"", key);
  out += base64(column.bytes());
  out += '"';
}

std::string data_script(const Recording& rec) {
  nlohmann::json names = nlohmann::json::array();
  nlohmann::json colors = nlohmann::json::array();
  for (std::size_t k = 0; k < kRobotStateCount; ++k) {
    names.push_back(std::string(to_string(static_cast<RobotState>(k))));
    colors.push_back(fmt::format("#{:06x}", state_color_rgb(static_cast<RobotState>(k))));
  }
  nlohmann::json events = nlohmann::json::array();
  for (const RecordingFrame& f : rec.frames)
    for (const RecordedEvent& e : f.events)
      events.push_back({e.iteration, static_cast<int>(e.kind), e.robot, e.value});
  const Columns c = make_columns(rec);
  std::string out =
      "window.ENDURE_DATA = {\n\"meta\":" + script_safe(recording_meta_json(rec.meta));
  out += fmt::format(",\n\"robots\":{},\n\"frames\":{}", rec.meta.robot_count(), rec.frames.size());
  out += ",\n\"state_names\":" + names.dump() + ",\n\"state_colors\":" + colors.dump();
  out += ",\n\"events\":" + events.dump();
  append_field(out, "iteration", c.iteration);
  append_field(out, "pose", c.pose);
  append_field(out, "energy", c.energy);
  append_field(out, "state", c.state);
  append_field(out, "alive", c.alive);
  append_field(out, "carrying", c.carrying);
  append_field(out, "task_kind", c.task_kind);
  append_field(out, "task_target", c.task_target);
  append_field(out, "treasure_available", c.available);
  append_field(out, "edge_offset", c.edge_offset);
  append_field(out, "edges", c.edges);
  append_field(out, "occupant", c.occupant);
  append_field(out, "occupant_charging", c.charging);
  append_field(out, "queue_offset", c.queue_offset);
  append_field(out, "queue", c.queue);
  append_field(out, "delivered", c.delivered);
  append_field(out, "value", c.value);
  append_field(out, "deaths", c.deaths);
  out += "\n};";
  return out;
}

}  // namespace

std::string replay_html(const Recording& recording) {
  if (recording.frames.empty()) throw InputError("", "", "the recording has no frames to replay");
  const std::string_view page = viewer_html_template();
  const std::size_t at = page.find(kViewerDataMarker);
  if (at == std::string_view::npos) throw std::logic_error("viewer template lost its data marker");
  std::string out(page.substr(0, at));
  out += data_script(recording);
  out += page.substr(at + kViewerDataMarker.size());
  return out;
}

void write_replay_html(const std::string& path, const Recording& recording) {
  write_file_atomically(path, replay_html(recording));
}

}  // namespace endure
