// endure.Simulation: a run stepped from Python, its per-robot columns as read-only numpy views
// of the world's own storage (no copies), its metrics as `endure run --json` gives them, and an
// optional recording.
#include <algorithm>
#include <cstddef>
#include <memory>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "endure/io/recording.hpp"
#include "endure/io/run_output.hpp"
#include "endure/metrics/run.hpp"
#include "endure/metrics/run_metrics.hpp"
#include "endure/sim/simulation.hpp"

namespace endure::python {

namespace {

// The views below read the world's columns in place: a pose is three packed doubles and a task
// begins with its kind, so poses are a (3, N) view with strides (8, 24) and task kinds a strided
// byte view.
static_assert(sizeof(Pose) == 3 * sizeof(double) && offsetof(Pose, y) == sizeof(double) &&
              offsetof(Pose, theta) == 2 * sizeof(double));
static_assert(sizeof(RobotState) == 1 && sizeof(Task::Kind) == 1 && sizeof(TreasureId) == 4 &&
              sizeof(StationId) == 4);
static_assert(sizeof(bool) == sizeof(std::uint8_t));

/// A run in progress: the simulation, the metrics `endure run` folds, an optional recorder.
class PySimulation {
 public:
  PySimulation(Scenario scenario, std::int64_t record_every)
      : sim_(scenario, scenario.def().policy.name, scenario.def().seed),
        metrics_(scenario.robot_count()) {
    if (record_every > 0)
      recorder_ = std::make_unique<RecordingWriter>(make_recording_meta(
          scenario, scenario.def().policy.name, scenario.def().seed, record_every));
  }

  // Exactly the loop of run_simulation(): step, fold the metrics, observe. Other Python threads
  // run meanwhile (the GIL is released) unless n is small, where releasing it would cost more
  // than the steps; between chunks of iterations Ctrl-C (a pending signal) stops it, after a
  // whole iteration, raising KeyboardInterrupt.
  void step(std::int64_t n) {
    constexpr std::int64_t kChunkIterations = 4096;
    constexpr std::int64_t kReleaseFromIterations = 16;
    for (std::int64_t done = 0; done < n;) {
      const std::int64_t chunk = std::min(kChunkIterations, n - done);
      if (chunk >= kReleaseFromIterations) {
        const py::gil_scoped_release release;
        steps(chunk);
      } else {
        steps(chunk);
      }
      done += chunk;
      if (done < n && PyErr_CheckSignals() != 0) throw py::error_already_set();
    }
  }

  std::string metrics_json() const { return summary_to_json(finish_summary(sim_, metrics_)); }

  void write_recording(const py::object& path) const {
    if (!recorder_)
      throw py::value_error("this Simulation is not recording: pass record_every=k to record");
    recorder_->write(path_of(path));
  }

  const Simulation& sim() const { return sim_; }

 private:
  void steps(std::int64_t n) {
    for (std::int64_t k = 0; k < n; ++k) {
      sim_.step();
      metrics_.record(sim_);
      if (recorder_) recorder_->observe(sim_);
    }
  }

  Simulation sim_;
  RunMetrics metrics_;
  std::unique_ptr<RecordingWriter> recorder_;
};

/// A read-only array over `data` that keeps `owner` (the Python Simulation) alive.
template <class T>
py::array view(const py::object& owner, const void* data, std::vector<py::ssize_t> shape,
               std::vector<py::ssize_t> strides) {
  py::array a(py::dtype::of<T>(), std::move(shape), std::move(strides), data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

const RobotColumns& robots(const py::object& self) {
  return self.cast<const PySimulation&>().sim().world().robots;
}

py::ssize_t robot_count(const py::object& self) {
  return static_cast<py::ssize_t>(robots(self).size());
}

py::array poses(const py::object& self) {
  return view<double>(self, robots(self).pose.data(), {3, robot_count(self)},
                      {sizeof(double), sizeof(Pose)});
}

template <class T, class Column>
py::array column(const py::object& self, const Column& c) {
  return view<T>(self, c.data(), {robot_count(self)}, {sizeof(typename Column::value_type)});
}

template <class T>
py::array task_field(const py::object& self, std::size_t offset) {
  const auto* base = reinterpret_cast<const unsigned char*>(robots(self).task.data());
  return view<T>(self, base + offset, {robot_count(self)}, {sizeof(Task)});
}

}  // namespace

void bind_simulation(py::module_& m) {
  py::class_<PySimulation>(m, "Simulation", R"(One run of a scenario, stepped from Python.

Simulation(scenario=None, policy="energy-aware", seed=1, overrides={}, record_every=None)
runs the scenario `endure run` would for the same arguments (scenario None is the embedded
paper scenario, a path is loaded as `endure run PATH`, or an endure.Scenario; policy None
or seed None keep the scenario's own). step(n) advances n iterations of 0.033 s.

The per-robot columns are read-only numpy views of the simulator's own memory, valid for
the Simulation's lifetime and updated in place by every step (copy one to keep it):
poses (3 x N float64, rows x, y, theta: the Robotarium's get_poses() layout), energy_pct,
state (uint8, an index into endure.ROBOT_STATES), task (uint8: 0 none, 1 treasure,
2 charge), task_treasure, task_station, carrying (int32, -1 for none) and alive (bool).

metrics() is the dict `endure.run()` returns for a run of this many iterations.
With record_every=k, every k-th iteration is recorded; write_recording(path) saves it
for `endure view` / `endure render` / endure.read_recording().)")
      .def(py::init([](const py::object& scenario, const std::string& policy, std::int64_t seed,
                       const py::object& overrides, std::int64_t record_every) {
             return std::make_unique<PySimulation>(
                 run_scenario(scenario, override_assignments(overrides), policy, seed, -1),
                 record_every);
           }),
           py::arg("scenario"), py::arg("policy"), py::arg("seed"), py::arg("overrides"),
           py::arg("record_every"))
      .def("step", &PySimulation::step, py::arg("n") = 1,
           "Advances n iterations (0.033 s each); Ctrl-C stops it between iterations.")
      .def_property_readonly(
          "iteration", [](const PySimulation& s) { return s.sim().world().iteration; },
          "Iterations run so far.")
      .def_property_readonly(
          "time_s",
          [](const PySimulation& s) {
            return static_cast<double>(s.sim().world().iteration) * s.sim().scenario().def().dt_s;
          },
          "Simulated time so far (s).")
      .def_property_readonly("robot_count", &robot_count, "Number of robots N.")
      .def_property_readonly(
          "scenario",
          [](const PySimulation& s) {
            return PyScenario{s.sim().scenario(), "<simulation scenario>"};
          },
          "The exact scenario run (policy and seed applied), as an endure.Scenario.")
      .def_property_readonly("poses", &poses,
                             "3 x N float64 view: x (m), y (m), theta (rad) per robot.")
      .def_property_readonly(
          "energy_pct",
          [](const py::object& self) { return column<double>(self, robots(self).energy_pct); },
          "Battery per robot (% of capacity), float64 view.")
      .def_property_readonly(
          "state",
          [](const py::object& self) { return column<std::uint8_t>(self, robots(self).state); },
          "State per robot (uint8 view; names in endure.ROBOT_STATES).")
      .def_property_readonly(
          "task",
          [](const py::object& self) {
            return task_field<std::uint8_t>(self, offsetof(Task, kind));
          },
          "Task kind per robot (uint8 view: 0 none, 1 treasure, 2 charge).")
      .def_property_readonly(
          "task_treasure",
          [](const py::object& self) {
            return task_field<std::int32_t>(self, offsetof(Task, treasure));
          },
          "Claimed treasure site per robot (int32 view, -1 for none).")
      .def_property_readonly(
          "task_station",
          [](const py::object& self) {
            return task_field<std::int32_t>(self, offsetof(Task, station));
          },
          "Station a charge task targets per robot (int32 view, -1 for none or not yet).")
      .def_property_readonly(
          "carrying",
          [](const py::object& self) { return column<std::int32_t>(self, robots(self).carrying); },
          "Treasure site of the carried item per robot (int32 view, -1 for none).")
      .def_property_readonly(
          "alive", [](const py::object& self) { return column<bool>(self, robots(self).alive); },
          "Alive per robot (bool view).")
      .def_property_readonly(
          "distance_m",
          [](const py::object& self) {
            const auto& s = self.cast<const PySimulation&>();
            return view<double>(self, s.sim().distance_m().data(), {robot_count(self)},
                                {sizeof(double)});
          },
          "Distance travelled per robot so far (m), float64 view.")
      .def_property_readonly(
          "treasures_delivered",
          [](const PySimulation& s) { return s.sim().world().treasures_delivered; },
          "Treasures delivered to bins so far.")
      .def_property_readonly(
          "treasure_value_delivered",
          [](const PySimulation& s) { return s.sim().world().treasure_value_delivered; },
          "Value of the treasures delivered so far.")
      .def("metrics_json", &PySimulation::metrics_json,
           "The summary so far as `endure run --json` text.")
      .def("write_recording", &PySimulation::write_recording, py::arg("path"),
           "Writes the recording so far to `path` (atomically).");
}

}  // namespace endure::python
