// Element-wise activation layers: Swish (SiLU), ReLU, Tanh, Sigmoid, Identity.
#pragma once

#include <string>

#include "agent/nn/types.h"

namespace m3po::agent::nn {

enum class ActivationKind { kSwish, kRelu, kTanh, kSigmoid, kIdentity };

// "swish" (or "silu"), "relu", "tanh", "sigmoid", "identity"; throws
// std::invalid_argument naming the value otherwise.
ActivationKind ParseActivation(const std::string& name);
const char* ActivationName(ActivationKind kind);

// y = f(x) element-wise, with the cache Backward needs.
//   swish:   y = x sigmoid(x),  dy/dx = s (1 + x (1 - s)), s = sigmoid(x)
//   relu:    y = max(x, 0),     dy/dx = [x > 0]
//   tanh:    y = tanh(x),       dy/dx = 1 - y^2
//   sigmoid: y = 1/(1+e^-x),    dy/dx = y (1 - y)
// Buffers are resized only when the batch size changes.
template <typename T>
class Activation {
 public:
  explicit Activation(ActivationKind kind = ActivationKind::kSwish) : kind_(kind) {}

  const Matrix<T>& Forward(const MatrixRef<T>& x);
  // dy: gradient of the loss w.r.t. the last Forward's output; returns dx.
  const Matrix<T>& Backward(const MatrixRef<T>& dy);

  ActivationKind kind() const { return kind_; }
  const Matrix<T>& output() const { return y_; }

 private:
  ActivationKind kind_;
  Matrix<T> x_, y_, aux_, dx_;  // aux_: sigmoid(x) for swish.
};

// y = f(x) in place, without caches (inference): the formulas of Activation.
template <typename T>
void ActivateInPlace(ActivationKind kind, Matrix<T>* m);

extern template class Activation<float>;
extern template class Activation<double>;
extern template void ActivateInPlace<float>(ActivationKind, Matrix<float>*);
extern template void ActivateInPlace<double>(ActivationKind, Matrix<double>*);

}  // namespace m3po::agent::nn
