#include "agent/nn/mlp.h"

#include <stdexcept>

namespace m3po::agent::nn {

void MlpSettings::Validate() const {
  if (input < 1) throw std::invalid_argument("MlpSettings.input must be >= 1, got " + std::to_string(input));
  if (output < 1) throw std::invalid_argument("MlpSettings.output must be >= 1, got " + std::to_string(output));
  for (size_t i = 0; i < hidden.size(); ++i)
    if (hidden[i] < 1)
      throw std::invalid_argument("MlpSettings.hidden[" + std::to_string(i) + "] must be >= 1, got " +
                                  std::to_string(hidden[i]));
}

template <typename T>
Mlp<T>::Mlp(const MlpSettings& settings, std::mt19937_64& rng) : settings_(settings) {
  settings_.Validate();
  int in = settings_.input;
  linear_.reserve(settings_.hidden.size() + 1);
  for (int width : settings_.hidden) {
    linear_.emplace_back(in, width, rng);
    act_.emplace_back(settings_.activation);
    in = width;
  }
  linear_.emplace_back(in, settings_.output, rng);
}

template <typename T>
const Matrix<T>& Mlp<T>::Forward(const MatrixRef<T>& x) {
  const Matrix<T>* h = &linear_[0].Forward(x);
  for (size_t i = 1; i < linear_.size(); ++i) {
    h = &act_[i - 1].Forward(*h);
    h = &linear_[i].Forward(*h);
  }
  return *h;
}

template <typename T>
const Matrix<T>& Mlp<T>::Infer(const MatrixRef<T>& x, MlpWorkspace<T>* ws) const {
  if (x.cols() != settings_.input)
    throw std::invalid_argument("Mlp::Infer: input has " + std::to_string(x.cols()) + " columns, expected " +
                                std::to_string(settings_.input));
  ws->layer_out.resize(linear_.size());
  for (size_t i = 0; i < linear_.size(); ++i) {
    Matrix<T>& out = ws->layer_out[i];
    out.resize(x.rows(), linear_[i].out());
    if (i == 0) out.noalias() = x * linear_[0].weight();
    else out.noalias() = ws->layer_out[i - 1] * linear_[i].weight();
    out.rowwise() += linear_[i].bias().row(0);
    if (i + 1 < linear_.size()) ActivateInPlace(settings_.activation, &out);
  }
  return ws->layer_out.back();
}

template <typename T>
const Matrix<T>& Mlp<T>::BackwardHidden(const MatrixRef<T>& dout, bool params) {
  // Returns the gradient w.r.t. the output of linear_[0].
  const auto through = [params](Linear<T>& l, const MatrixRef<T>& dy) -> const Matrix<T>& {
    return params ? l.Backward(dy) : l.BackwardInput(dy);
  };
  const size_t last = linear_.size() - 1;
  const Matrix<T>* g = &through(linear_[last], dout);
  g = &act_[last - 1].Backward(*g);
  for (size_t i = last - 1; i >= 1; --i) {
    g = &through(linear_[i], *g);
    g = &act_[i - 1].Backward(*g);
  }
  return *g;
}

template <typename T>
const Matrix<T>& Mlp<T>::Backward(const MatrixRef<T>& dout) {
  if (linear_.size() == 1) return linear_[0].Backward(dout);
  return linear_[0].Backward(BackwardHidden(dout, true));
}

template <typename T>
void Mlp<T>::BackwardParamsOnly(const MatrixRef<T>& dout) {
  if (linear_.size() == 1) return linear_[0].BackwardParamsOnly(dout);
  linear_[0].BackwardParamsOnly(BackwardHidden(dout, true));
}

template <typename T>
const Matrix<T>& Mlp<T>::BackwardInput(const MatrixRef<T>& dout) {
  if (linear_.size() == 1) return linear_[0].BackwardInput(dout);
  return linear_[0].BackwardInput(BackwardHidden(dout, false));
}

template <typename T>
void Mlp<T>::ZeroGrad() {
  for (auto& l : linear_) l.ZeroGrad();
}

template <typename T>
void Mlp<T>::AppendParameters(const std::string& prefix, ParamList<T>* list) {
  for (size_t i = 0; i < linear_.size(); ++i)
    linear_[i].AppendParameters(prefix + "linear" + std::to_string(i) + "/", list);
}

template <typename T>
ParamList<T> Mlp<T>::Parameters(const std::string& prefix) {
  ParamList<T> list;
  AppendParameters(prefix, &list);
  return list;
}

template struct MlpWorkspace<float>;
template struct MlpWorkspace<double>;
template class Mlp<float>;
template class Mlp<double>;

}  // namespace m3po::agent::nn
