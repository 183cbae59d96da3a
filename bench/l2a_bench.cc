// L2A timings at halfcheetah's sizes (|O| = 17, |A| = 6): one MPPI action
// (the inner step on the last M = 16 transitions, then N = 500 sequences
// over H = 15 steps through the adapted model) and one meta-gradient step
// (20 segments of M + K = 32 transitions, second and first order), for the
// model's default width and for the repository's 512 x 512. Then the same
// batched rollout and meta-step in PyTorch (bench/l2a_bench_torch.py, one
// thread) and the ratios. One core: Eigen without threads, torch with
// set_num_threads(1).
// Usage: l2a_bench [repeats]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include "agent/l2a_controller.h"
#include "agent/model/maml_network.h"
#include "bench/torch_script.h"

namespace {

using m3po::agent::HistoryWindows;
using m3po::agent::WindowLayout;
using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
// Process CPU time: on a shared, loaded machine wall time overstates the cost.
double CpuSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

struct Timing {
  double wall_ms = 0, cpu_ms = 0;  // Median wall time; mean CPU time.
};

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

constexpr int kObs = 17, kAct = 6, kPast = 16;

// One Act (adaptation + MPPI plan).
Timing TimeAction(const std::vector<int>& hidden, int repeats) {
  m3po::agent::L2aSettings s;
  s.model.hidden = hidden;
  const WindowLayout layout{kObs, kAct, kPast};
  const Eigen::VectorXd lo = Eigen::VectorXd::Constant(kAct, -1.0), hi = Eigen::VectorXd::Constant(kAct, 1.0);
  m3po::agent::L2aController c(s, layout, lo, hi, 1);
  std::mt19937_64 rng(2);
  std::normal_distribution<float> g;
  HistoryWindows w;
  w.Resize(layout, 1);
  Eigen::MatrixXf steps(kPast, layout.step_dim());
  for (int k = 0; k < steps.size(); ++k) steps.data()[k] = g(rng);
  w.SetRow(0, steps);
  Eigen::VectorXf obs = Eigen::VectorXf::NullaryExpr(kObs, [&] { return g(rng); }), action;
  Eigen::MatrixXf nominal;
  c.ResetNominal(&nominal);
  for (int i = 0; i < 3; ++i) c.Act(w, 0, obs, &nominal, rng, &action);  // warm-up
  std::vector<double> ms;
  const double cpu = CpuSeconds();
  for (int r = 0; r < repeats; ++r) {
    const auto t = Clock::now();
    c.Act(w, 0, obs, &nominal, rng, &action);
    ms.push_back(1e3 * Since(t));
  }
  return {Median(ms), 1e3 * (CpuSeconds() - cpu) / repeats};
}

// One meta-gradient over 20 segments (no optimiser step).
Timing TimeMetaStep(const std::vector<int>& hidden, bool first_order, int repeats) {
  std::vector<int> widths = {kObs + kAct};
  widths.insert(widths.end(), hidden.begin(), hidden.end());
  widths.push_back(kObs + 1);
  m3po::agent::MamlNetwork<float> net(widths, m3po::agent::nn::ActivationKind::kRelu);
  std::mt19937_64 rng(3);
  const m3po::agent::MamlParams<float> p = net.Initial(rng);
  m3po::agent::MamlParams<float> grad;
  grad.ZeroLike(p);
  std::normal_distribution<float> g;
  const auto random = [&](int r, int c) { return Eigen::MatrixXf::NullaryExpr(r, c, [&] { return g(rng); }).eval(); };
  const Eigen::MatrixXf x = random(2 * kPast, kObs + kAct), t = random(2 * kPast, kObs + 1);
  std::vector<double> ms;
  double cpu = 0;
  for (int r = 0; r < repeats + 2; ++r) {
    const auto t0 = Clock::now();
    const double c0 = CpuSeconds();
    for (int task = 0; task < 20; ++task)
      net.AccumulateMetaGradient(p, x.topRows(kPast), t.topRows(kPast), x.bottomRows(kPast), t.bottomRows(kPast),
                                 0.01f, first_order, 1.0f / 20, &grad);
    if (r >= 2) {
      ms.push_back(1e3 * Since(t0));
      cpu += 1e3 * (CpuSeconds() - c0) / repeats;
    }
  }
  return {Median(ms), cpu};
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(3, std::atoi(argv[1])) : 30;
  Eigen::setNbThreads(1);
  std::printf("l2a_bench: |O|=%d |A|=%d M=K=%d, MPPI N=500 H=15, meta-batch 20, one thread, Eigen %d.%d.%d, %s\n",
              kObs, kAct, kPast, EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION,
              Eigen::SimdInstructionSetsInUse());
  const m3po::agent::MamlSettings defaults;
  std::vector<std::pair<std::string, std::vector<int>>> widths = {{"default", defaults.hidden}, {"512x512", {512, 512}}};
  for (const auto& [name, hidden] : widths) {
    const int width = hidden[0];
    const Timing act = TimeAction(hidden, repeats);
    const Timing meta2 = TimeMetaStep(hidden, false, repeats / 3 + 1), meta1 = TimeMetaStep(hidden, true, repeats / 3 + 1);
    std::printf("  hidden %s (%d x %zu): MPPI action %.2f ms wall (%.2f ms CPU), meta-step second order %.2f ms wall "
                "(%.2f CPU), first order %.2f ms wall (%.2f CPU)\n",
                name.c_str(), width, hidden.size(), act.wall_ms, act.cpu_ms, meta2.wall_ms, meta2.cpu_ms,
                meta1.wall_ms, meta1.cpu_ms);
    const auto torch = m3po::bench::RunTorchScript(
        M3PO_L2A_BENCH_TORCH, {std::to_string(width), std::to_string(hidden.size()), std::to_string(repeats)});
    if (torch.count("mppi_action_ms") == 0) {
      std::printf("  torch unavailable\n");
      continue;
    }
    const double t_act = std::atof(torch.at("mppi_action_ms").c_str());
    const double t_act_cpu = std::atof(torch.at("mppi_action_cpu_ms").c_str());
    const double t_meta = std::atof(torch.at("meta_step_ms").c_str());
    const double t_meta_cpu = std::atof(torch.at("meta_step_cpu_ms").c_str());
    std::printf("  torch %s, 1 thread: MPPI action %.2f ms wall (%.2f CPU; torch/eigen %.2f x wall, %.2f x CPU), "
                "meta-step second order %.2f ms wall (%.2f CPU; torch/eigen %.2f x wall, %.2f x CPU)\n",
                torch.at("torch_version").c_str(), t_act, t_act_cpu, t_act / act.wall_ms, t_act_cpu / act.cpu_ms,
                t_meta, t_meta_cpu, t_meta / meta2.wall_ms, t_meta_cpu / meta2.cpu_ms);
  }
  return 0;
}
