// Whole-world policies written in Python (endure.Policy, python/endure/_policy.py): a registered
// name whose factory asks Python for a policy object, and a C++ Policy that hands it the world
// as numpy arrays each iteration and turns the endure.Commands it returns into Commands.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>

#include "bindings.hpp"
#include "endure/motion/model.hpp"
#include "endure/policy/policy.hpp"
#include "endure/world/world_state.hpp"

namespace endure::python {
namespace {

template <class T>
py::array_t<T> array(std::size_t n) {
  return py::array_t<T>(static_cast<py::ssize_t>(n));
}

// The scenario's static part, once per policy: positions and values of sites, bins, stations.
py::dict model_dict(const Scenario& scenario) {
  const ScenarioDef& def = scenario.def();
  auto points = [](const auto& items) {
    py::array_t<double> a({static_cast<py::ssize_t>(items.size()), py::ssize_t{2}});
    auto m = a.mutable_unchecked<2>();
    for (std::size_t k = 0; k < items.size(); ++k) {
      m(k, 0) = items[k].position_m.x;
      m(k, 1) = items[k].position_m.y;
    }
    return a;
  };
  py::array_t<double> values = array<double>(def.sites.treasures.size());
  for (std::size_t j = 0; j < def.sites.treasures.size(); ++j)
    values.mutable_at(j) = def.sites.treasures[j].value;
  py::dict d;
  d["robots"] = scenario.robot_count();
  d["treasures_m"] = points(def.sites.treasures);
  d["treasure_values"] = values;
  d["bins_m"] = points(def.sites.bins);
  d["stations_m"] = points(def.sites.stations);
  d["arrival_radius_m"] = def.sites.arrival_radius_m;
  d["dt_s"] = def.dt_s;
  d["min_energy_pct"] = def.policy.min_energy_pct;
  d["comm_range_m"] = def.comms.comm_range_m;
  return d;
}

// The world now, copied into fresh arrays (a policy may keep them).
py::dict world_dict(const WorldState& w, double dt_s) {
  const RobotColumns& r = w.robots;
  const std::size_t n = r.size();
  py::array_t<double> poses({py::ssize_t{3}, static_cast<py::ssize_t>(n)});
  auto p = poses.mutable_unchecked<2>();
  auto energy = array<double>(n);
  auto state = array<std::uint8_t>(n);
  auto task = array<std::uint8_t>(n);
  auto task_treasure = array<std::int32_t>(n);
  auto task_station = array<std::int32_t>(n);
  auto carrying = array<std::int32_t>(n);
  auto alive = array<bool>(n);
  auto id = [](auto v) { return v.valid() ? static_cast<std::int32_t>(v.index()) : -1; };
  for (std::size_t i = 0; i < n; ++i) {
    p(0, i) = r.pose[i].x;
    p(1, i) = r.pose[i].y;
    p(2, i) = r.pose[i].theta;
    energy.mutable_at(i) = r.energy_pct[i];
    state.mutable_at(i) = static_cast<std::uint8_t>(r.state[i]);
    task.mutable_at(i) = static_cast<std::uint8_t>(r.task[i].kind);
    task_treasure.mutable_at(i) = id(r.task[i].treasure);
    task_station.mutable_at(i) = id(r.task[i].station);
    carrying.mutable_at(i) = id(r.carrying[i]);
    alive.mutable_at(i) = r.alive[i] != 0;
  }
  auto available = array<bool>(w.treasures.size());
  for (std::size_t j = 0; j < w.treasures.size(); ++j)
    available.mutable_at(j) = w.treasures[j].available;
  const std::size_t k = w.stations.size();
  auto occupant = array<std::int32_t>(k);
  auto queue = array<std::int32_t>(k);
  auto in_service = array<bool>(k);
  for (std::size_t s = 0; s < k; ++s) {
    occupant.mutable_at(s) = id(w.stations[s].occupant);
    queue.mutable_at(s) = static_cast<std::int32_t>(w.stations[s].queue.size());
    in_service.mutable_at(s) = w.stations[s].in_service;
  }
  py::dict d;
  d["iteration"] = w.iteration;
  d["time_s"] = static_cast<double>(w.iteration) * dt_s;
  d["poses"] = poses;
  d["energy_pct"] = energy;
  d["state"] = state;
  d["task"] = task;
  d["task_treasure"] = task_treasure;
  d["task_station"] = task_station;
  d["carrying"] = carrying;
  d["alive"] = alive;
  d["treasure_available"] = available;
  d["station_occupant"] = occupant;
  d["station_queue"] = queue;
  d["station_in_service"] = in_service;
  return d;
}

using Kinds = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>;
using Targets = py::array_t<std::int32_t, py::array::c_style | py::array::forcecast>;
using Reals = py::array_t<double, py::array::c_style | py::array::forcecast>;

// endure.Commands (kind, target, charge_to_pct, goal_m arrays) into `commands`, checked.
void read_commands(const py::handle& out, const Scenario& scenario, const WorldState& world,
                   std::vector<Command>& commands) {
  const std::size_t n = commands.size();
  const auto kind = out.attr("kind").cast<Kinds>();
  const auto target = out.attr("target").cast<Targets>();
  const auto charge = out.attr("charge_to_pct").cast<Reals>();
  const auto goal = out.attr("goal_m").cast<Reals>();
  if (static_cast<std::size_t>(kind.size()) != n || static_cast<std::size_t>(target.size()) != n ||
      static_cast<std::size_t>(charge.size()) != n ||
      static_cast<std::size_t>(goal.size()) != 2 * n)
    throw py::value_error("decide() must return endure.Commands for " + std::to_string(n) +
                          " robots");
  const std::size_t sites = scenario.def().sites.treasures.size();
  const std::size_t stations = scenario.def().sites.stations.size();
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = kind.at(i);
    const std::int32_t t = target.at(i);
    const std::string robot = "robot " + std::to_string(i) + ": ";
    if (k > static_cast<std::uint8_t>(Command::Kind::kRelease))
      throw py::value_error(robot + "unknown command kind " + std::to_string(k));
    Command c;
    c.kind = static_cast<Command::Kind>(k);
    c.charge_to_pct = charge.at(i);
    c.goal_m = {goal.data()[2 * i], goal.data()[2 * i + 1]};
    c.duration_iterations = c.kind == Command::Kind::kEscape ? t : 0;
    if (c.kind == Command::Kind::kFetch) {
      if (t < 0 || static_cast<std::size_t>(t) >= sites)
        throw py::value_error(robot + "fetch of treasure site " + std::to_string(t) +
                              ", which does not exist");
      if (world.robots.carrying[i].valid())
        throw py::value_error(robot + "fetch while carrying a treasure");
      c.treasure = TreasureId{static_cast<std::size_t>(t)};
    }
    if (c.kind == Command::Kind::kCharge) {
      if (t < 0 || static_cast<std::size_t>(t) >= stations)
        throw py::value_error(robot + "charge at station " + std::to_string(t) +
                              ", which does not exist");
      c.station = StationId{static_cast<std::size_t>(t)};
    }
    if (c.kind == Command::Kind::kWaitForStation && world.robots.carrying[i].valid())
      throw py::value_error(robot + "wait for a station while carrying a treasure");
    commands[i] = c;
  }
}

// A policy object from Python, asked each iteration.
class PythonPolicy final : public Policy {
 public:
  PythonPolicy(std::string name, py::object policy, const Scenario& scenario)
      : name_(std::move(name)),
        policy_(std::move(policy)),
        model_(model_dict(scenario)),
        scenario_(scenario) {}
  // The run may end with the GIL released: drop the references under it, leaving null ones.
  ~PythonPolicy() override {
    const py::gil_scoped_acquire gil;
    policy_.release().dec_ref();
    model_.release().dec_ref();
  }
  std::string_view name() const override { return name_; }
  void decide(const PolicyView& view, std::vector<Command>& commands) override {
    const py::gil_scoped_acquire gil;
    py::dict world = world_dict(view.world, scenario_.def().dt_s);
    world["model"] = model_;
    const py::object out = policy_.attr("_decide")(world);
    if (!out.is_none()) read_commands(out, scenario_, view.world, commands);
  }

 private:
  std::string name_;
  py::object policy_;
  py::dict model_;
  const Scenario& scenario_;
};

// Registers `name`; each run asks `make(name)` (endure._policy) for its policy object.
void register_python_policy(const std::string& name, const std::string& description,
                            const py::object& make) {
  // Kept for the life of the process: the table outlives the interpreter's objects.
  auto* maker = new py::object(make);
  register_policy({name, description, PolicyKind::kWholeWorld, {}},
                  [name, maker](const PolicySetup& setup) -> std::unique_ptr<Policy> {
                    const py::gil_scoped_acquire gil;
                    return std::make_unique<PythonPolicy>(name, (*maker)(name),
                                                          setup.model.scenario());
                  });
}

}  // namespace

void bind_policy(py::module_& m) {
  m.def("register_python_policy", &register_python_policy, py::arg("name"), py::arg("description"),
        py::arg("make"),
        "Adds `name` to the policy table; each run calls make(name) for its policy object.");
}

}  // namespace endure::python
