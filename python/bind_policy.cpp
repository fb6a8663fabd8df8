// Whole-world policies written in Python (endure.Policy, python/endure/_policy.py): a registered
// name whose factory asks Python for a policy object, and a C++ Policy that hands it the world
// as numpy arrays each iteration and turns the endure.Commands it returns into Commands.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>

#include "bindings.hpp"
#include "endure/motion/model.hpp"
#include "endure/policy/agent.hpp"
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

// model_dict with its arrays made read-only, so that agents can share it.
py::dict read_only_model_dict(const Scenario& scenario) {
  py::dict d = model_dict(scenario);
  for (const char* key : {"treasures_m", "treasure_values", "bins_m", "stations_m"})
    d[key].attr("setflags")(py::arg("write") = false);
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

// One robot's command from its fields, checked against the scenario and what the robot carries.
Command checked_command(std::size_t robot, std::uint8_t kind, std::int32_t target,
                        double charge_to_pct, Vec2 goal_m, const Scenario& scenario,
                        bool carrying) {
  const std::string who = "robot " + std::to_string(robot) + ": ";
  if (kind > static_cast<std::uint8_t>(Command::Kind::kRelease))
    throw py::value_error(who + "unknown command kind " + std::to_string(kind));
  Command c;
  c.kind = static_cast<Command::Kind>(kind);
  c.charge_to_pct = charge_to_pct;
  c.goal_m = goal_m;
  c.duration_iterations = c.kind == Command::Kind::kEscape ? target : 0;
  const std::size_t sites = scenario.def().sites.treasures.size();
  const std::size_t stations = scenario.def().sites.stations.size();
  if (c.kind == Command::Kind::kFetch) {
    if (target < 0 || static_cast<std::size_t>(target) >= sites)
      throw py::value_error(who + "fetch of treasure site " + std::to_string(target) +
                            ", which does not exist");
    if (carrying) throw py::value_error(who + "fetch while carrying a treasure");
    c.treasure = TreasureId{static_cast<std::size_t>(target)};
  }
  if (c.kind == Command::Kind::kCharge) {
    if (target < 0 || static_cast<std::size_t>(target) >= stations)
      throw py::value_error(who + "charge at station " + std::to_string(target) +
                            ", which does not exist");
    c.station = StationId{static_cast<std::size_t>(target)};
  }
  if (c.kind == Command::Kind::kWaitForStation && carrying)
    throw py::value_error(who + "wait for a station while carrying a treasure");
  return c;
}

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
  for (std::size_t i = 0; i < n; ++i)
    commands[i] = checked_command(i, kind.at(i), target.at(i), charge.at(i),
                                  {goal.data()[2 * i], goal.data()[2 * i + 1]}, scenario,
                                  world.robots.carrying[i].valid());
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

// What one agent may read, as a dict for endure.AgentView: its own robot, what it heard, its
// neighbours and the stations' service report.
py::dict agent_view_dict(const AgentView& v, double dt_s) {
  auto id = [](auto x) { return x.valid() ? static_cast<std::int32_t>(x.index()) : -1; };
  const std::size_t h = v.heard.size();
  auto about = array<std::int32_t>(h);
  auto stamp = array<std::int64_t>(h);
  py::array_t<double> position({static_cast<py::ssize_t>(h), py::ssize_t{2}});
  auto p = position.mutable_unchecked<2>();
  auto energy = array<double>(h);
  auto state = array<std::uint8_t>(h);
  auto claim = array<std::int32_t>(h);
  auto station = array<std::int32_t>(h);
  auto bid = array<double>(h);
  auto hops = array<std::int32_t>(h);
  for (std::size_t k = 0; k < h; ++k) {
    const RobotRecord& r = v.heard[k].record;
    about.mutable_at(k) = v.heard[k].about;
    stamp.mutable_at(k) = r.stamp;
    p(k, 0) = r.position_m.x;
    p(k, 1) = r.position_m.y;
    energy.mutable_at(k) = r.energy_pct;
    state.mutable_at(k) = static_cast<std::uint8_t>(r.state);
    claim.mutable_at(k) = id(r.claim);
    station.mutable_at(k) = id(r.station);
    bid.mutable_at(k) = r.bid_utility;
    hops.mutable_at(k) = r.hops;
  }
  auto neighbours = array<std::int32_t>(v.neighbours.size());
  std::copy(v.neighbours.begin(), v.neighbours.end(), neighbours.mutable_data());
  auto in_service = array<bool>(v.stations_in_service.size());
  for (std::size_t s = 0; s < v.stations_in_service.size(); ++s)
    in_service.mutable_at(s) = v.stations_in_service[s] != 0;
  const OwnRobot& own = v.own;
  py::dict d;
  d["robot"] = v.self;
  d["iteration"] = v.iteration;
  d["time_s"] = static_cast<double>(v.iteration) * dt_s;
  d["pose"] = py::make_tuple(own.pose.x, own.pose.y, own.pose.theta);
  d["energy_pct"] = own.energy_pct;
  d["state"] = static_cast<int>(own.state);
  d["task"] = static_cast<int>(own.task.kind);
  d["task_treasure"] = id(own.task.treasure);
  d["task_station"] = id(own.task.station);
  d["carrying"] = id(own.carrying);
  d["holds_pad"] = own.holds_pad;
  d["heard_about"] = about;
  d["heard_stamp"] = stamp;
  d["heard_position_m"] = position;
  d["heard_energy_pct"] = energy;
  d["heard_state"] = state;
  d["heard_claim"] = claim;
  d["heard_station"] = station;
  d["heard_bid_utility"] = bid;
  d["heard_hops"] = hops;
  d["neighbours"] = neighbours;
  d["stations_in_service"] = in_service;
  return d;
}

// An agent object from Python, one per robot, asked each iteration.
class PythonAgent final : public Agent {
 public:
  PythonAgent(py::object agent, py::dict model, const Scenario& scenario)
      : agent_(std::move(agent)), model_(std::move(model)), scenario_(scenario) {}
  ~PythonAgent() override {
    const py::gil_scoped_acquire gil;
    agent_.release().dec_ref();
    model_.release().dec_ref();
  }
  Command decide(const AgentView& view, RobotRecord& broadcast) override {
    const py::gil_scoped_acquire gil;
    py::dict fields = agent_view_dict(view, scenario_.def().dt_s);
    fields["model"] = model_;
    const auto out = agent_.attr("_act")(fields).cast<py::tuple>();
    const auto command = out[0].cast<py::tuple>();
    const auto claim = out[1].cast<std::int32_t>();
    if (claim >= 0) {
      if (static_cast<std::size_t>(claim) >= scenario_.def().sites.treasures.size())
        throw py::value_error("robot " + std::to_string(view.self) + ": claim of treasure site " +
                              std::to_string(claim) + ", which does not exist");
      broadcast.claim = TreasureId{static_cast<std::size_t>(claim)};
      broadcast.bid_utility = out[2].cast<double>();
    }
    return checked_command(view.self, command[0].cast<std::uint8_t>(),
                           command[1].cast<std::int32_t>(), command[2].cast<double>(),
                           {command[3].cast<double>(), command[4].cast<double>()}, scenario_,
                           view.own.carrying.valid());
  }

 private:
  py::object agent_;
  py::dict model_;
  const Scenario& scenario_;
};

// Registers the distributed policy `name`; each run asks make(name, robot) for each agent.
void register_python_agent_policy(const std::string& name, const std::string& description,
                                  const py::object& make) {
  auto* maker = new py::object(make);  // kept for the life of the process, as above
  // The agents of a run share one model dict (its arrays are read-only), built once per scenario;
  // the GIL guards the cache.
  struct ModelCache {
    std::uint64_t scenario_hash = 0;
    py::object model;
  };
  auto* cache = new ModelCache{};
  register_agent_policy(
      {name, description, PolicyKind::kDistributed, {}},
      [name, maker, cache](const PolicySetup& setup, std::size_t robot) -> std::unique_ptr<Agent> {
        const py::gil_scoped_acquire gil;
        const Scenario& scenario = setup.model.scenario();
        if (!cache->model || cache->scenario_hash != scenario.hash()) {
          cache->model = read_only_model_dict(scenario);
          cache->scenario_hash = scenario.hash();
        }
        return std::make_unique<PythonAgent>((*maker)(name, robot), cache->model.cast<py::dict>(),
                                             scenario);
      });
}

}  // namespace

void bind_policy(py::module_& m) {
  m.def("register_python_policy", &register_python_policy, py::arg("name"), py::arg("description"),
        py::arg("make"),
        "Adds `name` to the policy table; each run calls make(name) for its policy object.");
  m.def("register_python_agent_policy", &register_python_agent_policy, py::arg("name"),
        py::arg("description"), py::arg("make"),
        "Adds the distributed policy `name`; each run calls make(name, robot) per robot.");
}

}  // namespace endure::python
