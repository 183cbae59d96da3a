#include "agent/sac.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "agent/context_encoder.h"
#include "agent/nn/parameters.h"
#include "agent/nn/serialize.h"
#include "agent/squashed_gaussian.h"

namespace m3po::agent {

void SacSettings::Validate() const {
  policy.Validate();
  for (size_t i = 0; i < critic_hidden.size(); ++i)
    if (critic_hidden[i] < 1)
      throw std::invalid_argument("SacSettings.critic_hidden[" + std::to_string(i) + "] must be >= 1, got " +
                                  std::to_string(critic_hidden[i]));
  auto in01 = [](double v, const char* name) {
    if (!(v >= 0 && v <= 1))
      throw std::invalid_argument(std::string("SacSettings.") + name + " must be in [0, 1], got " + std::to_string(v));
  };
  in01(discount, "discount");
  in01(tau, "tau");
  auto positive = [](double v, const char* name) {
    if (!(v > 0))
      throw std::invalid_argument(std::string("SacSettings.") + name + " must be > 0, got " + std::to_string(v));
  };
  positive(actor_lr, "actor_lr");
  positive(critic_lr, "critic_lr");
  positive(encoder_lr, "encoder_lr");
  positive(alpha_lr, "alpha_lr");
  positive(initial_alpha, "initial_alpha");
  if (!(kl_weight >= 0)) throw std::invalid_argument("SacSettings.kl_weight must be >= 0, got " + std::to_string(kl_weight));
  if (std::isinf(target_entropy))
    throw std::invalid_argument("SacSettings.target_entropy must be finite (or NaN for -|A|)");
  if (batch_size < 1) throw std::invalid_argument("SacSettings.batch_size must be >= 1, got " + std::to_string(batch_size));
}

namespace {

const SacSettings& Checked(const SacSettings& s) {
  s.Validate();
  return s;
}

nn::MlpSettings CriticMlp(const WindowLayout& l, const SacSettings& s) {
  nn::MlpSettings m;
  m.input = l.obs_dim + l.act_dim + s.policy.encoder.latent_dim;
  m.hidden = s.critic_hidden;
  m.output = 1;
  m.activation = s.critic_activation;
  return m;
}

nn::AdamSettings AdamWith(double lr) {
  nn::AdamSettings a;
  a.learning_rate = lr;
  return a;
}

template <typename T>
nn::ParamList<T> Pair(nn::Mlp<T>& a, const std::string& pa, nn::Mlp<T>& b, const std::string& pb) {
  nn::ParamList<T> list;
  a.AppendParameters(pa, &list);
  b.AppendParameters(pb, &list);
  return list;
}

template <typename T>
bool AllFinite(const nn::ParamList<T>& list) {
  for (const auto& p : list)
    if (!p.value->allFinite()) return false;
  return true;
}

template <typename T>
void Append(nn::ParamList<T>* dst, const nn::ParamList<T>& src) {
  dst->insert(dst->end(), src.begin(), src.end());
}

}  // namespace

template <typename T>
SacT<T>::SacT(const WindowLayout& layout, const Eigen::VectorXd& action_low, const Eigen::VectorXd& action_high,
              const SacSettings& settings, std::uint64_t seed)
    : settings_(Checked(settings)),
      layout_(layout),
      init_rng_(seed),
      policy_(layout, action_low, action_high, settings.policy, init_rng_),
      q1_(CriticMlp(layout, settings), init_rng_),
      q2_(CriticMlp(layout, settings), init_rng_),
      q1_target_(CriticMlp(layout, settings), init_rng_),
      q2_target_(CriticMlp(layout, settings), init_rng_),
      log_alpha_(Matrix::Constant(1, 1, static_cast<T>(std::log(settings.initial_alpha)))),
      log_alpha_grad_(Matrix::Zero(1, 1)),
      target_entropy_(std::isnan(settings.target_entropy) ? -static_cast<double>(layout.act_dim)
                                                          : settings.target_entropy),
      critic_params_(Pair(q1_, "q1/", q2_, "q2/")),
      actor_params_(policy_.ActorParameters("policy/")),
      encoder_params_(policy_.EncoderParameters("policy/")),
      target_params_(Pair(q1_target_, "q1/", q2_target_, "q2/")),
      alpha_params_({{"log_alpha", &log_alpha_, &log_alpha_grad_, false}}),
      critic_opt_(critic_params_, AdamWith(settings.critic_lr)),
      actor_opt_(actor_params_, AdamWith(settings.actor_lr)),
      encoder_opt_(encoder_params_, AdamWith(settings.encoder_lr)),
      alpha_opt_(alpha_params_, AdamWith(settings.alpha_lr)) {
  nn::CopyParameters(critic_params_, target_params_);
  Resize(settings_.batch_size);
}

template <typename T>
double SacT<T>::alpha() const {
  return std::exp(static_cast<double>(log_alpha_(0, 0)));
}

template <typename T>
void SacT<T>::Resize(int n) {
  if (n == n_) return;
  n_ = n;
  const int od = layout_.obs_dim, ad = layout_.act_dim, ld = policy_.latent_dim();
  next_window_.Resize(layout_, n);
  a_unit_.resize(n, ad);
  z_next_.resize(n, ld);
  eps_z_next_.resize(n, ld);
  x_next_.resize(n, od + ld);
  eps_u_next_.resize(n, ad);
  q_in_.resize(n, od + ad + ld);
  target_.resize(n, 1);
  z_.resize(n, ld);
  eps_z_.resize(n, ld);
  x_.resize(n, od + ld);
  eps_u_.resize(n, ad);
  q1_pi_.resize(n, 1);
  q2_pi_.resize(n, 1);
  dq1_.resize(n, 1);
  dq2_.resize(n, 1);
  dy_.resize(n, ad);
  dlogp_.resize(n, 1);
  q1_value_.resize(n, 1);
  q2_value_.resize(n, 1);
  dz_.resize(n, ld);
}

template <typename T>
void SacT<T>::ZeroAllGrads() {
  nn::ZeroGrads(critic_params_);
  nn::ZeroGrads(actor_params_);
  nn::ZeroGrads(encoder_params_);
  log_alpha_grad_.setZero();
}

template <typename T>
SacStats SacT<T>::Compute(const TransitionBatchT<T>& batch, std::mt19937_64& rng) {
  if (batch.layout() != layout_) throw std::invalid_argument("Sac::Update: batch layout differs from the agent's");
  batch.Validate();
  const int n = batch.rows();
  if (n < 1) throw std::invalid_argument("Sac::Update: empty batch");
  Resize(n);
  const int od = layout_.obs_dim, ad = layout_.act_dim, ld = policy_.latent_dim();
  const T inv_n = T(1) / static_cast<T>(n);
  const T alpha = std::exp(log_alpha_(0, 0));
  const T gamma = static_cast<T>(settings_.discount);
  ContextEncoderT<T>& enc = policy_.encoder();
  SacStats st;
  st.alpha = static_cast<double>(alpha);
  ZeroAllGrads();

  // 1. Target y (no gradients): z' from the window of o_{t+1}, a' ~ pi(o', z').
  AdvanceWindows(batch.window, batch.obs, batch.action, batch.reward, &next_window_);
  enc.Forward(next_window_);
  FillStandardNormal(rng, &eps_z_next_);
  z_next_.array() = enc.mean().array() + enc.log_std().array().exp() * eps_z_next_.array();
  x_next_.leftCols(od) = batch.next_obs;
  x_next_.rightCols(ld) = z_next_;
  policy_.ActorForward(x_next_);
  FillStandardNormal(rng, &eps_u_next_);
  SquashedGaussianSample<T>(policy_.actor_mean(), policy_.actor_log_std(), eps_u_next_, &y_next_, &logp_next_);
  q_in_.leftCols(od) = batch.next_obs;
  q_in_.middleCols(od, ad) = y_next_;
  q_in_.rightCols(ld) = z_next_;
  const Matrix& q1t = q1_target_.Forward(q_in_);
  const Matrix& q2t = q2_target_.Forward(q_in_);
  target_.array() = batch.reward.array() + gamma * (T(1) - batch.done.array()) *
                                               (q1t.array().min(q2t.array()) - alpha * logp_next_.array());
  st.target_mean = static_cast<double>(target_.mean());

  // 2. z ~ p(z | window) with the encoder's caches kept for step 5.
  enc.Forward(batch.window);
  FillStandardNormal(rng, &eps_z_);
  z_.array() = enc.mean().array() + enc.log_std().array().exp() * eps_z_.array();

  // 3. Actor and temperature (z detached; Q held fixed: only its input
  //    gradient is computed).
  x_.leftCols(od) = batch.obs;
  x_.rightCols(ld) = z_;
  policy_.ActorForward(x_);
  FillStandardNormal(rng, &eps_u_);
  SquashedGaussianSample<T>(policy_.actor_mean(), policy_.actor_log_std(), eps_u_, &y_pi_, &logp_pi_);
  q_in_.leftCols(od) = batch.obs;
  q_in_.middleCols(od, ad) = y_pi_;
  q_in_.rightCols(ld) = z_;
  q1_pi_ = q1_.Forward(q_in_);
  q2_pi_ = q2_.Forward(q_in_);
  const T logp_mean = logp_pi_.mean();
  st.actor_loss = static_cast<double>(alpha * logp_mean - q1_pi_.array().min(q2_pi_.array()).mean());
  st.entropy = -static_cast<double>(logp_mean);
  // The gradient of min(Q1, Q2) goes to the smaller one (Q1 on ties).
  dq1_.array() = (q1_pi_.array() <= q2_pi_.array()).template cast<T>() * (-inv_n);
  dq2_.array() = (q1_pi_.array() > q2_pi_.array()).template cast<T>() * (-inv_n);
  dy_ = q1_.BackwardInput(dq1_).middleCols(od, ad);
  dy_ += q2_.BackwardInput(dq2_).middleCols(od, ad);
  dlogp_.setConstant(alpha * inv_n);
  SquashedGaussianBackward<T>(policy_.actor_log_std(), eps_u_, y_pi_, dy_, dlogp_, &dmean_, &dlog_std_);
  policy_.ActorBackward(dmean_, dlog_std_, nullptr);
  const T alpha_err = logp_mean + static_cast<T>(target_entropy_);
  st.alpha_loss = -static_cast<double>(log_alpha_(0, 0) * alpha_err);
  if (settings_.learn_alpha) log_alpha_grad_(0, 0) = -alpha_err;

  // 4. Critics on the batch's actions, with gradients into z.
  policy_.ToUnit(batch.action, &a_unit_);
  q_in_.middleCols(od, ad) = a_unit_;
  q1_value_ = q1_.Forward(q_in_);
  q2_value_ = q2_.Forward(q_in_);
  st.q1_mean = static_cast<double>(q1_value_.mean());
  st.q2_mean = static_cast<double>(q2_value_.mean());
  st.critic_loss = static_cast<double>(((q1_value_ - target_).squaredNorm() + (q2_value_ - target_).squaredNorm()) *
                                       inv_n);
  dq1_ = (T(2) * inv_n) * (q1_value_ - target_);
  dq2_ = (T(2) * inv_n) * (q2_value_ - target_);
  dz_ = q1_.Backward(dq1_).rightCols(ld);
  dz_ += q2_.Backward(dq2_).rightCols(ld);

  // 5. Encoder: critic gradient through z = mu + e^s eps, plus the weighted KL.
  dmu_z_ = dz_;
  ds_z_.resize(n, ld);
  ds_z_.array() = dz_.array() * (z_.array() - enc.mean().array());
  st.kl = static_cast<double>(KlToStandardNormal<T>(enc.mean(), enc.log_std(), static_cast<T>(settings_.kl_weight),
                                                    &dmu_z_, &ds_z_));
  enc.Backward(dmu_z_, ds_z_);

  st.critic_grad_norm = nn::GlobalGradNorm(critic_params_);
  st.actor_grad_norm = nn::GlobalGradNorm(actor_params_);
  st.encoder_grad_norm = nn::GlobalGradNorm(encoder_params_);
  st.finite = std::isfinite(st.critic_loss) && std::isfinite(st.actor_loss) && std::isfinite(st.alpha_loss) &&
              std::isfinite(st.kl) && std::isfinite(st.critic_grad_norm) && std::isfinite(st.actor_grad_norm) &&
              std::isfinite(st.encoder_grad_norm) && std::isfinite(static_cast<double>(log_alpha_grad_(0, 0)));
  return st;
}

template <typename T>
SacStats SacT<T>::ComputeGradients(const TransitionBatchT<T>& batch, std::mt19937_64& rng) {
  return Compute(batch, rng);
}

template <typename T>
SacStats SacT<T>::Update(const TransitionBatchT<T>& batch, std::mt19937_64& rng) {
  SacStats st = Compute(batch, rng);
  if (!st.finite) {
    ZeroAllGrads();
    return st;
  }
  critic_opt_.Step();
  encoder_opt_.Step();
  actor_opt_.Step();
  if (settings_.learn_alpha) alpha_opt_.Step();
  nn::PolyakUpdate(critic_params_, target_params_, settings_.tau);
  ++updates_;
  st.applied = true;
  st.parameters_finite = ParametersFinite();
  return st;
}

template <typename T>
bool SacT<T>::ParametersFinite() {
  return AllFinite(critic_params_) && AllFinite(actor_params_) && AllFinite(encoder_params_) &&
         AllFinite(target_params_) && log_alpha_.allFinite();
}

template <typename T>
nn::ParamList<T> SacT<T>::StateList() {
  nn::ParamList<T> list;
  Append(&list, critic_params_);
  Append(&list, actor_params_);
  Append(&list, encoder_params_);
  Append(&list, alpha_params_);
  for (auto& p : target_params_) list.push_back({"target/" + p.name, p.value, nullptr, false});
  Append(&list, critic_opt_.MomentParameters());
  Append(&list, actor_opt_.MomentParameters());
  Append(&list, encoder_opt_.MomentParameters());
  Append(&list, alpha_opt_.MomentParameters());
  return list;
}

namespace {
// Counters are stored in double (exact up to 2^53).
constexpr int kCounters = 5;
}  // namespace

template <typename T>
std::string SacT<T>::EncodeState() {
  const std::string params = nn::EncodeParameters(StateList());
  nn::Matrix<double> counters(1, kCounters);
  counters << static_cast<double>(critic_opt_.step_count()), static_cast<double>(actor_opt_.step_count()),
      static_cast<double>(encoder_opt_.step_count()), static_cast<double>(alpha_opt_.step_count()),
      static_cast<double>(updates_);
  const std::string counts = nn::EncodeParameters<double>({{"sac/counters", &counters, nullptr, false}});
  const std::uint64_t size = params.size();
  std::string out(sizeof(size), '\0');
  std::memcpy(out.data(), &size, sizeof(size));
  return out + params + counts;
}

template <typename T>
void SacT<T>::DecodeState(const std::string& bytes, const std::string& what) {
  std::uint64_t size = 0;
  if (bytes.size() < sizeof(size)) throw std::runtime_error(what + ": truncated SAC state");
  std::memcpy(&size, bytes.data(), sizeof(size));
  if (size > bytes.size() - sizeof(size)) throw std::runtime_error(what + ": truncated SAC state");
  // Decode into copies first so a bad image leaves this object untouched.
  nn::Matrix<double> counters(1, kCounters);
  nn::DecodeParameters<double>(bytes.substr(sizeof(size) + size), {{"sac/counters", &counters, nullptr, false}},
                               what);
  nn::DecodeParameters(bytes.substr(sizeof(size), size), StateList(), what);
  critic_opt_.set_step_count(static_cast<long>(counters(0, 0)));
  actor_opt_.set_step_count(static_cast<long>(counters(0, 1)));
  encoder_opt_.set_step_count(static_cast<long>(counters(0, 2)));
  alpha_opt_.set_step_count(static_cast<long>(counters(0, 3)));
  updates_ = static_cast<long>(counters(0, 4));
}

template <typename T>
void SacT<T>::Save(const std::string& path) {
  // The same atomic write as nn::SaveParameters, on the combined image.
  const std::string bytes = EncodeState();
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) throw std::runtime_error("Sac::Save: cannot write " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error("Sac::Save: cannot rename to " + path);
}

template <typename T>
void SacT<T>::Load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("Sac::Load: cannot read " + path);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  DecodeState(bytes, path);
}

template class SacT<float>;
template class SacT<double>;

}  // namespace m3po::agent
