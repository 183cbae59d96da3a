// Network-core benchmarks against PyTorch in the same run (docs/performance.md):
//   1. train step of an MBPO-sized ensemble (B = 7, input 30, 4 x 200 swish,
//      output 36 = mean and log-std of 18, batch 256, Gaussian NLL, AdamW);
//   2. batch-1 forward of a policy-sized MLP (20 -> 256 -> 256 -> 12, ReLU);
//   3. train step of the meta-model at the paper's sizes (B = 7, GRU 5 over a
//      window of H = 16 steps of (o, a), then 2 x 400 swish, HalfCheetah
//      sizes obs 17, act 6, batch 256), with its achieved GFLOP/s next to the
//      machine's measured single-precision GEMM rate.
// Members run in parallel with OpenMP (one per thread). The PyTorch side is
// bench/nn_bench_torch.py, run through /usr/bin/python3 with OpenBLAS-OpenMP.
// Usage: nn_bench [threads=2] [repeats=15] [torch script path]
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "agent/nn/adam.h"
#include "agent/nn/gaussian_head.h"
#include "agent/nn/gru.h"
#include "agent/nn/mlp.h"
#include "bench/torch_script.h"

namespace nn = m3po::agent::nn;
using MatrixF = nn::Matrix<float>;

namespace {

int g_repeats = 15;

double MedianMicros(const std::function<void()>& fn, int calls, int warmup = 10) {
  for (int i = 0; i < warmup; ++i) fn();
  std::vector<double> per_call;
  for (int r = 0; r < g_repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < calls; ++i) fn();
    per_call.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() /
                       calls);
  }
  std::nth_element(per_call.begin(), per_call.begin() + per_call.size() / 2, per_call.end());
  return per_call[per_call.size() / 2];
}

MatrixF Random(int r, int c, std::mt19937_64& rng) {
  std::normal_distribution<float> g(0.f, 1.f);
  MatrixF m(r, c);
  for (Eigen::Index k = 0; k < m.size(); ++k) m.data()[k] = g(rng);
  return m;
}

// Forward GEMM FLOPs of an MLP on n rows.
double MlpFlops(int n, const std::vector<int>& sizes) {
  double f = 0;
  for (size_t i = 0; i + 1 < sizes.size(); ++i) f += 2.0 * n * sizes[i] * sizes[i + 1];
  return f;
}

struct MlpMember {
  MlpMember(const nn::MlpSettings& s, int d, std::mt19937_64& rng)
      : mlp(s, rng), head({d, 0.25, -5.0, true}) {
    params = mlp.Parameters("mlp/");
    head.AppendParameters("head/", &params);
    nn::AdamSettings a;
    a.weight_decay = 1e-4;
    adam = std::make_unique<nn::Adam<float>>(params, a);
  }
  nn::Mlp<float> mlp;
  nn::GaussianHead<float> head;
  nn::ParamList<float> params;
  std::unique_ptr<nn::Adam<float>> adam;
  MatrixF dmean, dlog_std;
};

double EnsembleStep(int threads) {
  const int b = 7, n = 256, in = 30, d = 18;
  std::mt19937_64 rng(1);
  std::vector<std::unique_ptr<MlpMember>> members;
  for (int i = 0; i < b; ++i)
    members.push_back(std::make_unique<MlpMember>(nn::MlpSettings{in, {200, 200, 200, 200}, 2 * d}, d, rng));
  const MatrixF x = Random(n, in, rng), y = Random(n, d, rng);
  return MedianMicros(
      [&] {
#pragma omp parallel for num_threads(threads) schedule(static)
        for (int i = 0; i < b; ++i) {
          MlpMember& m = *members[i];
          m.adam->ZeroGrad();
          m.head.Forward(m.mlp.Forward(x));
          nn::GaussianNll<float>(m.head.mean(), m.head.log_std(), y, &m.dmean, &m.dlog_std);
          m.head.BoundPenalty(0.01f);
          m.mlp.BackwardParamsOnly(m.head.Backward(m.dmean, m.dlog_std));
          m.adam->Step();
        }
      },
      20);
}

// Acting uses the cache-free Mlp::Infer; the training path (Forward, which
// keeps the caches Backward needs) is timed too, for comparison.
struct PolicyTimes {
  double infer_us, forward_us;
};

PolicyTimes PolicyForward() {
  std::mt19937_64 rng(2);
  nn::Mlp<float> mlp({20, {256, 256}, 12, nn::ActivationKind::kRelu}, rng);
  nn::MlpWorkspace<float> ws;
  const MatrixF x = Random(1, 20, rng);
  float sink = 0;
  PolicyTimes t;
  t.infer_us = MedianMicros([&] { sink += mlp.Infer(x, &ws)(0, 0); }, 2000);
  t.forward_us = MedianMicros([&] { sink += mlp.Forward(x)(0, 0); }, 2000);
  if (sink == 12345.f) std::printf(" ");
  return t;
}

struct GruMember {
  GruMember(int feat, int units, int cur, int d, std::mt19937_64& rng)
      : gru(feat, units, rng), mlp({units + cur, {400, 400}, 2 * d}, rng), head({d, 0.25, -5.0, true}) {
    gru.AppendParameters("gru/", &params);
    mlp.AppendParameters("mlp/", &params);
    head.AppendParameters("head/", &params);
    nn::AdamSettings a;
    a.weight_decay = 1e-4;
    adam = std::make_unique<nn::Adam<float>>(params, a);
  }
  nn::Gru<float> gru;
  nn::Mlp<float> mlp;
  nn::GaussianHead<float> head;
  nn::ParamList<float> params;
  std::unique_ptr<nn::Adam<float>> adam;
  MatrixF ff, dmean, dlog_std;
};

constexpr int kObs = 17, kAct = 6, kHorizon = 16, kGru = 5, kBatch = 256, kMembers = 7;

double MetaModelFlopsPerStep() {
  const int f = kObs + kAct, d = 1 + kObs;
  const double gru_fwd = kHorizon * 2.0 * kBatch * (f * 3.0 * kGru + kGru * 3.0 * kGru);
  const double mlp_fwd = MlpFlops(kBatch, {kGru + f, 400, 400, 2 * d});
  // Backward of a GEMM layer costs two GEMMs of the forward's size (dW, dx).
  return kMembers * 3.0 * (gru_fwd + mlp_fwd);
}

double MetaModelStep(int threads) {
  const int f = kObs + kAct, d = 1 + kObs;
  std::mt19937_64 rng(3);
  std::vector<std::unique_ptr<GruMember>> members;
  for (int i = 0; i < kMembers; ++i) members.push_back(std::make_unique<GruMember>(f, kGru, f, d, rng));
  const MatrixF hist = Random(kBatch, kHorizon * f, rng), cur = Random(kBatch, f, rng), y = Random(kBatch, d, rng);
  Eigen::VectorXi len = Eigen::VectorXi::Constant(kBatch, kHorizon);
  for (int i = 0; i < kBatch; ++i) len(i) = i % (kHorizon + 1);  // mixed lengths, as D_env gives
  return MedianMicros(
      [&] {
#pragma omp parallel for num_threads(threads) schedule(static)
        for (int i = 0; i < kMembers; ++i) {
          GruMember& m = *members[i];
          m.adam->ZeroGrad();
          const MatrixF& h = m.gru.Forward(hist, kHorizon, len);
          m.ff.resize(kBatch, kGru + f);
          m.ff.leftCols(kGru) = h;
          m.ff.rightCols(f) = cur;
          m.head.Forward(m.mlp.Forward(m.ff));
          nn::GaussianNll<float>(m.head.mean(), m.head.log_std(), y, &m.dmean, &m.dlog_std);
          m.head.BoundPenalty(0.01f);
          const MatrixF& dff = m.mlp.Backward(m.head.Backward(m.dmean, m.dlog_std));
          m.gru.Backward(dff.leftCols(kGru));
          m.adam->Step();
        }
      },
      5);
}

// Single-precision GEMM rate of Eigen on this machine (n x n x n).
double GemmGflops(int n, int threads) {
  std::mt19937_64 rng(4);
  const MatrixF a = Random(n, n, rng), b = Random(n, n, rng);
  MatrixF c(n, n);
  Eigen::setNbThreads(threads);
  const double us = MedianMicros([&] { c.noalias() = a * b; }, 5, 2);
  Eigen::setNbThreads(0);
  return 2.0 * n * n * n / us * 1e-3;
}

}  // namespace

int main(int argc, char** argv) {
  const int threads = argc > 1 ? std::atoi(argv[1]) : 2;
  g_repeats = argc > 2 ? std::atoi(argv[2]) : 15;
  const std::string script = argc > 3 ? argv[3] : std::string(M3PO_NN_BENCH_TORCH);
  std::printf("nn_bench: %d threads, median of %d repeats, Eigen %d.%d.%d, SIMD: %s\n", threads, g_repeats,
              EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION, Eigen::SimdInstructionSetsInUse());
  const double ens = EnsembleStep(threads);
  const PolicyTimes pol = PolicyForward();
  const double meta = MetaModelStep(threads);
  const double flops = MetaModelFlopsPerStep();
  const double peak1 = GemmGflops(1024, 1), peak = GemmGflops(1024, threads);
  const auto torch = m3po::bench::RunTorchScript(script, {std::to_string(threads), std::to_string(g_repeats)});
  auto ratio = [&](const char* key, double eigen_us) {
    const auto it = torch.find(key);
    if (it == torch.end()) {
      std::printf("%-28s eigen %10.1f us   torch   unavailable\n", key, eigen_us);
      return;
    }
    const double torch_us = std::atof(it->second.c_str());
    std::printf("%-28s eigen %10.1f us   torch %10.1f us   torch/eigen %5.2fx\n", key, eigen_us, torch_us,
                torch_us / eigen_us);
  };
  if (torch.count("torch_version")) std::printf("torch found (OpenBLAS-OpenMP, %d threads)\n", threads);
  ratio("mbpo_ensemble_train_step", ens);
  ratio("policy_forward_batch1", pol.infer_us);
  std::printf("  (training-path Mlp::Forward at batch 1, with caches: %.1f us)\n", pol.forward_us);
  ratio("meta_model_train_step", meta);
  std::printf("meta-model step: %.1f MFLOP (GEMM count, 3x forward), %.2f GFLOP/s achieved\n", flops * 1e-6,
              flops / meta * 1e-3);
  std::printf("Eigen SGEMM 1024^3: %.1f GFLOP/s on 1 thread, %.1f GFLOP/s on %d threads\n", peak1, peak, threads);
  return 0;
}
