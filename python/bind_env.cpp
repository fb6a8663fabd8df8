// endure._endure.VectorEnv: M worlds of a scenario stepped by task actions in C++ across the
// cores (env/foraging_env.hpp), with numpy arrays in and out. endure/env.py gives it the
// Gymnasium and PettingZoo shapes.
#include <pybind11/numpy.h>

#include "bindings.hpp"
#include "endure/env/foraging_env.hpp"

namespace endure::python {
namespace {

using Actions = py::array_t<std::int32_t, py::array::c_style | py::array::forcecast>;

template <class T>
std::span<T> span_of(py::array_t<T>& a) {
  return {a.mutable_data(), static_cast<std::size_t>(a.size())};
}

py::array_t<float> observation_array(const VectorEnv& env) {
  return py::array_t<float>({env.num_envs(), env.robot_count(), env.observation_size()});
}

py::array_t<float> reset(VectorEnv& env, std::uint64_t seed) {
  py::array_t<float> obs = observation_array(env);
  {
    py::gil_scoped_release unlocked;
    env.reset(seed);
  }
  env.observe(span_of(obs));
  return obs;
}

py::tuple step(VectorEnv& env, const Actions& actions) {
  const std::size_t m = env.num_envs();
  const std::size_t n = env.robot_count();
  if (actions.ndim() != 2 || static_cast<std::size_t>(actions.shape(0)) != m ||
      static_cast<std::size_t>(actions.shape(1)) != n)
    throw py::value_error("actions: expected an integer array shaped (num_envs, robots) = (" +
                          std::to_string(m) + ", " + std::to_string(n) + ")");
  py::array_t<float> obs = observation_array(env);
  py::array_t<float> reward({m, n});
  py::array_t<bool> dead({m, n});
  py::array_t<bool> done(m);
  py::array_t<bool> truncated(m);
  const std::span<const std::int32_t> a{actions.data(), m * n};
  // bool arrays are one byte each: the env writes 0/1 bytes into them.
  auto bytes = [](py::array_t<bool>& b) {
    return std::span<std::uint8_t>{reinterpret_cast<std::uint8_t*>(b.mutable_data()),
                                   static_cast<std::size_t>(b.size())};
  };
  {
    py::gil_scoped_release unlocked;
    env.step(a, span_of(obs), span_of(reward), bytes(dead), bytes(done), bytes(truncated));
  }
  return py::make_tuple(obs, reward, dead, done, truncated);
}

}  // namespace

void bind_env(py::module_& m) {
  py::class_<VectorEnv>(m, "VectorEnv", R"(M independent worlds stepped by task actions.

VectorEnv(scenario, overrides, num_envs, iterations_per_step, max_steps, death_penalty, threads,
seed, autoreset): see endure.env for the action and observation layouts. step(actions) takes
an int32 array (num_envs, robots) and returns (observations (M, N, D) float32, rewards (M, N)
float32, dead (M, N) bool, done (M,) bool, truncated (M,) bool); with autoreset a world whose
episode ended is reset in the same step, so its observation is the new episode's first.)")
      .def(
          py::init([](const py::object& scenario, const py::object& overrides, std::size_t num_envs,
                      std::int64_t iterations_per_step, std::int64_t max_steps,
                      double death_penalty, unsigned threads, std::int64_t seed, bool autoreset) {
            const Scenario s =
                run_scenario(scenario, override_assignments(overrides), "", seed, -1);
            return std::make_unique<VectorEnv>(
                s, num_envs, EnvOptions{iterations_per_step, max_steps, death_penalty}, threads,
                autoreset);
          }),
          py::arg("scenario"), py::arg("overrides"), py::arg("num_envs"),
          py::arg("iterations_per_step"), py::arg("max_steps"), py::arg("death_penalty"),
          py::arg("threads"), py::arg("seed"), py::arg("autoreset"))
      .def("reset", &reset, py::arg("seed"),
           "Fresh worlds: world m from seed + m. Returns the observations (M, N, D).")
      .def("step", &step, py::arg("actions"))
      .def_property_readonly("num_envs", &VectorEnv::num_envs)
      .def_property_readonly("robot_count", &VectorEnv::robot_count)
      .def_property_readonly("observation_size", &VectorEnv::observation_size)
      .def_property_readonly("action_count", [](const VectorEnv& e) { return e.actions().count(); })
      .def_property_readonly("sites", [](const VectorEnv& e) { return e.actions().sites; })
      .def_property_readonly("stations", [](const VectorEnv& e) { return e.actions().stations; })
      .def_property_readonly("threads", &VectorEnv::threads)
      .def_property_readonly("ignored_actions", &VectorEnv::ignored_actions,
                             "Actions ignored so far (a fetch while carrying, a dead robot's).");
}

}  // namespace endure::python
