// m3po env list | info NAME | rollout NAME | render NAME: the environments of envs/ from the command line.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/cli.h"
#include "envs/mujoco_env.h"
#include "envs/registry.h"
#include "envs/render.h"
#include "common/number_format.h"
#include "common/text.h"

namespace m3po::apps {
namespace {

namespace e = m3po::envs;

const char* kUsage =
    "m3po env list\n"
    "       m3po env info NAME [--json]\n"
    "       m3po env rollout NAME [--policy random|zero] [--episodes N] [--seed S] [--json]\n"
    "       m3po env render NAME --out DIR [--policy random|zero] [--steps N] [--every K] [--seed S]\n"
    "                       [--width W] [--height H]";

std::string Num(double x) { return common::FormatNumber(x); }

// "[-1, 1]^6" when every entry shares the bounds, else one pair per entry.
std::string Bounds(const e::EnvSpec& s) {
  const bool uniform = (s.action_low.array() == s.action_low[0]).all() &&
                       (s.action_high.array() == s.action_high[0]).all();
  if (uniform) return "[" + Num(s.action_low[0]) + ", " + Num(s.action_high[0]) + "]^" + std::to_string(s.act_dim);
  std::string r;
  for (int i = 0; i < s.act_dim; ++i) {
    r += (i ? " " : "") + std::string("[") + Num(s.action_low[i]) + ", " + Num(s.action_high[i]) + "]";
  }
  return r;
}

// The rollout and render policies: "random" draws each entry uniformly within
// the bounds from rng, "zero" leaves the action at 0.
class Policy {
 public:
  Policy(const std::string& name, const e::EnvSpec& spec, uint64_t seed)
      : random_(name == "random"), spec_(spec), rng_(seed), action_(Eigen::VectorXd::Zero(spec.act_dim)) {
    if (name != "random" && name != "zero") {
      throw std::invalid_argument("--policy must be random or zero (got '" + name + "')");
    }
  }
  const Eigen::VectorXd& Act() {
    if (random_) {
      for (int i = 0; i < spec_.act_dim; ++i) {
        action_[i] = std::uniform_real_distribution<double>(spec_.action_low[i], spec_.action_high[i])(rng_);
      }
    }
    return action_;
  }

 private:
  bool random_;
  const e::EnvSpec& spec_;
  std::mt19937_64 rng_;
  Eigen::VectorXd action_;
};

const char* kPolicyHelp = "random (uniform within the action bounds) | zero";

std::string NameFrom(const po::variables_map& vm) {
  if (!vm.count("name")) throw std::invalid_argument("missing NAME (see `m3po env list`)");
  return vm["name"].as<std::string>();
}

int RunList(const Args& args) {
  if (!args.empty()) throw std::invalid_argument("env list takes no arguments (got '" + args[0] + "')");
  for (const std::string& n : e::EnvNames()) std::cout << n << "\n";
  return 0;
}

int RunInfo(const Args& args) {
  po::options_description desc("env info");
  desc.add_options()("name", po::value<std::string>(), "environment name")(
      "json", po::bool_switch(), "print one JSON object");
  po::positional_options_description pos;
  pos.add("name", 1);
  po::variables_map vm;
  if (!ParseOrHelp(args, desc, kUsage, vm, std::cout, &pos)) return 0;
  auto env = e::MakeEnv(NameFrom(vm));
  const e::EnvSpec& s = env->Spec();
  const auto* mj = dynamic_cast<const e::MujocoEnv*>(env.get());
  double total_mass = 0.0;
  if (mj) {
    for (int b = 0; b < mj->Model().nbody; ++b) total_mass += mj->Model().body_mass[b];
  }
  if (vm["json"].as<bool>()) {
    std::string deviations = "[";
    for (size_t i = 0; i < s.reference.deviations.size(); ++i) {
      deviations += (i ? "," : "") + common::QuoteJson(s.reference.deviations[i]);
    }
    deviations += "]";
    JsonObject j;
    j.Add("name", s.name).Add("obs_dim", s.obs_dim).Add("act_dim", s.act_dim).Add("action_bounds", Bounds(s))
        .Add("episode_steps", s.episode_steps).Add("timestep", s.timestep).Add("frame_skip", s.frame_skip)
        .Add("dt", s.dt).Add("task_process", s.task_process).Add("reference", s.reference.follows)
        .AddRaw("deviations", deviations).Add("model_error_resolution", s.model_error_resolution.s)
        .Add("model_error_resolution_per_std", s.model_error_resolution.per_std);
    if (mj) {
      j.Add("nq", mj->Model().nq).Add("nv", mj->Model().nv).Add("nu", mj->Model().nu)
          .Add("total_mass", total_mass);
    }
    std::cout << j.Str() << "\n";
    return 0;
  }
  std::cout << "env " << s.name << "\n"
            << "  observation dim   " << s.obs_dim << "\n"
            << "  action dim        " << s.act_dim << ", bounds " << Bounds(s) << " (outside: clipped)\n"
            << "  episode           " << s.episode_steps << " steps = " << Num(s.episode_steps * s.dt) << " s\n"
            << "  timestep          " << Num(s.timestep) << " s x frame skip " << s.frame_skip << " = dt "
            << Num(s.dt) << " s\n"
            << "  task process      " << s.task_process << "\n"
            << "  model errors      s = " << Num(s.model_error_resolution.s)
            << (s.model_error_resolution.per_std ? " x each output's std" : " in target units")
            << " (m3po train's eps-resolution auto)\n";
  if (mj) {
    std::cout << "  physics           MuJoCo, nq " << mj->Model().nq << ", nv " << mj->Model().nv << ", nu "
              << mj->Model().nu << ", total mass " << Num(total_mass) << " kg\n";
  } else {
    std::cout << "  physics           pure C++\n";
  }
  std::cout << "  reference         " << s.reference.follows << "\n";
  for (size_t i = 0; i < s.reference.deviations.size(); ++i) {
    std::cout << (i ? "                    " : "  deviations        ") << i + 1 << ". " << s.reference.deviations[i]
              << "\n";
  }
  return 0;
}

struct EpisodeSummary {
  int steps = 0;
  double ret = 0.0;
  std::string end;  // "terminated", "truncated" or "physics-error"
  std::string initial_task;
  std::vector<std::pair<int, std::string>> switches;  // (step, new task)
};

int RunRollout(const Args& args) {
  po::options_description desc("env rollout");
  desc.add_options()("name", po::value<std::string>(), "environment name")(
      "policy", po::value<std::string>()->default_value("random"), kPolicyHelp)(
      "episodes", po::value<int>()->default_value(1), "number of episodes, >= 1")(
      "seed", po::value<Seed>()->default_value(Seed{0}), "episode e resets with seed S + e; the random policy "
      "draws from its own generator seeded with S")(
      "json", po::bool_switch(), "print one JSON object");
  po::positional_options_description pos;
  pos.add("name", 1);
  po::variables_map vm;
  if (!ParseOrHelp(args, desc, kUsage, vm, std::cout, &pos)) return 0;
  const std::string policy = vm["policy"].as<std::string>();
  const int episodes = vm["episodes"].as<int>();
  if (episodes < 1) throw std::invalid_argument("--episodes must be >= 1 (got " + std::to_string(episodes) + ")");
  const uint64_t seed = vm["seed"].as<Seed>().value;
  auto env = e::MakeEnv(NameFrom(vm));
  const e::EnvSpec& s = env->Spec();

  Policy pi(policy, s, seed);
  std::vector<EpisodeSummary> out;
  for (int ep = 0; ep < episodes; ++ep) {
    EpisodeSummary sum;
    env->Reset(seed + static_cast<uint64_t>(ep));
    sum.initial_task = env->Task().description;
    for (;;) {
      const e::StepResult& r = env->Step(pi.Act());
      ++sum.steps;
      sum.ret += r.reward;
      if (r.task.switched) sum.switches.emplace_back(sum.steps, r.task.description);
      if (r.terminated || r.truncated) {
        sum.end = r.physics_error ? "physics-error" : r.terminated ? "terminated" : "truncated";
        break;
      }
    }
    out.push_back(sum);
  }

  if (vm["json"].as<bool>()) {
    std::ostringstream eps;
    eps << "[";
    for (size_t i = 0; i < out.size(); ++i) {
      std::ostringstream sw;
      sw << "[";
      for (size_t k = 0; k < out[i].switches.size(); ++k) {
        sw << (k ? "," : "") << "{\"step\":" << out[i].switches[k].first
           << ",\"task\":" << common::QuoteJson(out[i].switches[k].second) << "}";
      }
      sw << "]";
      JsonObject j;
      j.Add("episode", static_cast<int>(i)).Add("seed", static_cast<long>(seed + i)).Add("steps", out[i].steps)
          .Add("return", out[i].ret).Add("end", out[i].end).Add("initial_task", out[i].initial_task)
          .AddRaw("switches", sw.str());
      eps << (i ? "," : "") << j.Str();
    }
    eps << "]";
    JsonObject j;
    j.Add("env", s.name).Add("policy", policy).Add("seed", static_cast<long>(seed)).Add("episodes", episodes)
        .AddRaw("results", eps.str());
    std::cout << j.Str() << "\n";
    return 0;
  }
  std::cout << "env " << s.name << ", policy " << policy << ", episodes " << episodes << ", seed " << seed
            << " (episode e resets with seed " << seed << " + e)\n";
  std::printf("  %-8s %6s %14s  %-13s %s\n", "episode", "steps", "return", "end", "hidden task (step: switch)");
  for (size_t i = 0; i < out.size(); ++i) {
    std::printf("  %-8zu %6d %14.6g  %-13s %s\n", i, out[i].steps, out[i].ret, out[i].end.c_str(),
                out[i].initial_task.c_str());
    for (const auto& [step, task] : out[i].switches) std::printf("  %44s %d: %s\n", "", step, task.c_str());
  }
  return 0;
}

int RunRender(const Args& args) {
  po::options_description desc("env render");
  desc.add_options()("name", po::value<std::string>(), "environment name (a MuJoCo env)")(
      "out", po::value<std::string>(), "folder for the frames (created if missing): frame_00000.png, ...")(
      "policy", po::value<std::string>()->default_value("random"), kPolicyHelp)(
      "steps", po::value<int>()->default_value(200), "env steps to run, >= 1 (fewer if the episode ends)")(
      "every", po::value<int>()->default_value(1), "a frame every K env steps, >= 1 (and one of the reset state)")(
      "seed", po::value<Seed>()->default_value(Seed{0}), "reset seed; the random policy's generator is seeded with it")(
      "width", po::value<int>()->default_value(640), "frame width in pixels")(
      "height", po::value<int>()->default_value(480), "frame height in pixels");
  po::positional_options_description pos;
  pos.add("name", 1);
  po::variables_map vm;
  if (!ParseOrHelp(args, desc, kUsage, vm, std::cout, &pos)) return 0;
  if (!vm.count("out")) throw std::invalid_argument("missing --out DIR (the folder for the frames)");
  const int steps = vm["steps"].as<int>(), every = vm["every"].as<int>();
  if (steps < 1) throw std::invalid_argument("--steps must be >= 1 (got " + std::to_string(steps) + ")");
  if (every < 1) throw std::invalid_argument("--every must be >= 1 (got " + std::to_string(every) + ")");
  const uint64_t seed = vm["seed"].as<Seed>().value;
  e::RenderSettings rs;
  rs.width = vm["width"].as<int>();
  rs.height = vm["height"].as<int>();
  try {
    rs.Validate();
  } catch (const std::invalid_argument& ex) {
    throw std::invalid_argument(std::string("--width/--height: ") + ex.what());
  }
  auto env = e::MakeEnv(NameFrom(vm));
  auto* mj = dynamic_cast<e::MujocoEnv*>(env.get());
  if (!mj) throw std::invalid_argument("env render: '" + env->Spec().name + "' is not a MuJoCo env, nothing to draw");
  Policy pi(vm["policy"].as<std::string>(), env->Spec(), seed);
  const std::string dir = vm["out"].as<std::string>();
  std::filesystem::create_directories(dir);

  e::OffscreenRenderer renderer(mj->Model(), rs);
  std::vector<std::uint8_t> rgb;
  int frames = 0;
  const auto frame = [&] {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", frames++);
    renderer.Render(mj->Model(), mj->Data(), rgb);
    e::WritePng(dir + "/" + name, rs.width, rs.height, rgb);
  };
  env->Reset(seed);
  std::cout << "env " << env->Spec().name << ", policy " << vm["policy"].as<std::string>() << ", seed " << seed
            << ", a frame every " << every << " step(s)\n  step 0: " << env->Task().description << "\n";
  frame();
  int t = 0;
  std::string end = "running";
  while (t < steps) {
    const e::StepResult& r = env->Step(pi.Act());
    ++t;
    if (r.task.switched) std::cout << "  step " << t << ": " << r.task.description << "\n";
    if (t % every == 0) frame();
    if (r.terminated || r.truncated) {
      end = r.physics_error ? "physics-error" : r.terminated ? "terminated" : "truncated";
      break;
    }
  }
  std::cout << "wrote " << frames << " frames (" << rs.width << " x " << rs.height << ") of " << t
            << " steps to " << dir << "/ (episode " << end << ")\n";
  return 0;
}

}  // namespace

int RunEnv(const Args& args) {
  static const std::vector<Command> kActions = {
      {"list", "the environments' names", RunList},
      {"info", "one environment: its model, task distribution, reference and deviations", RunInfo},
      {"rollout", "episodes under a random or zero policy, with their returns", RunRollout},
      {"render", "an episode's frames as PNG files", RunRender},
  };
  return RunAction("env", kUsage, kActions, args);
}

}  // namespace m3po::apps
