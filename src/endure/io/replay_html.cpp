#include "endure/io/replay_html.hpp"

#include <bit>
#include <cstdint>
#include <functional>
#include <limits>
#include <string_view>
#include <utility>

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
  void release() { std::string{}.swap(bytes_); }

 private:
  void le(std::uint32_t v, int n) {
    for (int k = 0; k < n; ++k) bytes_.push_back(static_cast<char>((v >> (8 * k)) & 0xffU));
  }
  std::string bytes_;
};

// Standard base64 of `in`, appended to `out`.
void append_base64(std::string_view in, std::string& out) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  out.reserve(out.size() + (in.size() + 2) / 3 * 4);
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
}

std::string script_safe(std::string json) {
  for (std::size_t at = json.find("</"); at != std::string::npos; at = json.find("</", at + 3))
    json.replace(at, 2, "<\\/");
  return json;
}

/// Where the page goes: a string (replay_html) or a file written piece by piece.
using Sink = std::function<void(std::string_view)>;

/// The page's data, gathered one frame at a time: the columns and the events' JSON.
class PageData {
 public:
  PageData(const RecordingMeta& meta, std::string source)
      : meta_(meta), source_(std::move(source)) {
    c_.edge_offset.i32(0);
    c_.queue_offset.i32(0);
  }

  void add(const RecordingFrame& f) {
    if (f.iteration > std::numeric_limits<std::int32_t>::max())
      throw InputError(source_, "", "the viewer shows runs of at most 2^31 iterations");
    ++frames_;
    c_.iteration.i32(f.iteration);
    for (std::size_t i = 0; i < f.pose.size(); ++i) {
      c_.pose.f32(f.pose[i].x);
      c_.pose.f32(f.pose[i].y);
      c_.pose.f32(f.pose[i].theta);
      c_.energy.f32(f.energy_pct[i]);
      c_.state.u8(static_cast<std::uint32_t>(f.state[i]));
      c_.alive.u8(f.alive[i]);
      c_.carrying.i16(f.carrying[i]);
      c_.task_kind.u8(static_cast<std::uint32_t>(f.task_kind[i]));
      c_.task_target.i16(f.task_target[i]);
    }
    for (std::uint8_t a : f.treasure_available) c_.available.u8(a);
    for (const auto& [a, b] : f.edges) {
      c_.edges.u16(static_cast<std::uint32_t>(a));
      c_.edges.u16(static_cast<std::uint32_t>(b));
    }
    edge_count_ += static_cast<std::int64_t>(f.edges.size());
    c_.edge_offset.i32(edge_count_);
    for (const RecordedStation& st : f.stations) {
      c_.occupant.i16(st.occupant);
      c_.charging.u8(st.occupant_charging ? 1 : 0);
      for (std::int32_t q : st.queue) c_.queue.i16(q);
      queue_count_ += static_cast<std::int64_t>(st.queue.size());
      c_.queue_offset.i32(queue_count_);
    }
    c_.delivered.i32(f.treasures_delivered);
    c_.value.f32(f.treasure_value_delivered);
    c_.deaths.i16(static_cast<std::int32_t>(f.deaths));
    for (const RecordedEvent& e : f.events) {
      events_ += events_.empty() ? "" : ",";
      events_ += nlohmann::json{e.iteration, static_cast<int>(e.kind), e.robot, e.value}.dump();
    }
  }

  /// The whole page, the template around the data script; each column is freed once written.
  void write_page(const Sink& sink) {
    if (frames_ == 0) throw InputError(source_, "", "the recording has no frames to replay");
    const std::string_view page = viewer_html_template();
    const std::size_t at = page.find(kViewerDataMarker);
    if (at == std::string_view::npos)
      throw std::logic_error("viewer template lost its data marker");
    sink(page.substr(0, at));
    nlohmann::json names = nlohmann::json::array();
    nlohmann::json colors = nlohmann::json::array();
    for (std::size_t k = 0; k < kRobotStateCount; ++k) {
      names.push_back(std::string(to_string(static_cast<RobotState>(k))));
      colors.push_back(fmt::format("#{:06x}", state_color_rgb(static_cast<RobotState>(k))));
    }
    std::string head =
        "window.ENDURE_DATA = {\n\"meta\":" + script_safe(recording_meta_json(meta_));
    head += fmt::format(",\n\"robots\":{},\n\"frames\":{}", meta_.robot_count(), frames_);
    head += ",\n\"state_names\":" + names.dump() + ",\n\"state_colors\":" + colors.dump();
    head += ",\n\"events\":[" + events_ + "]";
    sink(head);
    std::string{}.swap(events_);
    const std::pair<std::string_view, Column*> fields[] = {{"iteration", &c_.iteration},
                                                           {"pose", &c_.pose},
                                                           {"energy", &c_.energy},
                                                           {"state", &c_.state},
                                                           {"alive", &c_.alive},
                                                           {"carrying", &c_.carrying},
                                                           {"task_kind", &c_.task_kind},
                                                           {"task_target", &c_.task_target},
                                                           {"treasure_available", &c_.available},
                                                           {"edge_offset", &c_.edge_offset},
                                                           {"edges", &c_.edges},
                                                           {"occupant", &c_.occupant},
                                                           {"occupant_charging", &c_.charging},
                                                           {"queue_offset", &c_.queue_offset},
                                                           {"queue", &c_.queue},
                                                           {"delivered", &c_.delivered},
                                                           {"value", &c_.value},
                                                           {"deaths", &c_.deaths}};
    for (const auto& [key, column] : fields) {
      sink(fmt::format(",\n\"{}\":\"", key));
      // 48 KiB of column at a time (a multiple of 3, so the pieces join into one base64 text).
      constexpr std::size_t kChunk = 3 * 16384;
      const std::string_view bytes = column->bytes();
      std::string text;
      for (std::size_t at_byte = 0; at_byte < bytes.size(); at_byte += kChunk) {
        text.clear();
        append_base64(bytes.substr(at_byte, kChunk), text);
        sink(text);
      }
      sink("\"");
      column->release();
    }
    sink("\n};");
    sink(page.substr(at + kViewerDataMarker.size()));
  }

 private:
  struct Columns {
    Column iteration, pose, energy, state, alive, carrying, task_kind, task_target, available,
        edge_offset, edges, occupant, charging, queue_offset, queue, delivered, value, deaths;
  };
  const RecordingMeta& meta_;
  std::string source_;
  Columns c_;
  std::size_t frames_ = 0;
  std::int64_t edge_count_ = 0;
  std::int64_t queue_count_ = 0;
  std::string events_;  ///< the events' JSON arrays, comma-separated
};

}  // namespace

std::string replay_html(const Recording& recording, const std::string& source) {
  PageData data(recording.meta, source);
  for (const RecordingFrame& f : recording.frames) data.add(f);
  std::string out;
  data.write_page([&out](std::string_view piece) { out += piece; });
  return out;
}

void write_replay_html(const std::string& path, const Recording& recording) {
  write_file_atomically(path, replay_html(recording));
}

ReplayPageSize write_replay_html_file(const std::string& recording_path,
                                      const std::string& html_path) {
  RecordingReader reader(recording_path);
  PageData data(reader.meta(), recording_path);
  ReplayPageSize size{0, reader.meta().robot_count()};
  for (RecordingFrame f; reader.next(f); ++size.frames) data.add(f);
  if (size.frames == 0)
    throw InputError(recording_path, "", "the recording has no frames to replay");
  AtomicFileWriter out(html_path);
  data.write_page([&out](std::string_view piece) { out.write(piece); });
  out.commit();
  return size;
}

}  // namespace endure
