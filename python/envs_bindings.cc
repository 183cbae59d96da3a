// m3po.envs: the simulators of envs/ from Python, stepped as Gymnasium's API
// steps (reset returns (obs, info), step (obs, reward, terminated, truncated,
// info)), so that outside learners train on exactly the environments
// `m3po train` does. Seeding is explicit: reset takes the episode's seed, as
// envs::Env::Reset does, and the same seed and actions give the same bits.
// The GIL is held while an env steps: an Env is not thread-safe, and a step
// costs microseconds.
#include <pybind11/stl.h>

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "envs/env.h"
#include "envs/registry.h"
#include "python/bindings.h"
#include "python/convert.h"
#include "python/record.h"

namespace m3po::python {
namespace {

namespace en = m3po::envs;

py::dict TaskInfoDict(const en::TaskInfo& task) {
  py::dict info;
  info["task_id"] = task.id;
  info["task"] = task.description;
  info["switched"] = task.switched;
  return info;
}

py::tuple Reset(en::Env& env, uint64_t seed) {
  const Eigen::VectorXd obs = env.Reset(seed);
  return py::make_tuple(ToArray(obs), TaskInfoDict(env.Task()));
}

py::tuple Step(en::Env& env, const py::handle& action) {
  const Eigen::VectorXd a = Vector(action, "action");
  const en::StepResult& r = env.Step(a);
  py::dict info = TaskInfoDict(r.task);
  info["task_reward"] = r.task_reward;
  info["physics_error"] = r.physics_error;
  return py::make_tuple(ToArray(r.obs), r.reward, r.terminated, r.truncated, info);
}

bool IsTerminal(const en::Env& env, const py::handle& obs) {
  const Eigen::VectorXd o = Vector(obs, "obs");
  if (o.size() != env.Spec().obs_dim) {
    throw std::invalid_argument("obs has " + std::to_string(o.size()) + " entries, expected obs_dim = " +
                                std::to_string(env.Spec().obs_dim));
  }
  return env.IsTerminal(o);
}

py::bytes SaveState(const en::Env& env) {
  const std::vector<uint8_t> state = env.SaveState();
  return py::bytes(reinterpret_cast<const char*>(state.data()), state.size());
}

void RestoreState(en::Env& env, const py::bytes& state) {
  const std::string bytes = state;
  env.RestoreState(std::vector<uint8_t>(bytes.begin(), bytes.end()));
}

const char* kEnvDoc = R"(One m3po environment (envs::Env): a POMDP whose hidden task may change within an episode.

reset(seed) -> (obs, info) starts an episode; step(action) -> (obs, reward, terminated,
truncated, info) advances it, as Gymnasium's Env does. Actions are clipped to
[spec.action_low, spec.action_high]; a wrong length or a non-finite entry is a ValueError
naming it; stepping before reset or after the episode ended is a RuntimeError. info holds the
hidden task (task_id, task, switched), which an agent must not read, and for a step also
task_reward and physics_error (NaN or huge state: obs repeats the last finite one, reward 0,
terminated). Deterministic: the same seed and actions give bit-identical results, also after
save_state / restore_state. Not thread-safe: one Env per thread. docs/envs.md.)";

const char* kMakeDoc = R"(A new environment by its registry name (see names()), with its documented settings.

ValueError for an unknown name, listing the known ones; RuntimeError if a MuJoCo asset cannot
be loaded (the assets are read from $M3PO_ASSET_DIR, else the source tree the module was
built from).)";

const char* kNamesDoc = R"(Every registered environment name, in docs/envs.md's order.

The same list as `m3po env list`: point-mass, the paper's six MuJoCo meta-RL tasks (A.11)
and Gymnasium's halfcheetah (HalfCheetah-v4) and hopper (Hopper-v4).)";

}  // namespace

void BindEnvs(py::module_& m) {
  Record<en::EnvSpec>(m, "EnvSpec", "Static description of an environment (envs::EnvSpec).")
      .Field("name", &en::EnvSpec::name, "Registry name.")
      .Field("obs_dim", &en::EnvSpec::obs_dim, "Length of every observation.")
      .Field("act_dim", &en::EnvSpec::act_dim, "Length of every action.")
      .Property("action_low", [](const en::EnvSpec& s) { return ToArray(s.action_low); }, "(act_dim) lower bounds.",
                false)
      .Property("action_high", [](const en::EnvSpec& s) { return ToArray(s.action_high); },
                "(act_dim) upper bounds.", false)
      .Field("episode_steps", &en::EnvSpec::episode_steps, "An episode is truncated after this many steps.")
      .Field("dt", &en::EnvSpec::dt, "Simulated seconds per step (timestep * frame_skip).")
      .Field("frame_skip", &en::EnvSpec::frame_skip, "Physics steps per step.")
      .Field("timestep", &en::EnvSpec::timestep, "Seconds per physics step.")
      .Property("task_process", [](const en::EnvSpec& s) { return s.task_process; },
                "What the hidden task is and when it changes.", false)
      .Property("follows", [](const en::EnvSpec& s) { return s.reference.follows; },
                "The reference implementation this environment copies.", false)
      .Property("deviations", [](const en::EnvSpec& s) { return s.reference.deviations; },
                "Every remaining departure from it, one sentence each.", false)
      .Done();

  py::class_<en::Env>(m, "Env", kEnvDoc)
      .def_property_readonly("spec", &en::Env::Spec, py::return_value_policy::reference_internal,
                             "The environment's EnvSpec.")
      .def_property_readonly("step_count", &en::Env::StepCount, "Steps since the last reset.")
      .def_property_readonly("task", [](const en::Env& env) { return TaskInfoDict(env.Task()); },
                             "The hidden task the next step runs under unless it switches first (for logs).")
      .def("reset", &Reset, py::arg("seed"),
           "Starts an episode: seeds the env's generator with seed, draws the initial state and\n"
           "the hidden task. Returns (obs, info), obs a float64 array of obs_dim entries and\n"
           "info the task (task_id, task, switched).")
      .def("step", &Step, py::arg("action"),
           "Advances one step under action (act_dim numbers, clipped to the bounds). Returns\n"
           "(obs, reward, terminated, truncated, info): terminated by the env's own rule or a\n"
           "physics error, truncated after spec.episode_steps.")
      .def("is_terminal", &IsTerminal, py::arg("obs"),
           "The termination rule as a function of an observation alone (the one model\n"
           "rollouts apply); False for environments that never terminate. ValueError for an\n"
           "obs of another length.")
      .def("save_state", &SaveState,
           "Everything step depends on (physics, step count, task process, generator) as bytes;\n"
           "restore_state continues from them bit for bit.\n"
           "Use it to branch an episode: restore and step the same actions, get the same results.")
      .def("restore_state", &RestoreState, py::arg("state"),
           "Restores a save_state of the same environment. ValueError for another env's state or\n"
           "a truncated or corrupt one; the env must then be reset or restored from a good state\n"
           "before it steps again.");

  m.def("names", &en::EnvNames, kNamesDoc);
  m.def("make", &en::MakeEnv, py::arg("name"), kMakeDoc);
}

}  // namespace m3po::python
