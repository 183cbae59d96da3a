// A GRU cell unrolled over a history window, with backpropagation through
// time. Gate equations as PyTorch's nn.GRU (Cho et al., 2014):
//   r = sigmoid(x W_ir + b_ir + h W_hr + b_hr)
//   z = sigmoid(x W_iz + b_iz + h W_hz + b_hz)
//   n = tanh(x W_in + b_in + r * (h W_hn + b_hn))
//   h' = (1 - z) * n + z * h
// with the three gates stacked as [r | z | n] in W_i (in x 3H), W_h (H x 3H),
// b_i, b_h (1 x 3H).
//
// Sequences. x is (n x T * in), batch-major and column-major, step t in
// columns [t * in, (t + 1) * in) (the layout of agent::HistoryWindows). Rows
// of different lengths batch together by LEFT padding: row i's real steps are
// the last lengths(i) of the T slots. On padded slots the hidden state is
// held (h stays at h0 = 0 until the first real step), so a row's final state
// equals that of its unpadded sequence and a row with length 0 returns 0.
#pragma once

#include <random>
#include <string>

#include <Eigen/Core>

#include "agent/nn/types.h"

namespace m3po::agent::nn {

template <typename T>
class Gru {
 public:
  // Weights and biases ~ U(-1/sqrt(H), 1/sqrt(H)) as PyTorch.
  Gru(int input, int hidden, std::mt19937_64& rng);

  // x: (n x steps * input); lengths: (n) in [0, steps], or empty for all
  // rows full length. Returns the final hidden state (n x hidden). Caches
  // what Backward needs.
  const Matrix<T>& Forward(const MatrixRef<T>& x, int steps, const Eigen::Ref<const Eigen::VectorXi>& lengths);
  // d_final: (n x hidden), gradient w.r.t. the returned final state.
  // Accumulates parameter gradients (BPTT); returns dx (n x steps * input).
  const Matrix<T>& Backward(const MatrixRef<T>& d_final);
  // As Backward without dx (x is data, as in the context encoder and the
  // meta-model): saves one (n x 3H x input) product per step.
  void BackwardParamsOnly(const MatrixRef<T>& d_final);

  // One inference step without caches: h <- GRU(h, x) for every row
  // (n x hidden, updated in place). gates is a caller-owned workspace.
  void Step(const MatrixRef<T>& x, Matrix<T>* h, Matrix<T>* gates) const;

  void ZeroGrad();
  // Appends "<prefix>w_input", "w_hidden" (decayed), "b_input", "b_hidden".
  void AppendParameters(const std::string& prefix, ParamList<T>* list);

  int input() const { return static_cast<int>(wi_.rows()); }
  int hidden() const { return static_cast<int>(wh_.rows()); }

 private:
  void BackwardThroughTime(const MatrixRef<T>& d_final, bool input_grad);

  Matrix<T> wi_, wh_, bi_, bh_, dwi_, dwh_, dbi_, dbh_;
  // Caches of the last Forward, per step t in column blocks of width H
  // (h_prev: state entering step t; r, z, n: gates; hn: h W_hn + b_hn).
  int steps_ = 0;
  Matrix<T> x_, h_prev_, r_, z_, n_, hn_, mask_, h_;
  // Backward and Forward work buffers.
  Matrix<T> gi_, gh_, dgi_, dgh_, dh_, dx_;
};

extern template class Gru<float>;
extern template class Gru<double>;

}  // namespace m3po::agent::nn
