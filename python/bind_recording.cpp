// endure.read_recording(): a recording file (io/recording.hpp) decoded by the C++ reader into
// numpy arrays, one per column over frames, plus its header and events.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "endure/io/recording.hpp"

namespace endure::python {

namespace {

std::string_view event_kind_name(RecordedEvent::Kind kind) {
  switch (kind) {
    case RecordedEvent::Kind::kDeath:
      return "death";
    case RecordedEvent::Kind::kPickup:
      return "pickup";
    case RecordedEvent::Kind::kDelivery:
      return "delivery";
    case RecordedEvent::Kind::kChargeStart:
      return "charge_start";
    case RecordedEvent::Kind::kChargeEnd:
      return "charge_end";
  }
  return "unknown";
}

/// A (frames, robots) array of `get(frame)[robot]` converted to T.
template <class T, class Get>
py::array_t<T> per_robot(const Recording& r, Get get) {
  const auto frames = static_cast<py::ssize_t>(r.frames.size());
  const auto robots = static_cast<py::ssize_t>(r.meta.robot_count());
  py::array_t<T> out({frames, robots});
  auto a = out.template mutable_unchecked<2>();
  for (py::ssize_t f = 0; f < frames; ++f) {
    const auto& column = get(r.frames[static_cast<std::size_t>(f)]);
    for (py::ssize_t i = 0; i < robots; ++i)
      a(f, i) = static_cast<T>(column[static_cast<std::size_t>(i)]);
  }
  return out;
}

/// A (frames,) array of `get(frame)`.
template <class T, class Get>
py::array_t<T> per_frame(const Recording& r, Get get) {
  py::array_t<T> out(static_cast<py::ssize_t>(r.frames.size()));
  auto a = out.template mutable_unchecked<1>();
  for (std::size_t f = 0; f < r.frames.size(); ++f)
    a(static_cast<py::ssize_t>(f)) = static_cast<T>(get(r.frames[f]));
  return out;
}

/// (frames, 3, robots) poses, the Robotarium's 3 x N layout per frame.
py::array_t<double> poses(const Recording& r) {
  const auto frames = static_cast<py::ssize_t>(r.frames.size());
  const auto robots = static_cast<py::ssize_t>(r.meta.robot_count());
  py::array_t<double> out({frames, py::ssize_t{3}, robots});
  auto a = out.mutable_unchecked<3>();
  for (py::ssize_t f = 0; f < frames; ++f)
    for (py::ssize_t i = 0; i < robots; ++i) {
      const Pose& p = r.frames[static_cast<std::size_t>(f)].pose[static_cast<std::size_t>(i)];
      a(f, 0, i) = p.x;
      a(f, 1, i) = p.y;
      a(f, 2, i) = p.theta;
    }
  return out;
}

py::array_t<bool> treasure_available(const Recording& r) {
  const auto frames = static_cast<py::ssize_t>(r.frames.size());
  const auto sites = static_cast<py::ssize_t>(r.meta.treasure_m.size());
  py::array_t<bool> out({frames, sites});
  auto a = out.mutable_unchecked<2>();
  for (py::ssize_t f = 0; f < frames; ++f)
    for (py::ssize_t j = 0; j < sites; ++j)
      a(f, j) =
          r.frames[static_cast<std::size_t>(f)].treasure_available[static_cast<std::size_t>(j)] !=
          0;
  return out;
}

py::list events(const Recording& r) {
  py::list out;
  for (std::size_t f = 0; f < r.frames.size(); ++f)
    for (const RecordedEvent& e : r.frames[f].events) {
      py::dict d;
      d["frame"] = f;
      d["iteration"] = e.iteration;
      d["kind"] = std::string(event_kind_name(e.kind));
      d["robot"] = e.robot;
      d["treasure"] = e.treasure;
      d["bin"] = e.bin;
      d["value"] = e.value;
      out.append(d);
    }
  return out;
}

py::list edges(const Recording& r) {
  py::list out;
  for (const RecordingFrame& frame : r.frames) {
    py::array_t<std::int32_t> e({static_cast<py::ssize_t>(frame.edges.size()), py::ssize_t{2}});
    auto a = e.mutable_unchecked<2>();
    for (std::size_t k = 0; k < frame.edges.size(); ++k) {
      a(static_cast<py::ssize_t>(k), 0) = frame.edges[k].first;
      a(static_cast<py::ssize_t>(k), 1) = frame.edges[k].second;
    }
    out.append(e);
  }
  return out;
}

py::list stations(const Recording& r) {
  py::list out;
  for (const RecordingFrame& frame : r.frames) {
    py::list per_frame_stations;
    for (const RecordedStation& s : frame.stations) {
      py::dict d;
      d["occupant"] = s.occupant;
      d["occupant_charging"] = s.occupant_charging;
      d["queue"] = s.queue;
      per_frame_stations.append(d);
    }
    out.append(per_frame_stations);
  }
  return out;
}

py::dict read(const py::object& path) {
  const Recording r = read_recording(path_of(path));
  py::dict d;
  d["meta"] = json_loads(recording_meta_json(r.meta));
  d["iteration"] = per_frame<std::int64_t>(r, [](const RecordingFrame& f) { return f.iteration; });
  d["poses"] = poses(r);
  d["energy_pct"] = per_robot<double>(
      r, [](const RecordingFrame& f) -> auto& { return f.energy_pct; });
  d["state"] = per_robot<std::uint8_t>(
      r, [](const RecordingFrame& f) -> auto& { return f.state; });
  d["task"] = per_robot<std::uint8_t>(
      r, [](const RecordingFrame& f) -> auto& { return f.task_kind; });
  d["task_target"] = per_robot<std::int32_t>(
      r, [](const RecordingFrame& f) -> auto& { return f.task_target; });
  d["carrying"] = per_robot<std::int32_t>(
      r, [](const RecordingFrame& f) -> auto& { return f.carrying; });
  d["alive"] = per_robot<bool>(
      r, [](const RecordingFrame& f) -> auto& { return f.alive; });
  d["treasure_available"] = treasure_available(r);
  d["treasures_delivered"] =
      per_frame<std::int64_t>(r, [](const RecordingFrame& f) { return f.treasures_delivered; });
  d["treasure_value_delivered"] =
      per_frame<double>(r, [](const RecordingFrame& f) { return f.treasure_value_delivered; });
  d["deaths"] = per_frame<std::int64_t>(r, [](const RecordingFrame& f) { return f.deaths; });
  d["events"] = events(r);
  d["edges"] = edges(r);
  d["stations"] = stations(r);
  return d;
}

}  // namespace

void bind_recording(py::module_& m) {
  m.def("read_recording_columns", &read, py::arg("path"),
        "Decodes a recording file into a dict of numpy arrays (see endure.read_recording).");
}

}  // namespace endure::python
