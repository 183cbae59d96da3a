// m3po.estimators: the estimators of estimators/ over numpy arrays, one
// Gaussian per row. Randomness comes from a std::mt19937_64 seeded by the
// call's `seed`, so a call is repeatable and equals the C++ call with the
// same seed. The inputs are copied into Eigen matrices first; the estimate
// then runs without the GIL.
#include <pybind11/stl.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "estimators/depth_error.h"
#include "estimators/ensemble_error.h"
#include "estimators/model_error.h"
#include "estimators/policy_shift.h"
#include "estimators/slope.h"
#include "python/bindings.h"
#include "python/convert.h"
#include "python/record.h"

namespace m3po::python {
namespace {

namespace e = m3po::estimators;

e::ModelErrorSettings MakeModelSettings(double resolution, const py::object& resolution_per_dim, int mc_samples,
                                        double quantile) {
  e::ModelErrorSettings s;
  s.resolution = resolution;
  if (!resolution_per_dim.is_none()) s.resolution_per_dim = Vector(resolution_per_dim, "resolution_per_dim");
  s.mc_samples = mc_samples;
  s.quantile = quantile;
  s.Validate();
  return s;
}

e::PolicyShiftSettings MakePolicySettings(double quantile, int mc_samples, double resolution, double action_cell) {
  e::PolicyShiftSettings s;
  s.quantile = quantile;
  s.mc_samples = mc_samples;
  s.resolution = resolution;
  s.action_cell = action_cell;
  s.Validate();
  return s;
}

// depth as integers; a fractional entry is an error rather than truncated.
Eigen::VectorXi Depths(const py::handle& value) {
  const Eigen::VectorXd d = Vector(value, "depth");
  for (Eigen::Index i = 0; i < d.size(); ++i) {
    if (d(i) != std::floor(d(i)) || std::fabs(d(i)) > 1e9) {
      throw std::invalid_argument("depth[" + std::to_string(i) + "] must be an integer, got " +
                                  std::to_string(d(i)));
    }
  }
  return d.cast<int>();
}

const char* kShapesDoc = R"(

Shapes: every array is (rows x dims), one Gaussian per row (a 1-D array is one dim);
log_std is the natural log of each dimension's standard deviation. settings: a
ModelErrorSettings (the resolution s of the TV, Monte Carlo draws, quantile); seed seeds
the std::mt19937_64 of the draws. ValueError names the parameter for mismatched shapes or
non-finite entries.)";

const std::string kModelErrorDoc = std::string(R"(eps_m or eps_m' (Definition 1, Theorem 3): a model's error on transitions it was not trained on.

Held-out D_env rows give eps_m, fresh rows of the current policy give eps_m'. mean and
log_std are the model's predicted Gaussian of each row's output (e.g. (r, delta o)),
target the real output. Returns a ModelErrorEstimate: tv (the TV at resolution s, in
[0, 1], Monte Carlo; feed tv.mean to the bounds), its closed-form bounds tv_lower and
tv_upper, and nll (the paper's proxy, Figure 11). docs/estimators.md.)") + kShapesDoc;

const std::string kEnsembleDoc = std::string(R"(eps_m or eps_m' of an ensemble: the model is the uniform mixture of its members' Gaussians.

member_mean and member_log_std are (members x rows x dims) (or a list of (rows x dims)
arrays); target is (rows x dims). As model_error otherwise; tv_lower is the trivial 0.)") +
                                 kShapesDoc;

const std::string kByDepthDoc = std::string(R"(The per-depth errors E_j of j-step open-loop predictions, j = 1..k_max.

Row i is a j-step prediction with j = depth[i] (an integer in [1, k_max]; every depth needs
a row). Returns a list of k_max ModelErrorEstimate, depth 1 first; [x.tv.mean for x in it]
is the profile to pass as eps_m_prime_by_depth to m3po.bounds with theorem "depth".)") +
                                kShapesDoc;

const char* kModelSettingsDoc = R"(Settings of model_error, ensemble_model_error and error_by_depth (estimators::ModelErrorSettings).

resolution: the TV's resolution s > 0, in target units, for every output dim, unless
resolution_per_dim (a 1-D array of one s > 0 per dim) is given. Keep s fixed within a run,
or the estimates are not comparable across epochs (docs/estimators.md).
mc_samples: Monte Carlo draws per row, >= 2. quantile: reported next to the mean, in (0, 1).
Validated on construction; ValueError names the field.)";

const char* kPolicySettingsDoc = R"(Settings of policy_shift (estimators::PolicyShiftSettings).

quantile: over histories, in (0, 1); Definition 2 takes the max, a high quantile is its
stable surrogate. mc_samples: Monte Carlo draws per history, >= 2. resolution: s of the TV in
pre-tanh action units, both policies jittered by N(0, s^2) before tanh, in [0, 10]; 0 is
Definition 2 as printed. action_cell: the width of action cells instead, both policies read
by the cell (ceil(2 / width) per dimension on [-1, 1]) their action falls in, in [0, 2]; 0:
off; at most one of resolution and action_cell is non-zero. Validated on construction.)";

const char* kPolicyShiftDoc = R"(eps_pi (Definition 2): the shift between the current policy and pi_D.

mean_pi, log_std_pi: the current policy's pre-tanh Gaussian head on N sampled histories;
mean_d, log_std_d: pi_D's on the same histories; all (histories x action dims). tanh is a
bijection, so the TV of the squashed policies is the Gaussians'. Returns a
PolicyShiftEstimate: tv per history (Monte Carlo; feed tv.quantile, the stable surrogate of
Definition 2's max, to the bounds), its closed-form bounds, and kl = KL(pi_D || pi) (the
paper's Figure 12). settings: a PolicyShiftSettings; seed as for model_error.)";

const char* kSlopeDoc = R"(d eps_m' / d eps_pi (Assumption 5, Figure 10) by least squares.

One point per policy age: eps_pi its shift against pi_D, eps_m_prime the model's error on
fresh data from it (1-D arrays of equal length). Without eps_m_prime_std_error: ordinary
least squares with the classical standard errors (n >= 3). With it (each point's standard
error, > 0): weighted least squares with the known-variance standard errors (n >= 2).
Returns a SlopeFit; the intercept should be near eps_m (Assumption 5).)";

}  // namespace

void BindEstimators(py::module_& m) {
  Record<e::Summary>(m, "Summary", "Summary of per-row values (estimators::Summary).")
      .Field("n", &e::Summary::n, "Number of values.")
      .Field("mean", &e::Summary::mean, "Sample mean.")
      .Field("std_error", &e::Summary::std_error, "Standard error of the mean (nan for n < 2).")
      .Field("quantile_level", &e::Summary::quantile_level, "q.")
      .Field("quantile", &e::Summary::quantile, "Order statistic x_(ceil(n q)).")
      .Field("quantile_lower", &e::Summary::quantile_lower, "95% interval of the population quantile, low end.")
      .Field("quantile_upper", &e::Summary::quantile_upper, "95% interval of the population quantile, high end.")
      .Field("max", &e::Summary::max, "Largest value.")
      .Done();
  Record<e::ModelErrorEstimate>(m, "ModelErrorEstimate", "model_error's answer (estimators::ModelErrorEstimate).")
      .Field("nll", &e::ModelErrorEstimate::nll, "Gaussian NLL per row, nats (the paper's proxy, Figure 11).")
      .Field("tv", &e::ModelErrorEstimate::tv, "Monte Carlo TV at resolution s per row, in [0, 1].")
      .Field("tv_lower", &e::ModelErrorEstimate::tv_lower, "Closed-form lower bound per row.")
      .Field("tv_upper", &e::ModelErrorEstimate::tv_upper, "Closed-form upper bound per row.")
      .Field("mc_max_std_error", &e::ModelErrorEstimate::mc_max_std_error, "Largest per-row MC standard error.")
      .Done();
  Record<e::PolicyShiftEstimate>(m, "PolicyShiftEstimate", "policy_shift's answer (estimators::PolicyShiftEstimate).")
      .Field("kl", &e::PolicyShiftEstimate::kl, "KL(pi_D || pi) per history, nats (Figure 12).")
      .Field("tv", &e::PolicyShiftEstimate::tv, "Monte Carlo TV per history, in [0, 1].")
      .Field("tv_lower", &e::PolicyShiftEstimate::tv_lower, "Closed-form lower bound per history.")
      .Field("tv_upper", &e::PolicyShiftEstimate::tv_upper, "Closed-form upper bound per history.")
      .Field("mc_max_std_error", &e::PolicyShiftEstimate::mc_max_std_error, "Largest per-history MC standard error.")
      .Done();
  Record<e::SlopeFit>(m, "SlopeFit", "fit_slope's answer (estimators::SlopeFit).")
      .Field("n", &e::SlopeFit::n, "Points fitted.")
      .Field("slope", &e::SlopeFit::slope, "d eps_m' / d eps_pi.")
      .Field("slope_std_error", &e::SlopeFit::slope_std_error, "Its standard error.")
      .Field("intercept", &e::SlopeFit::intercept, "eps_m' at eps_pi = 0.")
      .Field("intercept_std_error", &e::SlopeFit::intercept_std_error, "Its standard error.")
      .Field("residual_std", &e::SlopeFit::residual_std, "sqrt(RSS / (n - 2)); nan for the weighted fit.")
      .Field("r_squared", &e::SlopeFit::r_squared, "R^2 (weighted for the weighted fit).")
      .Done();

  const e::ModelErrorSettings model;
  Record<e::ModelErrorSettings>(m, "ModelErrorSettings", kModelSettingsDoc)
      .Field("resolution", &e::ModelErrorSettings::resolution, "The TV's resolution s, target units.")
      .Property("resolution_per_dim", [](const e::ModelErrorSettings& s) { return ToArray(s.resolution_per_dim); },
                "One s per output dim, or empty.")
      .Field("mc_samples", &e::ModelErrorSettings::mc_samples, "Monte Carlo draws per row.")
      .Field("quantile", &e::ModelErrorSettings::quantile, "Quantile reported next to the mean.")
      .Done()
      .def(py::init(&MakeModelSettings), py::kw_only(), py::arg("resolution") = model.resolution,
           py::arg("resolution_per_dim") = py::none(), py::arg("mc_samples") = model.mc_samples,
           py::arg("quantile") = model.quantile);
  const e::PolicyShiftSettings policy;
  Record<e::PolicyShiftSettings>(m, "PolicyShiftSettings", kPolicySettingsDoc)
      .Field("quantile", &e::PolicyShiftSettings::quantile, "Quantile over histories.")
      .Field("mc_samples", &e::PolicyShiftSettings::mc_samples, "Monte Carlo draws per history.")
      .Field("resolution", &e::PolicyShiftSettings::resolution, "Pre-tanh jitter std s of the TV (0: none).")
      .Field("action_cell", &e::PolicyShiftSettings::action_cell, "Width of the action cells (0: none).")
      .Done()
      .def(py::init(&MakePolicySettings), py::kw_only(), py::arg("quantile") = policy.quantile,
           py::arg("mc_samples") = policy.mc_samples, py::arg("resolution") = policy.resolution,
           py::arg("action_cell") = policy.action_cell);
  // The defaults are shown as the constructor calls that make them.
  const auto model_settings = py::arg_v("settings", model, "ModelErrorSettings()");
  const auto policy_settings = py::arg_v("settings", policy, "PolicyShiftSettings()");

  m.def(
      "model_error",
      [](const py::object& mean, const py::object& log_std, const py::object& target,
         const e::ModelErrorSettings& settings, std::uint64_t seed) {
        const Eigen::MatrixXd mu = Matrix(mean, "mean"), ls = Matrix(log_std, "log_std"), y = Matrix(target, "target");
        py::gil_scoped_release unlocked;
        std::mt19937_64 rng(seed);
        return e::EstimateModelError(mu, ls, y, settings, rng);
      },
      kModelErrorDoc.c_str(), py::arg("mean"), py::arg("log_std"), py::arg("target"), py::kw_only(),
      model_settings, py::arg("seed") = 0);
  m.def(
      "ensemble_model_error",
      [](const py::object& member_mean, const py::object& member_log_std, const py::object& target,
         const e::ModelErrorSettings& settings, std::uint64_t seed) {
        const std::vector<Eigen::MatrixXd> mu = Matrices(member_mean, "member_mean"),
                                           ls = Matrices(member_log_std, "member_log_std");
        const Eigen::MatrixXd y = Matrix(target, "target");
        py::gil_scoped_release unlocked;
        std::mt19937_64 rng(seed);
        return e::EstimateEnsembleModelError(mu, ls, y, settings, rng);
      },
      kEnsembleDoc.c_str(), py::arg("member_mean"), py::arg("member_log_std"), py::arg("target"), py::kw_only(),
      model_settings, py::arg("seed") = 0);
  m.def(
      "error_by_depth",
      [](const py::object& mean, const py::object& log_std, const py::object& target, const py::object& depth,
         int k_max, const e::ModelErrorSettings& settings, std::uint64_t seed) {
        const Eigen::MatrixXd mu = Matrix(mean, "mean"), ls = Matrix(log_std, "log_std"), y = Matrix(target, "target");
        const Eigen::VectorXi j = Depths(depth);
        py::gil_scoped_release unlocked;
        std::mt19937_64 rng(seed);
        return e::EstimateErrorByDepth(mu, ls, y, j, k_max, settings, rng);
      },
      kByDepthDoc.c_str(), py::arg("mean"), py::arg("log_std"), py::arg("target"), py::arg("depth"),
      py::arg("k_max"), py::kw_only(), model_settings, py::arg("seed") = 0);
  m.def(
      "policy_shift",
      [](const py::object& mean_pi, const py::object& log_std_pi, const py::object& mean_d,
         const py::object& log_std_d, const e::PolicyShiftSettings& settings, std::uint64_t seed) {
        const Eigen::MatrixXd mu_pi = Matrix(mean_pi, "mean_pi"), ls_pi = Matrix(log_std_pi, "log_std_pi"),
                              mu_d = Matrix(mean_d, "mean_d"), ls_d = Matrix(log_std_d, "log_std_d");
        py::gil_scoped_release unlocked;
        std::mt19937_64 rng(seed);
        return e::EstimatePolicyShift(mu_pi, ls_pi, mu_d, ls_d, settings, rng);
      },
      kPolicyShiftDoc, py::arg("mean_pi"), py::arg("log_std_pi"), py::arg("mean_d"), py::arg("log_std_d"),
      py::kw_only(), policy_settings, py::arg("seed") = 0);
  m.def(
      "fit_slope",
      [](const py::object& eps_pi, const py::object& eps_m_prime, const py::object& eps_m_prime_std_error) {
        const Eigen::VectorXd x = Vector(eps_pi, "eps_pi"), y = Vector(eps_m_prime, "eps_m_prime");
        if (eps_m_prime_std_error.is_none()) return e::FitSlope(x, y);
        return e::FitSlopeWeighted(x, y, Vector(eps_m_prime_std_error, "eps_m_prime_std_error"));
      },
      kSlopeDoc, py::arg("eps_pi"), py::arg("eps_m_prime"), py::arg("eps_m_prime_std_error") = py::none());
}

}  // namespace m3po::python
