#include "endure/io/recording.hpp"

#include <algorithm>
#include <bit>

#include <nlohmann/json.hpp>

#include "endure/core/errors.hpp"
#include "endure/io/atomic_file.hpp"
#include "endure/io/recording_internal.hpp"
#include "endure/scenario/scenario.hpp"
#include "endure/sim/simulation.hpp"

namespace endure {

using recording_detail::kMagicBytes;
using recording_detail::kMaxIndexCount;

namespace {

// Little-endian encoder, independent of the host's byte order.
class Encoder {
 public:
  explicit Encoder(std::string& out) : out_(out) {}
  void u8(std::uint8_t v) { out_.push_back(static_cast<char>(v)); }
  void u16(std::uint16_t v) { uint_le(v, 2); }
  void i16(std::int32_t v) { u16(static_cast<std::uint16_t>(static_cast<std::int16_t>(v))); }
  void u32(std::uint32_t v) { uint_le(v, 4); }
  void i64(std::int64_t v) { uint_le(static_cast<std::uint64_t>(v), 8); }
  void f32(double v) { u32(std::bit_cast<std::uint32_t>(static_cast<float>(v))); }
  void f64(double v) { uint_le(std::bit_cast<std::uint64_t>(v), 8); }
  void raw(std::string_view s) { out_.append(s); }

 private:
  void uint_le(std::uint64_t v, int n) {
    for (int k = 0; k < n; ++k) out_.push_back(static_cast<char>((v >> (8 * k)) & 0xffU));
  }
  std::string& out_;
};

nlohmann::json points_json(const std::vector<Vec2>& points) {
  nlohmann::json a = nlohmann::json::array();
  for (const Vec2& p : points) a.push_back({p.x, p.y});
  return a;
}

std::int32_t task_target_of(const Task& task) {
  switch (task.kind) {
    case Task::Kind::kTreasure:
      return task.treasure.value;
    case Task::Kind::kCharge:
      return task.station.value;
    case Task::Kind::kNone:
      break;
  }
  return -1;
}

void append_events(const StepEvents& ev, std::int64_t iteration, std::vector<RecordedEvent>& out) {
  using Kind = RecordedEvent::Kind;
  for (RobotId r : ev.deaths) out.push_back({Kind::kDeath, iteration, r.value, -1, -1, 0.0});
  for (RobotId r : ev.pickups) out.push_back({Kind::kPickup, iteration, r.value, -1, -1, 0.0});
  for (const Delivery& d : ev.deliveries)
    out.push_back(
        {Kind::kDelivery, iteration, d.robot.value, d.treasure.value, d.bin.value, d.value});
  for (RobotId r : ev.charge_starts)
    out.push_back({Kind::kChargeStart, iteration, r.value, -1, -1, 0.0});
  for (RobotId r : ev.charge_ends)
    out.push_back({Kind::kChargeEnd, iteration, r.value, -1, -1, 0.0});
}

void check_frame_shape(const RecordingMeta& meta, const RecordingFrame& f) {
  const std::size_t n = meta.robot_count();
  const bool ok = f.pose.size() == n && f.energy_pct.size() == n && f.state.size() == n &&
                  f.task_kind.size() == n && f.task_target.size() == n && f.carrying.size() == n &&
                  f.alive.size() == n && f.treasure_available.size() == meta.treasure_m.size() &&
                  f.stations.size() == meta.station_m.size();
  if (!ok) throw std::invalid_argument("recording frame does not match the header's sizes");
}

void encode_frame(const RecordingFrame& f, std::string& out) {
  std::string body;
  body.reserve(64 + f.pose.size() * 24 + f.edges.size() * 4 + f.events.size() * 19);
  Encoder e(body);
  e.i64(f.iteration);
  for (std::size_t i = 0; i < f.pose.size(); ++i) {
    e.f32(f.pose[i].x);
    e.f32(f.pose[i].y);
    e.f32(f.pose[i].theta);
    e.f32(f.energy_pct[i]);
    e.u8(static_cast<std::uint8_t>(f.state[i]));
    e.u8(static_cast<std::uint8_t>(f.task_kind[i]));
    e.i16(f.task_target[i]);
    e.i16(f.carrying[i]);
    e.u8(f.alive[i]);
  }
  for (std::uint8_t a : f.treasure_available) e.u8(a);
  for (const RecordedStation& s : f.stations) {
    e.i16(s.occupant);
    e.u8(s.occupant_charging ? 1 : 0);
    e.u16(static_cast<std::uint16_t>(s.queue.size()));
    for (std::int32_t r : s.queue) e.i16(r);
  }
  e.u32(static_cast<std::uint32_t>(f.edges.size()));
  for (const auto& [a, b] : f.edges) {
    e.u16(static_cast<std::uint16_t>(a));
    e.u16(static_cast<std::uint16_t>(b));
  }
  e.u32(static_cast<std::uint32_t>(f.events.size()));
  for (const RecordedEvent& ev : f.events) {
    e.u8(static_cast<std::uint8_t>(ev.kind));
    e.i64(ev.iteration);
    e.i16(ev.robot);
    e.i16(ev.treasure);
    e.i16(ev.bin);
    e.f32(ev.value);
  }
  e.i64(f.treasures_delivered);
  e.f64(f.treasure_value_delivered);
  e.u32(static_cast<std::uint32_t>(f.deaths));
  Encoder outer(out);
  outer.u32(static_cast<std::uint32_t>(body.size()));
  outer.raw(body);
}

}  // namespace

RecordingMeta make_recording_meta(const Scenario& scenario, std::string policy, std::uint64_t seed,
                                  std::int64_t record_every) {
  const ScenarioDef& def = scenario.def();
  RecordingMeta m;
  m.scenario_name = def.name;
  m.scenario_hash = scenario.hash_hex();
  m.policy = std::move(policy);
  m.seed = seed;
  m.dt_s = def.dt_s;
  m.record_every = std::max<std::int64_t>(1, record_every);
  m.iterations = def.iterations;
  m.x_min_m = def.arena.x_min_m;
  m.x_max_m = def.arena.x_max_m;
  m.y_min_m = def.arena.y_min_m;
  m.y_max_m = def.arena.y_max_m;
  m.arrival_radius_m = def.sites.arrival_radius_m;
  m.comm_range_m = def.comms.comm_range_m;
  m.min_energy_pct = def.policy.min_energy_pct;
  for (const TreasureDef& t : def.sites.treasures) {
    m.treasure_m.push_back(t.position_m);
    m.treasure_value.push_back(t.value);
  }
  for (const BinDef& b : def.sites.bins) m.bin_m.push_back(b.position_m);
  for (const StationDef& s : def.sites.stations) m.station_m.push_back(s.position_m);
  for (const DiscObstacleDef& d : def.obstacles.discs)
    m.disc_obstacles.emplace_back(d.center_m, d.radius_m);
  for (const PolygonObstacleDef& p : def.obstacles.polygons)
    m.polygon_obstacles.push_back(p.vertices_m);
  for (std::size_t i = 0; i < scenario.robot_count(); ++i)
    m.battery_capacity_pct.push_back(scenario.robot(i).battery_capacity_pct);
  return m;
}

RecordingFrame capture_frame(const Simulation& sim) {
  const WorldState& w = sim.world();
  const RobotColumns& r = w.robots;
  RecordingFrame f;
  f.iteration = w.iteration;
  f.pose = r.pose;
  f.energy_pct = r.energy_pct;
  f.state = r.state;
  f.alive = r.alive;
  f.task_kind.reserve(r.size());
  f.task_target.reserve(r.size());
  f.carrying.reserve(r.size());
  for (std::size_t i = 0; i < r.size(); ++i) {
    f.task_kind.push_back(r.task[i].kind);
    f.task_target.push_back(task_target_of(r.task[i]));
    f.carrying.push_back(r.carrying[i].value);
    if (r.alive[i] == 0) ++f.deaths;
  }
  for (const TreasureSiteState& t : w.treasures)
    f.treasure_available.push_back(t.available ? 1 : 0);
  for (const StationState& s : w.stations) {
    RecordedStation rs;
    rs.occupant = s.occupant.value;
    rs.occupant_charging = s.occupant_charging;
    for (RobotId q : s.queue) rs.queue.push_back(q.value);
    f.stations.push_back(std::move(rs));
  }
  const CommGraph& g = sim.graph();
  for (std::size_t i = 0; i + 1 < g.offsets.size(); ++i)
    for (std::int32_t j : g.neighbors_of(i))
      if (static_cast<std::size_t>(j) > i) f.edges.emplace_back(static_cast<std::int32_t>(i), j);
  append_events(sim.events(), w.iteration, f.events);
  f.treasures_delivered = w.treasures_delivered;
  f.treasure_value_delivered = w.treasure_value_delivered;
  return f;
}

RecordingWriter::RecordingWriter(RecordingMeta meta) : meta_(std::move(meta)) {
  if (meta_.robot_count() > kMaxIndexCount || meta_.treasure_m.size() > kMaxIndexCount ||
      meta_.station_m.size() > kMaxIndexCount || meta_.bin_m.size() > kMaxIndexCount)
    throw InputError("", "record", "recordings hold at most 32767 robots, sites and stations");
  meta_.record_every = std::max<std::int64_t>(1, meta_.record_every);
}

void RecordingWriter::observe(const Simulation& sim) {
  const std::int64_t iteration = sim.world().iteration;
  const bool take = !observed_first_ || iteration % meta_.record_every == 0;
  observed_first_ = true;
  if (!take) {
    // Events between frames are not lost: they ride along with the next frame.
    append_events(sim.events(), iteration, pending_events_);
    return;
  }
  RecordingFrame f = capture_frame(sim);
  if (!pending_events_.empty()) {
    pending_events_.insert(pending_events_.end(), f.events.begin(), f.events.end());
    f.events.swap(pending_events_);
    pending_events_.clear();
  }
  add_frame(f);
}

void RecordingWriter::add_frame(const RecordingFrame& frame) {
  check_frame_shape(meta_, frame);
  encode_frame(frame, body_);
  ++frame_count_;
}

std::string recording_meta_json(const RecordingMeta& m) {
  nlohmann::ordered_json j;
  j["format"] = "endure-recording";
  j["version"] = kRecordingVersion;
  j["scenario"] = m.scenario_name;
  j["scenario_hash"] = m.scenario_hash;
  j["policy"] = m.policy;
  j["seed"] = m.seed;
  j["dt_s"] = m.dt_s;
  j["record_every"] = m.record_every;
  j["iterations"] = m.iterations;
  j["arena"] = {{"x_min_m", m.x_min_m},
                {"x_max_m", m.x_max_m},
                {"y_min_m", m.y_min_m},
                {"y_max_m", m.y_max_m}};
  j["arrival_radius_m"] = m.arrival_radius_m;
  j["comm_range_m"] = m.comm_range_m;
  j["min_energy_pct"] = m.min_energy_pct;
  j["treasures_m"] = points_json(m.treasure_m);
  j["treasure_values"] = m.treasure_value;
  j["bins_m"] = points_json(m.bin_m);
  j["stations_m"] = points_json(m.station_m);
  nlohmann::json discs = nlohmann::json::array();
  for (const auto& [c, r] : m.disc_obstacles) discs.push_back({c.x, c.y, r});
  j["disc_obstacles"] = discs;
  nlohmann::json polys = nlohmann::json::array();
  for (const auto& p : m.polygon_obstacles) polys.push_back(points_json(p));
  j["polygon_obstacles"] = polys;
  j["battery_capacity_pct"] = m.battery_capacity_pct;
  return j.dump();
}

std::string RecordingWriter::bytes() const {
  const std::string meta = recording_meta_json(meta_);
  std::string out;
  out.reserve(kMagicBytes.size() + 20 + meta.size() + body_.size());
  Encoder e(out);
  e.raw(kMagicBytes);
  e.u32(kRecordingVersion);
  e.u32(static_cast<std::uint32_t>(meta.size()));
  e.raw(meta);
  e.u32(static_cast<std::uint32_t>(meta_.robot_count()));
  e.u32(static_cast<std::uint32_t>(meta_.treasure_m.size()));
  e.u32(static_cast<std::uint32_t>(meta_.station_m.size()));
  out += body_;
  return out;
}

void RecordingWriter::write(const std::string& path) const {
  write_file_atomically(path, bytes());
}

}  // namespace endure
