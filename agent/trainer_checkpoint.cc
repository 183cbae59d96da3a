// Trainer's checkpoint (DIR/checkpoint.bin, agent/checkpoint.h): every field
// of the run's state listed once (VisitState) for writing and for resuming.
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "agent/checkpoint.h"
#include "agent/result_neutral_settings.h"
#include "agent/trainer.h"
#include "common/byte_io.h"
#include "common/file_io.h"
#include "common/ini.h"

namespace m3po::agent {
namespace {

// 2: pi_D, live estimates and slope points; 3: estimators' own generator; 4: per-depth errors;
// 5: one listing of the fields (VisitState), the estimator's section, a whole-file checksum;
// 6: the policy that collected each D_env step, the previous estimates, eps_pi's standard errors;
// 7: common/byte_io.h throughout (env states with u64 lengths and u8 flags, integer Adam step counts).
constexpr std::uint32_t kCheckpointVersion = 7;

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// l2a's model and the current episode's MPPI plan.
struct L2aSection {
  L2aController& controller;
  Eigen::MatrixXf& nominal;
  void Save(common::ByteWriter& w) const {
    w.String(controller.model().EncodeState());
    w.Vector(std::vector<float>(nominal.data(), nominal.data() + nominal.size()));
  }
  void Load(common::ByteReader& r) {
    controller.model().DecodeState(r.String(), "l2a model");
    const std::vector<float> plan = r.Vector<float>();
    if (static_cast<long>(plan.size()) != nominal.size()) r.Fail("l2a plan has the wrong size");
    nominal = Eigen::Map<const Eigen::MatrixXf>(plan.data(), nominal.rows(), nominal.cols());
  }
};

// The run directory's config.ini must say what the checkpoint's settings
// say: a hand-edited or swapped config.ini would otherwise be shown as the
// run's settings while the checkpoint's are used. The thread count may differ
// (a resume may change it; the results do not depend on it).
void CheckConfigAgrees(const std::string& dir, const TrainerSettings& saved) {
  const std::string path = dir + "/config.ini";
  if (!std::filesystem::exists(path)) {
    throw std::invalid_argument("--resume " + dir + ": no config.ini there (every run writes it when it starts)");
  }
  TrainerSettings config;
  LoadSettingsIni(common::ReadFile(path, "config.ini"), path, &config);
  const std::vector<common::IniEntry> a = common::ParseIni(SettingsToIni(config), path);
  const std::vector<common::IniEntry> b = common::ParseIni(SettingsToIni(saved), "checkpoint");
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].value != b[i].value && !IsResultNeutral(a[i].key)) {
      throw std::invalid_argument("--resume " + dir + ": config.ini sets " + a[i].key + " = " + a[i].value +
                                  " but the checkpoint's run has " + b[i].key + " = " + b[i].value +
                                  "; nothing was changed (restore config.ini, or start a new run with --out)");
    }
  }
}

}  // namespace

std::unique_ptr<Trainer> Trainer::Resume(const std::string& dir, std::optional<int> threads) {
  const std::string path = dir + "/checkpoint.bin";
  if (!std::filesystem::exists(path)) {
    throw std::invalid_argument("--resume " + dir + ": no checkpoint.bin there (was a first epoch completed?)");
  }
  const std::string body = common::VerifiedBody(common::ReadFile(path), path);
  common::ByteReader r(body, path);
  r.Tag("m3po-checkpoint");
  const auto version = r.Pod<std::uint32_t>();
  if (version != kCheckpointVersion) {
    r.Fail("checkpoint version " + std::to_string(version) + ", this build reads version " +
           std::to_string(kCheckpointVersion) + " (resume it with the build that wrote it)");
  }
  TrainerSettings settings;
  LoadSettingsIni(r.String(), path + " (settings)", &settings);
  CheckConfigAgrees(dir, settings);
  if (threads) settings.threads = *threads;  // Validated with the rest by the constructor.
  std::unique_ptr<Trainer> t(new Trainer(settings, dir, true));
  t->LoadCheckpoint();
  return t;
}

// Every field of the run's state, listed once for both directions (agent/checkpoint.h).
template <typename Archive>
void Trainer::VisitState(Archive& a) {
  a.Tag("loop");
  a.Pod(epoch_);
  a.Pod(decision_.k);
  a.Pod(decision_.model_weight);
  a.Pod(episodes_started_);
  a.Bool(episode_open_);
  a.Pod(since_fit_);
  a.Pod(since_rollout_);
  a.Bool(model_fitted_);
  a.Pod(fit_stats_.train_loss);
  a.Pod(fit_stats_.holdout_loss);
  a.Pod(fit_stats_.gradient_steps);
  a.Pod(q_loss_sum_);
  a.Pod(policy_loss_sum_);
  a.Pod(alpha_);
  a.Pod(loss_count_);
  guard_.Visit(a);
  a.Pod(last_return_);
  a.Pod(wall_offset_);
  a.Rng(rng_, "training generator");
  EnvSection env{*env_};
  a.Section(env);
  a.Section(d_env_);
  a.Section(d_model_);
  a.Tag("sac");
  // The last good policy: saved at each checkpoint, the state non-finite updates fall back to.
  EncodedSection sac{[&] { return last_good_sac_; },
                     [&](const std::string& bytes, common::ByteReader&) {
                       last_good_sac_ = bytes;
                       sac_->DecodeState(bytes, CheckpointPath() + " (policy)");
                     }};
  a.Section(sac);
  a.Tag("model");
  if (model_) {
    EncodedSection model{[&] { return model_->EncodeState(); },
                         [&](const std::string& bytes, common::ByteReader&) {
                           model_->DecodeState(bytes, CheckpointPath() + " (model)");
                           last_good_model_ = bytes;
                         }};
    a.Section(model);
  }
  if (estimator_) a.Section(*estimator_);
  if (l2a_) {
    a.Tag("l2a");
    L2aSection l2a{*l2a_, nominal_};
    a.Section(l2a);
  }
  a.Section(log_);
  if (study_log_) a.Section(*study_log_);  // Present exactly when the saved settings have eps_study.
  a.Tag("end");
}

void Trainer::SaveCheckpoint() {
  last_good_sac_ = sac_->EncodeState();
  common::ByteWriter w;
  w.Tag("m3po-checkpoint");
  w.Pod(kCheckpointVersion);
  w.String(SettingsToIni(settings_));
  CheckpointWriter a(w);
  const double wall = wall_offset_;
  wall_offset_ += Seconds(session_start_);  // The saved offset includes this session.
  VisitState(a);
  wall_offset_ = wall;
  common::WriteFileAtomically(CheckpointPath(), common::WithChecksum(w.Take()));
}

void Trainer::LoadCheckpoint() {
  const std::string path = CheckpointPath();
  const std::string body = common::VerifiedBody(common::ReadFile(path), path);
  common::ByteReader r(body, path);
  r.Tag("m3po-checkpoint");
  r.Pod<std::uint32_t>();
  r.String();  // Settings: already read by Resume.
  CheckpointReader a(r);
  VisitState(a);
  CheckCounters(r);
  log_.Write();  // Drops rows written after this checkpoint by the killed session.
  if (study_log_) study_log_->Write();
}

// A checksum proves the file is the one written, not that its writer was
// right: the counters must also describe a run these settings can produce,
// checked before anything in the directory is rewritten.
void Trainer::CheckCounters(const common::ByteReader& r) const {
  const TrainerSettings& s = settings_;
  const auto require = [&](bool ok, const std::string& what) {
    if (!ok) r.Fail("inconsistent counters: " + what);
  };
  // Written only when an epoch ends, so with 1..N epochs done and exactly E steps each in D_env.
  require(epoch_ >= 1 && epoch_ <= s.epochs,
          "epoch " + std::to_string(epoch_) + " is outside [1, " + std::to_string(s.epochs) + "]");
  require(samples() == static_cast<long>(epoch_) * s.steps_per_epoch,
          "D_env holds " + std::to_string(samples()) + " steps, " + std::to_string(epoch_) + " epochs of " +
              std::to_string(s.steps_per_epoch) + " make " + std::to_string(static_cast<long>(epoch_) * s.steps_per_epoch));
  // One evaluation row every eval_every samples (Trainer::EnvStep).
  require(static_cast<long>(log_.lines().size()) == samples() / s.eval_every,
          std::to_string(log_.lines().size()) + " progress rows for " + std::to_string(samples()) +
              " samples evaluated every " + std::to_string(s.eval_every));
  require(episodes_started_ >= 1 && episodes_started_ <= samples(),
          "episodes started " + std::to_string(episodes_started_) + " is outside [1, samples]");
  require(since_fit_ >= 0 && since_fit_ <= samples(), "steps since the model fit " + std::to_string(since_fit_));
  require(since_rollout_ >= 0 && since_rollout_ <= samples() + s.rollout_every,
          "steps since the rollouts " + std::to_string(since_rollout_));
  require(loss_count_ >= 0 && loss_count_ <= samples() * s.policy_updates_per_step,
          "policy update count " + std::to_string(loss_count_));
  require(decision_.k >= 1 && decision_.k <= schedule_.MaxK(),
          "k = " + std::to_string(decision_.k) + " is outside [1, " + std::to_string(schedule_.MaxK()) + "]");
  require(decision_.model_weight >= 0 && decision_.model_weight <= 1, "model weight outside [0, 1]");
  require(guard_.Consistent(), "non-finite update counts");
  require(std::isfinite(wall_offset_) && wall_offset_ >= 0, "wall time offset");
}

}  // namespace m3po::agent
