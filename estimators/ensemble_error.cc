#include "estimators/ensemble_error.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace m3po::estimators {
namespace {

constexpr double kHalfLog2Pi = 0.91893853320467274178;  // 0.5 log(2 pi)

// 0.5 log(exp(a)^2 + s^2) for a = log sigma, without overflow.
double SmoothedLogStd(double log_sigma, double s) {
  const double a = 2.0 * log_sigma, b = 2.0 * std::log(s);
  const double hi = std::max(a, b), lo = std::min(a, b);
  return 0.5 * (hi + std::log1p(std::exp(lo - hi)));
}

// log((1/E) sum_e exp(v_e)).
double LogMeanExp(const Eigen::VectorXd& v) {
  const double hi = v.maxCoeff();
  return hi + std::log((v.array() - hi).exp().sum() / static_cast<double>(v.size()));
}

}  // namespace

ModelErrorRows ComputeEnsembleErrorRows(const std::vector<Eigen::MatrixXd>& member_mean,
                                        const std::vector<Eigen::MatrixXd>& member_log_std,
                                        const MatrixRef& target, const ModelErrorSettings& settings,
                                        std::mt19937_64& rng) {
  settings.Validate();
  if (member_mean.empty()) throw std::invalid_argument("member_mean must hold at least one member");
  if (member_log_std.size() != member_mean.size()) {
    std::ostringstream msg;
    msg << "member_log_std must hold one matrix per member (" << member_mean.size() << "), got "
        << member_log_std.size();
    throw std::invalid_argument(msg.str());
  }
  const int members = static_cast<int>(member_mean.size());
  for (int e = 0; e < members; ++e) {
    const std::string m = "member_mean[" + std::to_string(e) + "]";
    const std::string l = "member_log_std[" + std::to_string(e) + "]";
    CheckSameShape(target, "target", member_mean[e], m.c_str());
    CheckSameShape(target, "target", member_log_std[e], l.c_str());
  }
  const Eigen::Index n = target.rows(), dims = target.cols();
  if (settings.resolution_per_dim.size() != 0 && settings.resolution_per_dim.size() != dims) {
    std::ostringstream msg;
    msg << "resolution_per_dim must be empty or have one entry per output dim (" << dims
        << "), got " << settings.resolution_per_dim.size();
    throw std::invalid_argument(msg.str());
  }
  Eigen::VectorXd s(dims);
  for (Eigen::Index d = 0; d < dims; ++d) {
    s(d) = settings.resolution_per_dim.size() ? settings.resolution_per_dim(d) : settings.resolution;
  }
  const Eigen::VectorXd log_s = s.array().log();

  // Smoothed member log-stds, and each member's closed-form TV upper bound.
  std::vector<Eigen::MatrixXd> log_q(static_cast<size_t>(members), Eigen::MatrixXd(n, dims));
  const Eigen::MatrixXd log_s_rows = log_s.transpose().replicate(n, 1);
  ModelErrorRows rows;
  rows.tv_upper = Eigen::VectorXd::Zero(n);
  rows.tv_lower = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd lo(n), up(n);
  for (int e = 0; e < members; ++e) {
    for (Eigen::Index d = 0; d < dims; ++d)
      for (Eigen::Index i = 0; i < n; ++i)
        log_q[e](i, d) = SmoothedLogStd(member_log_std[e](i, d), s(d));
    TvBoundsRows(target, log_s_rows, member_mean[e], log_q[e], lo, up);
    rows.tv_upper += up / static_cast<double>(members);
  }
  rows.tv_upper = rows.tv_upper.cwiseMin(1.0);

  // Mixture NLL (unsmoothed, as model_error.h).
  Eigen::VectorXd member_ll(members);
  rows.nll.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (int e = 0; e < members; ++e) {
      double ll = 0.0;
      for (Eigen::Index d = 0; d < dims; ++d) {
        const double z = (target(i, d) - member_mean[e](i, d)) * std::exp(-member_log_std[e](i, d));
        ll -= 0.5 * z * z + member_log_std[e](i, d) + kHalfLog2Pi;
      }
      member_ll(e) = ll;
    }
    rows.nll(i) = -LogMeanExp(member_ll);
  }

  // Monte Carlo TV against the smoothed mixture; buffers sized once.
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_int_distribution<int> pick(0, members - 1);
  Eigen::VectorXd x(dims), member_lq(members);
  rows.tv.resize(n);
  rows.tv_std_error.resize(n);
  const auto log_ratio = [&](Eigen::Index i) {  // log p(x) - log q(x), the 2 pi terms cancel
    double lp = 0.0;
    for (Eigen::Index d = 0; d < dims; ++d) {
      const double z = (x(d) - target(i, d)) / s(d);
      lp -= 0.5 * z * z + log_s(d);
    }
    for (int e = 0; e < members; ++e) {
      double lq = 0.0;
      for (Eigen::Index d = 0; d < dims; ++d) {
        const double z = (x(d) - member_mean[e](i, d)) * std::exp(-log_q[e](i, d));
        lq -= 0.5 * z * z + log_q[e](i, d);
      }
      member_lq(e) = lq;
    }
    return lp - LogMeanExp(member_lq);
  };
  for (Eigen::Index i = 0; i < n; ++i) {
    MonteCarloMean g;
    for (int k = 0; k < settings.mc_samples; ++k) {
      for (Eigen::Index d = 0; d < dims; ++d) x(d) = target(i, d) + s(d) * normal(rng);
      const double l_at_p = log_ratio(i);  // Before x is redrawn from q.
      const int e = pick(rng);
      for (Eigen::Index d = 0; d < dims; ++d) {
        x(d) = member_mean[e](i, d) + std::exp(log_q[e](i, d)) * normal(rng);
      }
      g.Add(TvPairTerm(l_at_p, log_ratio(i)));
    }
    rows.tv(i) = g.mean();
    rows.tv_std_error(i) = g.std_error();
  }
  return rows;
}

ModelErrorEstimate EstimateEnsembleModelError(const std::vector<Eigen::MatrixXd>& member_mean,
                                              const std::vector<Eigen::MatrixXd>& member_log_std,
                                              const MatrixRef& target,
                                              const ModelErrorSettings& settings,
                                              std::mt19937_64& rng) {
  return SummarizeModelErrorRows(
      ComputeEnsembleErrorRows(member_mean, member_log_std, target, settings, rng), settings.quantile);
}

}  // namespace m3po::estimators
