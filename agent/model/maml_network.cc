#include "agent/model/maml_network.h"

#include <cmath>
#include <stdexcept>

namespace m3po::agent {

template <typename T>
void MamlParams<T>::ZeroLike(const MamlParams& o) {
  w.resize(o.w.size());
  b.resize(o.b.size());
  for (size_t l = 0; l < o.w.size(); ++l) {
    w[l].setZero(o.w[l].rows(), o.w[l].cols());
    b[l].setZero(o.b[l].rows(), o.b[l].cols());
  }
}

template <typename T>
void MamlParams<T>::SetSum(const MamlParams& a, T s, const MamlParams& c) {
  if (w.size() != a.w.size()) ZeroLike(a);
  for (size_t l = 0; l < a.w.size(); ++l) {
    w[l] = a.w[l] + s * c.w[l];
    b[l] = a.b[l] + s * c.b[l];
  }
}

template <typename T>
double MamlParams<T>::SquaredNorm() const {
  double s = 0;
  for (size_t l = 0; l < w.size(); ++l)
    s += w[l].template cast<double>().squaredNorm() + b[l].template cast<double>().squaredNorm();
  return s;
}

template <typename T>
bool MamlParams<T>::AllFinite() const {
  for (size_t l = 0; l < w.size(); ++l)
    if (!w[l].allFinite() || !b[l].allFinite()) return false;
  return true;
}

template <typename T>
nn::ParamList<T> MamlParams<T>::List(MamlParams* grad) {
  nn::ParamList<T> list;
  for (size_t l = 0; l < w.size(); ++l) {
    const std::string name = "linear" + std::to_string(l);
    list.push_back({name + "/weight", &w[l], grad ? &grad->w[l] : nullptr, true});
    list.push_back({name + "/bias", &b[l], grad ? &grad->b[l] : nullptr, false});
  }
  return list;
}

template <typename T>
MamlNetwork<T>::MamlNetwork(std::vector<int> widths, nn::ActivationKind activation)
    : widths_(std::move(widths)), activation_(activation) {
  if (widths_.size() < 2) throw std::invalid_argument("MamlNetwork: widths needs input and output sizes");
  for (int w : widths_)
    if (w < 1) throw std::invalid_argument("MamlNetwork: every width must be >= 1, got " + std::to_string(w));
  if (activation_ != nn::ActivationKind::kRelu && activation_ != nn::ActivationKind::kTanh) {
    throw std::invalid_argument(std::string("MamlNetwork: activation must be relu or tanh, got ") +
                                nn::ActivationName(activation_));
  }
}

template <typename T>
MamlParams<T> MamlNetwork<T>::Initial(std::mt19937_64& rng) const {
  MamlParams<T> p;
  for (size_t l = 0; l + 1 < widths_.size(); ++l) {
    const double bound = 1.0 / std::sqrt(static_cast<double>(widths_[l]));
    std::uniform_real_distribution<double> u(-bound, bound);
    nn::Matrix<T> w(widths_[l], widths_[l + 1]), b(1, widths_[l + 1]);
    for (int j = 0; j < w.cols(); ++j)
      for (int i = 0; i < w.rows(); ++i) w(i, j) = static_cast<T>(u(rng));
    for (int j = 0; j < b.cols(); ++j) b(0, j) = static_cast<T>(u(rng));
    p.w.push_back(std::move(w));
    p.b.push_back(std::move(b));
  }
  return p;
}

template <typename T>
void MamlNetwork<T>::Activate(const nn::Matrix<T>& z, nn::Matrix<T>* a) const {
  if (activation_ == nn::ActivationKind::kRelu) {
    *a = z.cwiseMax(T(0));
  } else {
    *a = z.array().tanh().matrix();
  }
}

template <typename T>
void MamlNetwork<T>::Derivative(const nn::Matrix<T>& a, nn::Matrix<T>* d) const {
  if (activation_ == nn::ActivationKind::kRelu) {
    *d = (a.array() > T(0)).template cast<T>().matrix();
  } else {
    *d = (T(1) - a.array().square()).matrix();
  }
}

template <typename T>
void MamlNetwork<T>::Infer(const MamlParams<T>& p, const nn::MatrixRef<T>& x, nn::Matrix<T>* out) {
  const int L = p.layers();
  const nn::Matrix<T>* in = nullptr;
  for (int l = 0; l < L; ++l) {
    nn::Matrix<T>& z = l == L - 1 ? *out : infer_[l % 2];
    if (l == 0) {
      z.noalias() = x * p.w[0];
    } else {
      z.noalias() = *in * p.w[l];
    }
    z.rowwise() += p.b[l].row(0);
    if (l < L - 1) {
      if (activation_ == nn::ActivationKind::kRelu) {
        z = z.cwiseMax(T(0));
      } else {
        z = z.array().tanh().matrix();
      }
    }
    in = &z;
  }
}

template <typename T>
void MamlNetwork<T>::Forward(const MamlParams<T>& p, const nn::MatrixRef<T>& x, Tape* tape) {
  const int L = p.layers();
  tape->a.resize(L);
  tape->z.resize(L);
  tape->a[0] = x;
  for (int l = 0; l < L; ++l) {
    tape->z[l].noalias() = tape->a[l] * p.w[l];
    tape->z[l].rowwise() += p.b[l].row(0);
    if (l < L - 1) Activate(tape->z[l], &tape->a[l + 1]);
  }
}

template <typename T>
double MamlNetwork<T>::Backward(const MamlParams<T>& p, const nn::MatrixRef<T>& t, Tape* tape, MamlParams<T>* grad) {
  const int L = p.layers();
  if (grad->layers() != L) grad->ZeroLike(p);
  tape->g.resize(L);
  tape->dh.resize(L);
  deriv_.resize(L);
  const nn::Matrix<T>& y = tape->z[L - 1];
  const double count = static_cast<double>(y.rows()) * y.cols();
  tape->g[L - 1] = (y - t) * static_cast<T>(2.0 / count);
  const double loss = (y - t).template cast<double>().squaredNorm() / count;
  for (int l = L - 1; l >= 0; --l) {
    grad->w[l].noalias() = tape->a[l].transpose() * tape->g[l];
    grad->b[l] = tape->g[l].colwise().sum();
    if (l > 0) {
      tape->dh[l - 1].noalias() = tape->g[l] * p.w[l].transpose();
      Derivative(tape->a[l], &deriv_[l]);
      tape->g[l - 1] = tape->dh[l - 1].cwiseProduct(deriv_[l]);
    }
  }
  return loss;
}

template <typename T>
void MamlNetwork<T>::HessianVector(const MamlParams<T>& p, const Tape& tape, const MamlParams<T>& v,
                                   MamlParams<T>* hv) {
  const int L = p.layers();
  if (hv->layers() != L) hv->ZeroLike(p);
  ra_.resize(L);
  rz_.resize(L);
  rg_.resize(L);
  deriv_.resize(L);
  // Forward: R{z_l} = R{a_l} W_l + a_l V_l + 1 Vb_l, R{a_{l+1}} = f'(z_l) R{z_l}, R{a_0} = 0.
  for (int l = 0; l < L; ++l) {
    rz_[l].noalias() = tape.a[l] * v.w[l];
    rz_[l].rowwise() += v.b[l].row(0);
    if (l > 0) rz_[l].noalias() += ra_[l] * p.w[l];
    if (l < L - 1) {
      Derivative(tape.a[l + 1], &deriv_[l + 1]);
      ra_[l + 1] = deriv_[l + 1].cwiseProduct(rz_[l]);
    }
  }
  // Backward: R{g_out} = (2 / n d) R{y}; R{dW_l} = R{a_l}^T g_l + a_l^T R{g_l};
  // R{dh} = R{g_l} W_l^T + g_l V_l^T; R{g_{l-1}} = R{dh} f'(z) + dh f''(z) R{z}.
  const nn::Matrix<T>& y = tape.z[L - 1];
  rg_[L - 1] = rz_[L - 1] * static_cast<T>(2.0 / (static_cast<double>(y.rows()) * y.cols()));
  for (int l = L - 1; l >= 0; --l) {
    hv->w[l].noalias() = tape.a[l].transpose() * rg_[l];
    if (l > 0) hv->w[l].noalias() += ra_[l].transpose() * tape.g[l];
    hv->b[l] = rg_[l].colwise().sum();
    if (l > 0) {
      rdh_.noalias() = rg_[l] * p.w[l].transpose();
      rdh_.noalias() += tape.g[l] * v.w[l].transpose();
      rg_[l - 1] = rdh_.cwiseProduct(deriv_[l]);
      if (activation_ == nn::ActivationKind::kTanh) {
        const auto& a = tape.a[l].array();  // tanh(z_{l-1}); f'' = -2 a (1 - a^2).
        rg_[l - 1].array() -= T(2) * tape.dh[l - 1].array() * a * (T(1) - a.square()) * rz_[l - 1].array();
      }
    }
  }
}

template <typename T>
double MamlNetwork<T>::LossAndGrad(const MamlParams<T>& p, const nn::MatrixRef<T>& x, const nn::MatrixRef<T>& t,
                                   MamlParams<T>* grad) {
  Forward(p, x, &inner_);
  return Backward(p, t, &inner_, grad);
}

template <typename T>
typename MamlNetwork<T>::TaskLosses MamlNetwork<T>::AccumulateMetaGradient(
    const MamlParams<T>& p, const nn::MatrixRef<T>& x_in, const nn::MatrixRef<T>& t_in,
    const nn::MatrixRef<T>& x_out, const nn::MatrixRef<T>& t_out, T alpha, bool first_order, T scale,
    MamlParams<T>* meta_grad) {
  TaskLosses losses;
  Forward(p, x_in, &inner_);
  losses.pre = Backward(p, t_in, &inner_, &inner_grad_);
  adapted_.SetSum(p, -alpha, inner_grad_);  // The inner step.
  Forward(adapted_, x_out, &outer_);
  losses.post = Backward(adapted_, t_out, &outer_, &outer_grad_);
  if (!first_order) HessianVector(p, inner_, outer_grad_, &hv_);
  for (int l = 0; l < p.layers(); ++l) {
    meta_grad->w[l] += scale * outer_grad_.w[l];
    meta_grad->b[l] += scale * outer_grad_.b[l];
    if (!first_order) {
      meta_grad->w[l] -= (scale * alpha) * hv_.w[l];
      meta_grad->b[l] -= (scale * alpha) * hv_.b[l];
    }
  }
  return losses;
}

template struct MamlParams<float>;
template struct MamlParams<double>;
template class MamlNetwork<float>;
template class MamlNetwork<double>;

}  // namespace m3po::agent
