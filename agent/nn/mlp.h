// Multi-layer perceptron: Linear -> activation, repeated, then a final Linear
// with no activation.
#pragma once

#include <random>
#include <string>
#include <vector>

#include "agent/nn/activation.h"
#include "agent/nn/linear.h"

namespace m3po::agent::nn {

struct MlpSettings {
  int input = 1;                  // input features, >= 1.
  std::vector<int> hidden = {};   // hidden layer widths, each >= 1 (may be empty: one Linear).
  int output = 1;                 // output features, >= 1.
  ActivationKind activation = ActivationKind::kSwish;  // after every hidden layer.
  void Validate() const;
};

// Buffers of the inference path, one per layer; resized only when the batch
// size changes, so a loop of same-sized calls does not allocate.
template <typename T>
struct MlpWorkspace {
  std::vector<Matrix<T>> layer_out;
};

template <typename T>
class Mlp {
 public:
  Mlp(const MlpSettings& settings, std::mt19937_64& rng);

  // x: (n x input) -> (n x output).
  const Matrix<T>& Forward(const MatrixRef<T>& x);
  // The same function without caches or gradients (acting, rollouts):
  // equal to Forward's output; results live in *ws.
  const Matrix<T>& Infer(const MatrixRef<T>& x, MlpWorkspace<T>* ws) const;
  // dout: (n x output) for the last Forward. Accumulates parameter gradients;
  // returns d input.
  const Matrix<T>& Backward(const MatrixRef<T>& dout);
  // As Backward, skipping the input gradient (cheaper when x is data).
  void BackwardParamsOnly(const MatrixRef<T>& dout);
  // Only d input, leaving the parameter gradients alone (about half the
  // cost of Backward): for a network held fixed, as Q in SAC's actor loss.
  const Matrix<T>& BackwardInput(const MatrixRef<T>& dout);

  void ZeroGrad();
  // Appends "<prefix>linear<i>/weight|bias" for every layer.
  void AppendParameters(const std::string& prefix, ParamList<T>* list);
  ParamList<T> Parameters(const std::string& prefix = "");

  const MlpSettings& settings() const { return settings_; }
  std::vector<Linear<T>>& layers() { return linear_; }

 private:
  // Through all but layer 0, accumulating parameter gradients if params.
  const Matrix<T>& BackwardHidden(const MatrixRef<T>& dout, bool params);
  MlpSettings settings_;
  std::vector<Linear<T>> linear_;
  std::vector<Activation<T>> act_;  // act_[i] follows linear_[i], i < hidden.size().
};

extern template struct MlpWorkspace<float>;
extern template struct MlpWorkspace<double>;
extern template class Mlp<float>;
extern template class Mlp<double>;

}  // namespace m3po::agent::nn
