// Recordings: a compact binary log of a run (poses, energy, state, carried treasure, claims,
// communication edges, events) taken every k-th iteration, for the replay viewer, frame
// rendering and video. The byte layout is documented in docs/recording-format.md.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "endure/core/vec2.hpp"
#include "endure/io/input_file.hpp"
#include "endure/world/world_state.hpp"

namespace endure {

class Scenario;
class Simulation;

/// File magic (8 bytes) and the format version this code writes and reads.
inline constexpr std::string_view kRecordingMagic = "ENDUREC\n";
inline constexpr std::uint32_t kRecordingVersion = 1;
/// Recordings above this size are refused before reading (input limits): decoded frames take
/// 2.5-4.4 times their encoded size (docs/reliability.md). 50 robots recorded every iteration
/// for 1,000,000 iterations (a 9-hour run) take about 1 GB.
inline constexpr std::uint64_t kMaxRecordingBytes = 2ull * 1024u * 1024u * 1024u;

/// The static part of a run, stored once in the header (as JSON): what never changes per frame.
struct RecordingMeta {
  std::string scenario_name;
  std::string scenario_hash;  ///< Scenario::hash_hex()
  std::string policy;
  std::uint64_t seed = 0;
  double dt_s = 0.033;            ///< seconds per iteration
  std::int64_t record_every = 1;  ///< a frame every k-th iteration (plus the first)
  std::int64_t iterations = 0;    ///< iterations the run was asked for
  double x_min_m = -1.6, x_max_m = 1.6, y_min_m = -1.0, y_max_m = 1.0;  ///< arena (m)
  double arrival_radius_m = 0.1;
  double comm_range_m = 1.0;
  double min_energy_pct = 20.0;  ///< E_min of the policy, drawn as a line on battery plots
  std::vector<Vec2> treasure_m;  ///< treasure site positions
  std::vector<double> treasure_value;
  std::vector<Vec2> bin_m;
  std::vector<Vec2> station_m;
  std::vector<std::pair<Vec2, double>> disc_obstacles;  ///< centre (m), radius (m)
  std::vector<std::vector<Vec2>> polygon_obstacles;     ///< vertices (m)
  std::vector<double> battery_capacity_pct;             ///< E_max per robot
  std::size_t robot_count() const { return battery_capacity_pct.size(); }
};

/// Something that happened between the previous frame and this one (world/events.hpp).
struct RecordedEvent {
  enum class Kind : std::uint8_t { kDeath, kPickup, kDelivery, kChargeStart, kChargeEnd };
  Kind kind = Kind::kDeath;
  std::int64_t iteration = 0;  ///< the iteration whose step produced it
  std::int32_t robot = -1;
  std::int32_t treasure = -1;  ///< kPickup, kDelivery
  std::int32_t bin = -1;       ///< kDelivery
  double value = 0.0;          ///< kDelivery: delivered value
};

/// A station's service state in a frame: who charges (or approaches the pad) and who queues.
struct RecordedStation {
  std::int32_t occupant = -1;
  bool occupant_charging = false;
  std::vector<std::int32_t> queue;  ///< robot indices, arrival order
};

/// One recorded iteration. Robot vectors are indexed by robot; poses and energy are stored as
/// float32, so they round-trip to float precision.
struct RecordingFrame {
  std::int64_t iteration = 0;  ///< world iteration after the step (1 = after the first step)
  std::vector<Pose> pose;
  std::vector<double> energy_pct;
  std::vector<RobotState> state;
  std::vector<Task::Kind> task_kind;
  std::vector<std::int32_t>
      task_target;                     ///< claimed treasure (kTreasure), station (kCharge), or -1
  std::vector<std::int32_t> carrying;  ///< treasure site of the carried item, or -1
  std::vector<std::uint8_t> alive;
  std::vector<std::uint8_t> treasure_available;  ///< per treasure site
  std::vector<RecordedStation> stations;
  std::vector<std::pair<std::int32_t, std::int32_t>> edges;  ///< comm edges (i < j)
  std::vector<RecordedEvent> events;                         ///< since the previous frame
  std::int64_t treasures_delivered = 0;                      ///< running totals
  double treasure_value_delivered = 0.0;
  std::int64_t deaths = 0;  ///< robots dead so far
};

struct Recording {
  RecordingMeta meta;
  std::vector<RecordingFrame> frames;
  /// The last frame at or before `iteration` (the first frame if none is); frames must be
  /// non-empty.
  std::size_t frame_at_iteration(std::int64_t iteration) const;
};

/// The header of a recording of `scenario` run by `policy` with `seed`, a frame every k-th.
RecordingMeta make_recording_meta(const Scenario& scenario, std::string policy, std::uint64_t seed,
                                  std::int64_t record_every);

/// A frame holding the current state of `sim` (events: only the last step's).
RecordingFrame capture_frame(const Simulation& sim);

/// Builds a recording while a run goes: call observe(sim) after every step (a StepObserver).
/// Keeps frames as encoded bytes (about 30 bytes per robot per frame for the paper scenario).
class RecordingWriter {
 public:
  explicit RecordingWriter(RecordingMeta meta);
  /// Records the first step and every iteration divisible by record_every; events of the
  /// steps in between are carried into the next frame.
  void observe(const Simulation& sim);
  /// Appends an already captured frame (its events included as they are).
  void add_frame(const RecordingFrame& frame);
  std::size_t frame_count() const { return frame_count_; }
  /// The whole file: header and frames.
  std::string bytes() const;
  /// Writes bytes() to `path` atomically (io/atomic_file.hpp).
  void write(const std::string& path) const;

 private:
  RecordingMeta meta_;
  std::string body_;
  std::size_t frame_count_ = 0;
  std::vector<RecordedEvent> pending_events_;
  bool observed_first_ = false;
};

/// Decodes a recording; throws InputError naming `source` if the bytes are not a valid
/// recording of this version (bad magic, truncated, inconsistent sizes, over 32767 robots or
/// sites, an empty arena, or an index naming a robot, site or station that does not exist), so
/// that readers of a Recording may index with what it holds.
Recording parse_recording(std::string_view bytes, const std::string& source = "recording");

/// Reads a recording file frame by frame, holding one frame at a time (the viewer's page is
/// built this way). Refuses anything but a regular file, and a file without the recording
/// signature after reading its first 16 bytes, with an InputError naming the file.
class RecordingReader {
 public:
  explicit RecordingReader(const std::string& path);
  const RecordingMeta& meta() const { return meta_; }
  /// The next frame into `frame`; false at the end of the file. InputError if invalid.
  bool next(RecordingFrame& frame);

 private:
  InputFile file_;
  RecordingMeta meta_;
  std::uint64_t offset_ = 0;  ///< bytes read so far
};

/// Reads and decodes the whole recording file at `path` (InputError if unreadable or invalid).
Recording read_recording(const std::string& path);

/// The header as the JSON object stored in the file (also embedded in the HTML viewer).
std::string recording_meta_json(const RecordingMeta& meta);

}  // namespace endure
