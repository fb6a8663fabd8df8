// Reading recordings (recording.hpp): the header, frames one by one or all at once.
#include "endure/io/recording.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

#include <nlohmann/json.hpp>

#include "endure/core/errors.hpp"
#include "endure/io/recording_internal.hpp"

namespace endure {

using recording_detail::kMagicBytes;
using recording_detail::kMaxIndexCount;

namespace {

// Bounds-checked little-endian decoder; any overrun is an InputError naming the byte offset.
class Decoder {
 public:
  /// `base`: the offset of `bytes` in the file, for messages (a reader decodes piece by piece).
  Decoder(std::string_view bytes, const std::string& source, std::uint64_t base = 0)
      : bytes_(bytes), source_(source), base_(base) {}
  std::size_t offset() const { return pos_; }
  bool done() const { return pos_ == bytes_.size(); }
  std::uint8_t u8() { return static_cast<std::uint8_t>(uint_le(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(uint_le(2)); }
  std::int32_t i16() { return static_cast<std::int16_t>(u16()); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(uint_le(4)); }
  std::int64_t i64() { return static_cast<std::int64_t>(uint_le(8)); }
  double f32() { return static_cast<double>(std::bit_cast<float>(u32())); }
  double f64() { return std::bit_cast<double>(uint_le(8)); }
  std::string_view raw(std::size_t n) {
    need(n);
    const std::string_view s = bytes_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(source_, "",
                     "not a valid endure recording: " + what + " (at byte " +
                         std::to_string(base_ + pos_) + ")");
  }
  void need(std::size_t n) const {
    if (bytes_.size() - pos_ < n) fail("truncated");
  }

 private:
  std::uint64_t uint_le(int n) {
    need(static_cast<std::size_t>(n));
    std::uint64_t v = 0;
    for (int k = 0; k < n; ++k)
      v |= static_cast<std::uint64_t>(
               static_cast<unsigned char>(bytes_[pos_ + static_cast<std::size_t>(k)]))
           << (8 * k);
    pos_ += static_cast<std::size_t>(n);
    return v;
  }
  std::string_view bytes_;
  const std::string& source_;
  std::uint64_t base_ = 0;
  std::size_t pos_ = 0;
};

std::vector<Vec2> points_from_json(const nlohmann::json& a) {
  std::vector<Vec2> out;
  for (const auto& p : a) out.push_back(Vec2{p.at(0).get<double>(), p.at(1).get<double>()});
  return out;
}

RecordingMeta meta_from_json(const nlohmann::json& j) {
  RecordingMeta m;
  m.scenario_name = j.at("scenario").get<std::string>();
  m.scenario_hash = j.at("scenario_hash").get<std::string>();
  m.policy = j.at("policy").get<std::string>();
  m.seed = j.at("seed").get<std::uint64_t>();
  m.dt_s = j.at("dt_s").get<double>();
  m.record_every = j.at("record_every").get<std::int64_t>();
  m.iterations = j.at("iterations").get<std::int64_t>();
  const auto& arena = j.at("arena");
  m.x_min_m = arena.at("x_min_m").get<double>();
  m.x_max_m = arena.at("x_max_m").get<double>();
  m.y_min_m = arena.at("y_min_m").get<double>();
  m.y_max_m = arena.at("y_max_m").get<double>();
  m.arrival_radius_m = j.at("arrival_radius_m").get<double>();
  m.comm_range_m = j.at("comm_range_m").get<double>();
  m.min_energy_pct = j.at("min_energy_pct").get<double>();
  m.treasure_m = points_from_json(j.at("treasures_m"));
  m.treasure_value = j.at("treasure_values").get<std::vector<double>>();
  m.bin_m = points_from_json(j.at("bins_m"));
  m.station_m = points_from_json(j.at("stations_m"));
  for (const auto& d : j.at("disc_obstacles"))
    m.disc_obstacles.emplace_back(Vec2{d.at(0).get<double>(), d.at(1).get<double>()},
                                  d.at(2).get<double>());
  for (const auto& poly : j.at("polygon_obstacles"))
    m.polygon_obstacles.push_back(points_from_json(poly));
  m.battery_capacity_pct = j.at("battery_capacity_pct").get<std::vector<double>>();
  return m;
}

/// Fails unless -1 <= index < count (-1: none); `what` names the index in the message.
void check_index(const Decoder& d, std::int32_t index, std::size_t count, const char* what) {
  if (index < -1 || (index >= 0 && static_cast<std::size_t>(index) >= count))
    d.fail(std::string(what) + " " + std::to_string(index) + " out of range (there are " +
           std::to_string(count) + ")");
}

/// Bytes of the smallest frame of `meta` (no edges, events or queues): checked before any
/// allocation, so a header naming 30,000 robots cannot make tiny frames expensive.
std::size_t min_frame_bytes(const RecordingMeta& meta) {
  return 8 + 23 * meta.robot_count() + meta.treasure_m.size() + 5 * meta.station_m.size() + 4 + 4 +
         8 + 8 + 4;
}

RecordingFrame decode_frame(Decoder& d, const RecordingMeta& meta) {
  const std::size_t n = meta.robot_count();
  const std::uint32_t length = d.u32();
  d.need(length);
  if (length < min_frame_bytes(meta))
    d.fail("frame of " + std::to_string(length) + " bytes, shorter than the " +
           std::to_string(min_frame_bytes(meta)) + " its header's sizes need");
  const std::size_t end = d.offset() + length;
  RecordingFrame f;
  f.iteration = d.i64();
  f.pose.resize(n);
  f.energy_pct.resize(n);
  f.state.resize(n);
  f.task_kind.resize(n);
  f.task_target.resize(n);
  f.carrying.resize(n);
  f.alive.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    f.pose[i].x = d.f32();
    f.pose[i].y = d.f32();
    f.pose[i].theta = d.f32();
    f.energy_pct[i] = d.f32();
    if (!std::isfinite(f.pose[i].x) || !std::isfinite(f.pose[i].y) ||
        !std::isfinite(f.pose[i].theta) || !std::isfinite(f.energy_pct[i]))
      d.fail("robot " + std::to_string(i) + " of iteration " + std::to_string(f.iteration) +
             " has a pose or energy that is not a finite number");
    const std::uint8_t state = d.u8();
    if (state >= kRobotStateCount) d.fail("robot state out of range");
    f.state[i] = static_cast<RobotState>(state);
    const std::uint8_t kind = d.u8();
    if (kind > static_cast<std::uint8_t>(Task::Kind::kCharge)) d.fail("task kind out of range");
    f.task_kind[i] = static_cast<Task::Kind>(kind);
    f.task_target[i] = d.i16();
    const bool charging = f.task_kind[i] == Task::Kind::kCharge;
    check_index(d, f.task_target[i], charging ? meta.station_m.size() : meta.treasure_m.size(),
                charging ? "task target station" : "task target treasure");
    f.carrying[i] = d.i16();
    check_index(d, f.carrying[i], meta.treasure_m.size(), "carried treasure");
    f.alive[i] = d.u8();
  }
  f.treasure_available.resize(meta.treasure_m.size());
  for (auto& a : f.treasure_available) a = d.u8();
  f.stations.resize(meta.station_m.size());
  for (RecordedStation& s : f.stations) {
    s.occupant = d.i16();
    check_index(d, s.occupant, n, "station occupant robot");
    s.occupant_charging = d.u8() != 0;
    const std::uint16_t queued = d.u16();
    d.need(std::size_t{queued} * 2);
    s.queue.resize(queued);
    for (auto& r : s.queue) {
      r = d.i16();
      if (r < 0) d.fail("queued robot " + std::to_string(r) + " out of range");
      check_index(d, r, n, "queued robot");
    }
  }
  const std::uint32_t edges = d.u32();
  d.need(std::size_t{edges} * 4);
  f.edges.resize(edges);
  for (auto& [a, b] : f.edges) {
    a = d.u16();
    b = d.u16();
    if (static_cast<std::size_t>(a) >= n || static_cast<std::size_t>(b) >= n)
      d.fail("edge names a robot out of range");
  }
  const std::uint32_t events = d.u32();
  d.need(std::size_t{events} * 19);
  f.events.resize(events);
  for (RecordedEvent& ev : f.events) {
    const std::uint8_t kind = d.u8();
    if (kind > static_cast<std::uint8_t>(RecordedEvent::Kind::kChargeEnd))
      d.fail("event kind out of range");
    ev.kind = static_cast<RecordedEvent::Kind>(kind);
    ev.iteration = d.i64();
    ev.robot = d.i16();
    check_index(d, ev.robot, n, "event robot");
    ev.treasure = d.i16();
    check_index(d, ev.treasure, meta.treasure_m.size(), "event treasure");
    ev.bin = d.i16();
    check_index(d, ev.bin, meta.bin_m.size(), "event bin");
    ev.value = d.f32();
    if (!std::isfinite(ev.value)) d.fail("an event value is not a finite number");
  }
  f.treasures_delivered = d.i64();
  f.treasure_value_delivered = d.f64();
  if (!std::isfinite(f.treasure_value_delivered))
    d.fail("the delivered value is not a finite number");
  f.deaths = d.u32();
  if (d.offset() != end) d.fail("frame length does not match its contents");
  return f;
}

}  // namespace

std::size_t Recording::frame_at_iteration(std::int64_t iteration) const {
  const auto it =
      std::upper_bound(frames.begin(), frames.end(), iteration,
                       [](std::int64_t k, const RecordingFrame& f) { return k < f.iteration; });
  if (it == frames.begin()) return 0;
  return static_cast<std::size_t>(it - frames.begin()) - 1;
}

namespace {

/// Header values the readers divide by or index with; a problem, or empty.
std::string meta_problem(const RecordingMeta& m) {
  const auto counts = {m.robot_count(), m.treasure_m.size(), m.bin_m.size(), m.station_m.size()};
  if (std::max(counts) > kMaxIndexCount)
    return "over 32767 robots, sites or stations (indices are stored as int16)";
  if (!(m.x_min_m < m.x_max_m) || !(m.y_min_m < m.y_max_m) ||
      !std::isfinite(m.x_max_m - m.x_min_m) || !std::isfinite(m.y_max_m - m.y_min_m))
    return "the arena is empty or not finite";
  if (!(m.dt_s > 0.0) || !std::isfinite(m.dt_s)) return "dt_s must be a positive number";
  if (m.record_every < 1) return "record_every must be at least 1";
  std::vector<double> numbers{m.arrival_radius_m, m.comm_range_m, m.min_energy_pct};
  for (const auto* points : {&m.treasure_m, &m.bin_m, &m.station_m})
    for (const Vec2& p : *points) numbers.insert(numbers.end(), {p.x, p.y});
  for (const auto& [centre, radius] : m.disc_obstacles)
    numbers.insert(numbers.end(), {centre.x, centre.y, radius});
  for (const auto& polygon : m.polygon_obstacles)
    for (const Vec2& p : polygon) numbers.insert(numbers.end(), {p.x, p.y});
  numbers.insert(numbers.end(), m.treasure_value.begin(), m.treasure_value.end());
  numbers.insert(numbers.end(), m.battery_capacity_pct.begin(), m.battery_capacity_pct.end());
  for (double v : numbers)
    if (!std::isfinite(v)) return "a position, radius, value or capacity is not a finite number";
  return "";
}

}  // namespace

namespace {

/// Magic, version, header JSON and counts: the bytes before the first frame.
RecordingMeta decode_header(Decoder& d) {
  if (d.raw(kMagicBytes.size()) != kMagicBytes) d.fail("wrong magic bytes");
  const std::uint32_t version = d.u32();
  if (version != kRecordingVersion)
    d.fail("version " + std::to_string(version) + ", this endure reads version " +
           std::to_string(kRecordingVersion));
  const std::string_view meta_text = d.raw(d.u32());
  RecordingMeta meta;
  try {
    meta = meta_from_json(nlohmann::json::parse(meta_text));
  } catch (const nlohmann::json::exception& e) {
    d.fail(std::string("bad header: ") + e.what());
  }
  const std::uint32_t robots = d.u32();
  const std::uint32_t treasures = d.u32();
  const std::uint32_t stations = d.u32();
  if (robots != meta.robot_count() || treasures != meta.treasure_m.size() ||
      stations != meta.station_m.size() || meta.treasure_value.size() != treasures)
    d.fail("header counts disagree with the header JSON");
  if (const std::string problem = meta_problem(meta); !problem.empty())
    d.fail("bad header: " + problem);
  return meta;
}

std::uint32_t u32_le(std::string_view four) {
  std::uint32_t v = 0;
  for (int k = 0; k < 4; ++k)
    v |= static_cast<std::uint32_t>(static_cast<unsigned char>(four[static_cast<std::size_t>(k)]))
         << (8 * k);
  return v;
}

void refuse_oversized(std::uint64_t bytes, const std::string& source) {
  if (bytes > kMaxRecordingBytes)
    throw InputError(source, "",
                     "recording is " + std::to_string(bytes) + " bytes; the limit is " +
                         std::to_string(kMaxRecordingBytes));
}

}  // namespace

Recording parse_recording(std::string_view bytes, const std::string& source) {
  refuse_oversized(bytes.size(), source);
  Decoder d(bytes, source);
  if (bytes.substr(0, kMagicBytes.size()) != kMagicBytes) d.fail("wrong magic bytes");
  Recording rec;
  rec.meta = decode_header(d);
  while (!d.done()) rec.frames.push_back(decode_frame(d, rec.meta));
  return rec;
}

RecordingReader::RecordingReader(const std::string& path) : file_(path, "recording") {
  refuse_oversized(file_.size(), path);
  // The signature first: a file that is not a recording costs 8 bytes of reading.
  std::string head = file_.read_up_to(16);
  if (head.substr(0, kMagicBytes.size()) != kMagicBytes)
    throw InputError(path, "",
                     "not an endure recording (it does not start with the recording signature; "
                     "recordings are written by endure run --record)");
  Decoder(head, path).need(16);
  const std::uint32_t meta_bytes = u32_le(std::string_view(head).substr(12, 4));
  if (meta_bytes > file_.size() - head.size())
    Decoder(head, path, 16)
        .fail("header of " + std::to_string(meta_bytes) + " bytes, longer than the file");
  head += file_.read_up_to(std::size_t{meta_bytes} + 12);
  Decoder d(head, path);
  meta_ = decode_header(d);
  offset_ = head.size();
}

bool RecordingReader::next(RecordingFrame& frame) {
  std::string bytes = file_.read_up_to(4);
  if (bytes.empty()) return false;
  const std::uint32_t length = bytes.size() == 4 ? u32_le(bytes) : 0;
  const std::uint64_t left = file_.size() > offset_ + 4 ? file_.size() - offset_ - 4 : 0;
  if (bytes.size() < 4 || length > left) Decoder(bytes, file_.path(), offset_).fail("truncated");
  bytes += file_.read_up_to(length);
  Decoder d(bytes, file_.path(), offset_);
  frame = decode_frame(d, meta_);
  offset_ += bytes.size();
  return true;
}

Recording read_recording(const std::string& path) {
  RecordingReader reader(path);
  Recording rec;
  rec.meta = reader.meta();
  for (RecordingFrame f; reader.next(f);) rec.frames.push_back(std::move(f));
  return rec;
}

}  // namespace endure
