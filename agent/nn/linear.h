// Fully connected layer y = x W + b on batch-major inputs.
#pragma once

#include <random>
#include <string>

#include "agent/nn/types.h"

namespace m3po::agent::nn {

template <typename T>
class Linear {
 public:
  // W is (in x out), b is (1 x out). Initialised as PyTorch's nn.Linear:
  // W, b ~ U(-1/sqrt(in), 1/sqrt(in)).
  Linear(int in, int out, std::mt19937_64& rng);

  // x: (n x in). Caches x; returns (n x out).
  const Matrix<T>& Forward(const MatrixRef<T>& x);
  // dy: (n x out) for the last Forward. Accumulates dW += x^T dy and
  // db += 1^T dy (call ZeroGrad between steps); returns dx = dy W^T.
  const Matrix<T>& Backward(const MatrixRef<T>& dy);
  // As Backward without computing dx (first layer of a network).
  void BackwardParamsOnly(const MatrixRef<T>& dy);
  // dx = dy W^T only, leaving the parameter gradients alone (a network used
  // as a fixed function of its input, e.g. Q in SAC's actor loss).
  const Matrix<T>& BackwardInput(const MatrixRef<T>& dy);

  void ZeroGrad();
  // Appends "<prefix>weight" (decayed) and "<prefix>bias".
  void AppendParameters(const std::string& prefix, ParamList<T>* list);

  int in() const { return static_cast<int>(w_.rows()); }
  int out() const { return static_cast<int>(w_.cols()); }
  Matrix<T>& weight() { return w_; }
  Matrix<T>& bias() { return b_; }
  const Matrix<T>& weight() const { return w_; }
  const Matrix<T>& bias() const { return b_; }
  const Matrix<T>& weight_grad() const { return dw_; }
  const Matrix<T>& bias_grad() const { return db_; }

 private:
  Matrix<T> w_, b_, dw_, db_;
  Matrix<T> x_, y_, dx_;
};

extern template class Linear<float>;
extern template class Linear<double>;

}  // namespace m3po::agent::nn
