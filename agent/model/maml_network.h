// The MLP of L2A's dynamics model (Nagabandi et al. 2019, GrBAL) as pure
// functions of an explicit parameter set, so that MAML (Finn et al. 2017) can
// evaluate the same network at theta and at the adapted theta' = theta -
// alpha grad L_in(theta) and differentiate the post-adaptation loss through
// the inner step.
//
// Loss. Every loss here is the mean squared error over all entries,
// L = 1 / (n d) sum (y - t)^2, as the repository's tf.reduce_mean(square(.)).
//
// Meta-gradient (MAML, second order). With g_in = grad L_in(theta),
// theta' = theta - alpha g_in and v = grad L_out(theta'):
//   d L_out(theta') / d theta = (I - alpha H_in(theta)) v,
// where H_in v is the exact Hessian-vector product of the inner loss, computed
// with Pearlmutter's R-operator (1994) through the forward and backward passes
// (ReLU has f'' = 0 almost everywhere; tanh uses f'' = -2 y (1 - y^2)). The
// first-order variant (FOMAML) drops the H_in v term.
//
// Shapes are batch-major: x (n x input), targets (n x output). Layer l maps
// a_l (n x in_l) to z_l = a_l W_l + 1 b_l, and a_{l+1} = f(z_l) except after
// the last layer, whose z is the output. A network instance owns only
// scratch buffers (resized when the batch size changes); it is not
// thread-safe. Instantiated for float (training, acting) and double
// (finite-difference tests).
#pragma once

#include <random>
#include <string>
#include <vector>

#include "agent/nn/activation.h"
#include "agent/nn/types.h"

namespace m3po::agent {

// One set of weights (in x out) and biases (1 x out) per layer.
template <typename T>
struct MamlParams {
  std::vector<nn::Matrix<T>> w, b;

  int layers() const { return static_cast<int>(w.size()); }
  // Same shapes as o, all zero.
  void ZeroLike(const MamlParams& o);
  // this <- a + s * b (shapes must agree; no allocation once sized).
  void SetSum(const MamlParams& a, T s, const MamlParams& b);
  // sum of squares of every entry, in double.
  double SquaredNorm() const;
  bool AllFinite() const;
  // "linear<l>/weight|bias" entries pointing at value and grad, for nn::Adam and nn::EncodeParameters.
  nn::ParamList<T> List(MamlParams* grad);
};

template <typename T>
class MamlNetwork {
 public:
  // widths: input, hidden..., output (>= 2 entries, each >= 1); activation
  // kRelu or kTanh (std::invalid_argument otherwise).
  MamlNetwork(std::vector<int> widths, nn::ActivationKind activation);

  // PyTorch's nn.Linear initialisation, U(-1/sqrt(in), 1/sqrt(in)) for W and b.
  MamlParams<T> Initial(std::mt19937_64& rng) const;

  // y = f_p(x) (n x output), without caches. The reference lives in *out.
  void Infer(const MamlParams<T>& p, const nn::MatrixRef<T>& x, nn::Matrix<T>* out);

  // L(p) on (x, t) and its gradient (overwrites *grad). Returns L.
  double LossAndGrad(const MamlParams<T>& p, const nn::MatrixRef<T>& x, const nn::MatrixRef<T>& t,
                     MamlParams<T>* grad);

  // One task of the meta-batch: the inner step on (x_in, t_in) with rate
  // alpha, then the loss of the adapted parameters on (x_out, t_out).
  // Adds scale * d L_out(theta') / d theta to *meta_grad (which must be sized
  // like p), second order unless first_order. Returns {L_in(theta), L_out(theta')}.
  struct TaskLosses {
    double pre = 0, post = 0;
  };
  TaskLosses AccumulateMetaGradient(const MamlParams<T>& p, const nn::MatrixRef<T>& x_in,
                                    const nn::MatrixRef<T>& t_in, const nn::MatrixRef<T>& x_out,
                                    const nn::MatrixRef<T>& t_out, T alpha, bool first_order, T scale,
                                    MamlParams<T>* meta_grad);

  const std::vector<int>& widths() const { return widths_; }

 private:
  // What one forward and backward pass keeps: a[l] (input of layer l), z[l],
  // g[l] = dL/dz_l and dh[l] = dL/da_{l+1} (l < L - 1).
  struct Tape {
    std::vector<nn::Matrix<T>> a, z, g, dh;
  };
  void Forward(const MamlParams<T>& p, const nn::MatrixRef<T>& x, Tape* tape);
  // Backward from the MSE against t; returns the loss, writes *grad.
  double Backward(const MamlParams<T>& p, const nn::MatrixRef<T>& t, Tape* tape, MamlParams<T>* grad);
  // *hv = H v of the loss whose Forward/Backward left *tape (R-operator).
  void HessianVector(const MamlParams<T>& p, const Tape& tape, const MamlParams<T>& v, MamlParams<T>* hv);
  void Activate(const nn::Matrix<T>& z, nn::Matrix<T>* a) const;
  // f'(z) from a = f(z) (both activations allow it).
  void Derivative(const nn::Matrix<T>& a, nn::Matrix<T>* d) const;

  std::vector<int> widths_;
  nn::ActivationKind activation_;
  Tape inner_, outer_;
  MamlParams<T> inner_grad_, adapted_, outer_grad_, hv_;
  std::vector<nn::Matrix<T>> ra_, rz_, rg_, deriv_;  // R-operator scratch.
  nn::Matrix<T> infer_[2];                           // Infer's hidden activations.
  nn::Matrix<T> rdh_;
};

extern template struct MamlParams<float>;
extern template struct MamlParams<double>;
extern template class MamlNetwork<float>;
extern template class MamlNetwork<double>;

}  // namespace m3po::agent
