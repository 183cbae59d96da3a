#include "estimators/policy_shift.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "estimators/action_cells.h"
#include "estimators/uniform_policy.h"

namespace m3po::estimators {
namespace {

// The rows of m listed in rows, in order.
Eigen::MatrixXd Rows(const MatrixRef& m, const std::vector<Eigen::Index>& rows) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(rows.size()), m.cols());
  for (size_t i = 0; i < rows.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = m.row(rows[i]);
  return out;
}

// The log-stds of the Gaussians seen through N(0, s^2) jitter: log sqrt(sigma^2 + s^2).
Eigen::MatrixXd Jittered(const Eigen::MatrixXd& log_std, double s) {
  if (s == 0.0) return log_std;
  return (0.5 * ((2.0 * log_std.array()).exp() + s * s).log()).matrix();
}

}  // namespace

void PolicyShiftSettings::Validate() const {
  if (!(quantile > 0.0 && quantile < 1.0)) {
    std::ostringstream msg;
    msg << "quantile must be in (0, 1), got " << quantile;
    throw std::invalid_argument(msg.str());
  }
  UniformPreTanhLaw::CheckResolution(resolution);
  if (action_cell != 0.0) {
    ActionCells cells(action_cell);  // Throws naming its range.
    if (resolution != 0.0) {
      std::ostringstream msg;
      msg << "resolution and action_cell: give at most one, got resolution " << resolution << " and action_cell "
          << action_cell;
      throw std::invalid_argument(msg.str());
    }
  }
  if (mc_samples < 2) {
    throw std::invalid_argument("mc_samples must be an integer >= 2, got " +
                                std::to_string(mc_samples));
  }
}

PolicyShiftEstimate EstimatePolicyShift(const MatrixRef& mean_pi, const MatrixRef& log_std_pi,
                                        const MatrixRef& mean_d, const MatrixRef& log_std_d,
                                        const PolicyShiftSettings& settings, std::mt19937_64& rng) {
  return EstimatePolicyShiftToCollectors(mean_pi, log_std_pi, mean_d, log_std_d,
                                         Eigen::VectorXi::Zero(mean_pi.rows()), settings, rng);
}

PolicyShiftEstimate EstimatePolicyShiftToCollectors(const MatrixRef& mean_pi, const MatrixRef& log_std_pi,
                                                    const MatrixRef& mean_c, const MatrixRef& log_std_c,
                                                    const Eigen::Ref<const Eigen::VectorXi>& uniform,
                                                    const PolicyShiftSettings& settings, std::mt19937_64& rng) {
  settings.Validate();
  CheckSameShape(mean_pi, "mean_pi", log_std_pi, "log_std_pi");
  CheckSameShape(mean_pi, "mean_pi", mean_c, "mean_d");
  CheckSameShape(mean_pi, "mean_pi", log_std_c, "log_std_d");
  CheckOutput(uniform.size(), mean_pi.rows(), "uniform");
  std::vector<Eigen::Index> gauss, unif;
  for (Eigen::Index i = 0; i < mean_pi.rows(); ++i) (uniform(i) != 0 ? unif : gauss).push_back(i);
  const Eigen::Index n = mean_pi.rows();
  Eigen::VectorXd kl(n), lower(n), upper(n), tv(n), se(n);
  const double s = settings.resolution;
  if (settings.action_cell != 0.0) {
    CellShiftRows(mean_pi, log_std_pi, mean_c, log_std_c, uniform, ActionCells(settings.action_cell),
                  settings.mc_samples, rng, kl, tv, se, lower, upper);
  } else if (!gauss.empty()) {
    const Eigen::MatrixXd mp = Rows(mean_pi, gauss), lp = Jittered(Rows(log_std_pi, gauss), s);
    const Eigen::MatrixXd mc = Rows(mean_c, gauss), lc = Jittered(Rows(log_std_c, gauss), s);
    const Eigen::Index g = mp.rows();
    Eigen::VectorXd a(g), b(g), c(g), d(g), e(g);
    // Definition 2 writes D_TV(pi_D || pi_phi); KL in the same order.
    KlRows(mc, lc, mp, lp, a);
    TvBoundsRows(mc, lc, mp, lp, b, c);
    TvMonteCarloRows(mc, lc, mp, lp, settings.mc_samples, rng, d, e);
    for (Eigen::Index i = 0; i < g; ++i) {
      const Eigen::Index r = gauss[static_cast<size_t>(i)];
      kl(r) = a(i), lower(r) = b(i), upper(r) = c(i), tv(r) = d(i), se(r) = e(i);
    }
  }
  if (settings.action_cell == 0.0 && !unif.empty()) {
    const UniformPreTanhLaw law(s);
    const Eigen::MatrixXd mp = Rows(mean_pi, unif), lp = Jittered(Rows(log_std_pi, unif), s);
    const Eigen::Index u = mp.rows();
    Eigen::VectorXd a(u), d(u), e(u);
    KlUniformRows(mp, lp, a, law);
    TvUniformMonteCarloRows(mp, lp, settings.mc_samples, rng, d, e, law);
    for (Eigen::Index i = 0; i < u; ++i) {
      const Eigen::Index r = unif[static_cast<size_t>(i)];
      kl(r) = a(i), tv(r) = d(i), se(r) = e(i);
      lower(r) = 0.0;
      upper(r) = std::min(1.0, TvUpperFromKl(a(i)));
    }
  }
  PolicyShiftEstimate out;
  out.kl = Summarize(kl, settings.quantile);
  out.tv_lower = Summarize(lower, settings.quantile);
  out.tv_upper = Summarize(upper, settings.quantile);
  out.tv = Summarize(tv, settings.quantile);
  out.mc_max_std_error = se.maxCoeff();
  return out;
}

}  // namespace m3po::estimators
