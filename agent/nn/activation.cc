#include "agent/nn/activation.h"

#include <stdexcept>

namespace m3po::agent::nn {

ActivationKind ParseActivation(const std::string& name) {
  if (name == "swish" || name == "silu") return ActivationKind::kSwish;
  if (name == "relu") return ActivationKind::kRelu;
  if (name == "tanh") return ActivationKind::kTanh;
  if (name == "sigmoid") return ActivationKind::kSigmoid;
  if (name == "identity") return ActivationKind::kIdentity;
  throw std::invalid_argument("activation must be one of swish, relu, tanh, sigmoid, identity; got '" + name + "'");
}

const char* ActivationName(ActivationKind kind) {
  switch (kind) {
    case ActivationKind::kSwish: return "swish";
    case ActivationKind::kRelu: return "relu";
    case ActivationKind::kTanh: return "tanh";
    case ActivationKind::kSigmoid: return "sigmoid";
    case ActivationKind::kIdentity: return "identity";
  }
  return "?";
}

template <typename T>
const Matrix<T>& Activation<T>::Forward(const MatrixRef<T>& x) {
  const T one(1);
  switch (kind_) {
    case ActivationKind::kSwish:
      x_ = x;
      aux_ = one / (one + (-x.array()).exp());
      y_ = x.array() * aux_.array();
      break;
    case ActivationKind::kRelu:
      x_ = x;
      y_ = x.array().max(T(0));
      break;
    case ActivationKind::kTanh:
      y_ = x.array().tanh();
      break;
    case ActivationKind::kSigmoid:
      y_ = one / (one + (-x.array()).exp());
      break;
    case ActivationKind::kIdentity:
      y_ = x;
      break;
  }
  return y_;
}

template <typename T>
const Matrix<T>& Activation<T>::Backward(const MatrixRef<T>& dy) {
  if (dy.rows() != y_.rows() || dy.cols() != y_.cols())
    throw std::invalid_argument("Activation::Backward: dy shape differs from the last Forward output");
  const T one(1);
  switch (kind_) {
    case ActivationKind::kSwish:
      dx_ = dy.array() * aux_.array() * (one + x_.array() * (one - aux_.array()));
      break;
    case ActivationKind::kRelu:
      dx_ = (x_.array() > T(0)).select(dy, T(0));
      break;
    case ActivationKind::kTanh:
      dx_ = dy.array() * (one - y_.array().square());
      break;
    case ActivationKind::kSigmoid:
      dx_ = dy.array() * y_.array() * (one - y_.array());
      break;
    case ActivationKind::kIdentity:
      dx_ = dy;
      break;
  }
  return dx_;
}

template <typename T>
void ActivateInPlace(ActivationKind kind, Matrix<T>* m) {
  auto a = m->array();
  const T one(1);
  switch (kind) {
    case ActivationKind::kSwish: a = a * (one / (one + (-a).exp())); break;
    case ActivationKind::kRelu: a = a.max(T(0)); break;
    case ActivationKind::kTanh: a = a.tanh(); break;
    case ActivationKind::kSigmoid: a = one / (one + (-a).exp()); break;
    case ActivationKind::kIdentity: break;
  }
}

template class Activation<float>;
template class Activation<double>;
template void ActivateInPlace<float>(ActivationKind, Matrix<float>*);
template void ActivateInPlace<double>(ActivationKind, Matrix<double>*);

}  // namespace m3po::agent::nn
