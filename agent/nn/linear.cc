#include "agent/nn/linear.h"

#include <cmath>
#include <stdexcept>

namespace m3po::agent::nn {

template <typename T>
Linear<T>::Linear(int in, int out, std::mt19937_64& rng) {
  if (in < 1 || out < 1)
    throw std::invalid_argument("Linear: in and out must be >= 1, got " + std::to_string(in) + " x " +
                                std::to_string(out));
  const double bound = 1.0 / std::sqrt(static_cast<double>(in));
  std::uniform_real_distribution<double> u(-bound, bound);
  w_.resize(in, out);
  b_.resize(1, out);
  for (int j = 0; j < out; ++j)
    for (int i = 0; i < in; ++i) w_(i, j) = static_cast<T>(u(rng));
  for (int j = 0; j < out; ++j) b_(0, j) = static_cast<T>(u(rng));
  dw_.setZero(in, out);
  db_.setZero(1, out);
}

template <typename T>
const Matrix<T>& Linear<T>::Forward(const MatrixRef<T>& x) {
  if (x.cols() != w_.rows())
    throw std::invalid_argument("Linear::Forward: input has " + std::to_string(x.cols()) + " columns, expected " +
                                std::to_string(w_.rows()));
  x_ = x;
  y_.resize(x.rows(), w_.cols());
  y_.noalias() = x * w_;
  y_.rowwise() += b_.row(0);
  return y_;
}

template <typename T>
void Linear<T>::BackwardParamsOnly(const MatrixRef<T>& dy) {
  if (dy.rows() != x_.rows() || dy.cols() != w_.cols())
    throw std::invalid_argument("Linear::Backward: dy shape differs from the last Forward output");
  dw_.noalias() += x_.transpose() * dy;
  db_.noalias() += dy.colwise().sum();
}

template <typename T>
const Matrix<T>& Linear<T>::BackwardInput(const MatrixRef<T>& dy) {
  if (dy.rows() != x_.rows() || dy.cols() != w_.cols())
    throw std::invalid_argument("Linear::Backward: dy shape differs from the last Forward output");
  dx_.resize(dy.rows(), w_.rows());
  dx_.noalias() = dy * w_.transpose();
  return dx_;
}

template <typename T>
const Matrix<T>& Linear<T>::Backward(const MatrixRef<T>& dy) {
  BackwardParamsOnly(dy);
  return BackwardInput(dy);
}

template <typename T>
void Linear<T>::ZeroGrad() {
  dw_.setZero();
  db_.setZero();
}

template <typename T>
void Linear<T>::AppendParameters(const std::string& prefix, ParamList<T>* list) {
  list->push_back({prefix + "weight", &w_, &dw_, true});
  list->push_back({prefix + "bias", &b_, &db_, false});
}

template class Linear<float>;
template class Linear<double>;

}  // namespace m3po::agent::nn
