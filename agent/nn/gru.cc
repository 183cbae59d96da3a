#include "agent/nn/gru.h"

#include <cmath>
#include <stdexcept>

namespace m3po::agent::nn {
namespace {

template <typename A>
auto Sigmoid(const A& a) {
  using T = typename A::Scalar;
  return T(1) / (T(1) + (-a).exp());
}

}  // namespace

template <typename T>
Gru<T>::Gru(int input, int hidden, std::mt19937_64& rng) {
  if (input < 1 || hidden < 1)
    throw std::invalid_argument("Gru: input and hidden must be >= 1, got " + std::to_string(input) + ", " +
                                std::to_string(hidden));
  const double bound = 1.0 / std::sqrt(static_cast<double>(hidden));
  std::uniform_real_distribution<double> u(-bound, bound);
  auto fill = [&](Matrix<T>& m, int r, int c) {
    m.resize(r, c);
    for (int j = 0; j < c; ++j)
      for (int i = 0; i < r; ++i) m(i, j) = static_cast<T>(u(rng));
  };
  fill(wi_, input, 3 * hidden);
  fill(wh_, hidden, 3 * hidden);
  fill(bi_, 1, 3 * hidden);
  fill(bh_, 1, 3 * hidden);
  dwi_.setZero(input, 3 * hidden);
  dwh_.setZero(hidden, 3 * hidden);
  dbi_.setZero(1, 3 * hidden);
  dbh_.setZero(1, 3 * hidden);
}

template <typename T>
const Matrix<T>& Gru<T>::Forward(const MatrixRef<T>& x, int steps, const Eigen::Ref<const Eigen::VectorXi>& lengths) {
  const int in = input(), hd = hidden();
  const Eigen::Index n = x.rows();
  if (steps < 1) throw std::invalid_argument("Gru::Forward: steps must be >= 1, got " + std::to_string(steps));
  if (x.cols() != static_cast<Eigen::Index>(steps) * in)
    throw std::invalid_argument("Gru::Forward: x has " + std::to_string(x.cols()) + " columns, expected steps * input = " +
                                std::to_string(steps * in));
  if (lengths.size() != 0 && lengths.size() != n)
    throw std::invalid_argument("Gru::Forward: lengths must be empty or have one entry per row");
  for (Eigen::Index i = 0; i < lengths.size(); ++i)
    if (lengths(i) < 0 || lengths(i) > steps)
      throw std::invalid_argument("Gru::Forward: lengths(" + std::to_string(i) + ") = " + std::to_string(lengths(i)) +
                                  " is outside [0, " + std::to_string(steps) + "]");
  steps_ = steps;
  x_ = x;
  mask_.resize(n, steps);
  for (Eigen::Index i = 0; i < n; ++i) {
    const int len = lengths.size() ? lengths(i) : steps;
    for (int t = 0; t < steps; ++t) mask_(i, t) = t >= steps - len ? T(1) : T(0);
  }
  h_prev_.resize(n, steps * hd);
  r_.resize(n, steps * hd);
  z_.resize(n, steps * hd);
  n_.resize(n, steps * hd);
  hn_.resize(n, steps * hd);
  gi_.resize(n, 3 * hd);
  gh_.resize(n, 3 * hd);
  h_.setZero(n, hd);
  for (int t = 0; t < steps; ++t) {
    h_prev_.middleCols(t * hd, hd) = h_;
    gi_.noalias() = x_.middleCols(t * in, in) * wi_;
    gi_.rowwise() += bi_.row(0);
    gh_.noalias() = h_ * wh_;
    gh_.rowwise() += bh_.row(0);
    auto r = r_.middleCols(t * hd, hd);
    auto z = z_.middleCols(t * hd, hd);
    auto nn = n_.middleCols(t * hd, hd);
    r.array() = Sigmoid(gi_.leftCols(hd).array() + gh_.leftCols(hd).array());
    z.array() = Sigmoid(gi_.middleCols(hd, hd).array() + gh_.middleCols(hd, hd).array());
    hn_.middleCols(t * hd, hd) = gh_.rightCols(hd);
    nn.array() = (gi_.rightCols(hd).array() + r.array() * gh_.rightCols(hd).array()).tanh();
    // Masked update: padded slots keep h.
    const auto m = mask_.col(t).array();
    for (int j = 0; j < hd; ++j) {
      auto hj = h_.col(j).array();
      const auto newh = (T(1) - z.col(j).array()) * nn.col(j).array() + z.col(j).array() * hj;
      h_.col(j) = (m * newh + (T(1) - m) * hj).matrix();
    }
  }
  return h_;
}

template <typename T>
const Matrix<T>& Gru<T>::Backward(const MatrixRef<T>& d_final) {
  BackwardThroughTime(d_final, true);
  return dx_;
}

template <typename T>
void Gru<T>::BackwardParamsOnly(const MatrixRef<T>& d_final) {
  BackwardThroughTime(d_final, false);
}

template <typename T>
void Gru<T>::BackwardThroughTime(const MatrixRef<T>& d_final, bool input_grad) {
  const int in = input(), hd = hidden();
  const Eigen::Index n = x_.rows();
  if (steps_ == 0) throw std::logic_error("Gru::Backward called before Forward");
  if (d_final.rows() != n || d_final.cols() != hd)
    throw std::invalid_argument("Gru::Backward: d_final shape differs from the last Forward output");
  dh_ = d_final;
  if (input_grad) dx_.resize(n, static_cast<Eigen::Index>(steps_) * in);
  dgi_.resize(n, 3 * hd);
  dgh_.resize(n, 3 * hd);
  for (int t = steps_ - 1; t >= 0; --t) {
    const auto m = mask_.col(t).array();
    const auto r = r_.middleCols(t * hd, hd).array();
    const auto z = z_.middleCols(t * hd, hd).array();
    const auto nn = n_.middleCols(t * hd, hd).array();
    const auto hp = h_prev_.middleCols(t * hd, hd).array();
    const auto hn = hn_.middleCols(t * hd, hd).array();
    for (int j = 0; j < hd; ++j) {
      const auto dnew = m * dh_.col(j).array();  // gradient reaching h' (0 on padding).
      const auto dn = dnew * (T(1) - z.col(j));
      const auto dan = dn * (T(1) - nn.col(j).square());
      const auto dr = dan * hn.col(j);
      const auto dar = dr * r.col(j) * (T(1) - r.col(j));
      const auto daz = dnew * (hp.col(j) - nn.col(j)) * z.col(j) * (T(1) - z.col(j));
      dgi_.col(j) = dar.matrix();
      dgi_.col(hd + j) = daz.matrix();
      dgi_.col(2 * hd + j) = dan.matrix();
      dgh_.col(j) = dar.matrix();
      dgh_.col(hd + j) = daz.matrix();
      dgh_.col(2 * hd + j) = (dan * r.col(j)).matrix();
      // Direct path to h_prev: z * dh' on real slots, dh unchanged on padding.
      dh_.col(j) = (dnew * z.col(j) + (T(1) - m) * dh_.col(j).array()).matrix();
    }
    dwi_.noalias() += x_.middleCols(t * in, in).transpose() * dgi_;
    dbi_.noalias() += dgi_.colwise().sum();
    dwh_.noalias() += h_prev_.middleCols(t * hd, hd).transpose() * dgh_;
    dbh_.noalias() += dgh_.colwise().sum();
    if (input_grad) dx_.middleCols(t * in, in).noalias() = dgi_ * wi_.transpose();
    dh_.noalias() += dgh_ * wh_.transpose();
  }
}

template <typename T>
void Gru<T>::Step(const MatrixRef<T>& x, Matrix<T>* h, Matrix<T>* gates) const {
  const int hd = hidden();
  if (x.cols() != input() || h->cols() != hd || h->rows() != x.rows())
    throw std::invalid_argument("Gru::Step: x must be (n x input) and h (n x hidden)");
  const Eigen::Index n = x.rows();
  gates->resize(n, 6 * hd);  // [gi (3H) | gh (3H)]
  auto gi = gates->leftCols(3 * hd);
  auto gh = gates->rightCols(3 * hd);
  gi.noalias() = x * wi_;
  gi.rowwise() += bi_.row(0);
  gh.noalias() = (*h) * wh_;
  gh.rowwise() += bh_.row(0);
  // r overwrites gi's r block, z gi's z block, n gi's n block.
  gi.leftCols(hd).array() = Sigmoid(gi.leftCols(hd).array() + gh.leftCols(hd).array());
  gi.middleCols(hd, hd).array() = Sigmoid(gi.middleCols(hd, hd).array() + gh.middleCols(hd, hd).array());
  gi.rightCols(hd).array() = (gi.rightCols(hd).array() + gi.leftCols(hd).array() * gh.rightCols(hd).array()).tanh();
  h->array() = (T(1) - gi.middleCols(hd, hd).array()) * gi.rightCols(hd).array() +
               gi.middleCols(hd, hd).array() * h->array();
}

template <typename T>
void Gru<T>::ZeroGrad() {
  dwi_.setZero();
  dwh_.setZero();
  dbi_.setZero();
  dbh_.setZero();
}

template <typename T>
void Gru<T>::AppendParameters(const std::string& prefix, ParamList<T>* list) {
  list->push_back({prefix + "w_input", &wi_, &dwi_, true});
  list->push_back({prefix + "w_hidden", &wh_, &dwh_, true});
  list->push_back({prefix + "b_input", &bi_, &dbi_, false});
  list->push_back({prefix + "b_hidden", &bh_, &dbh_, false});
}

template class Gru<float>;
template class Gru<double>;

}  // namespace m3po::agent::nn
