// eps_pi by the collector's age (agent/policy_age.h) against closed forms, and
// a saved run read without touching its folder (agent/saved_run.h).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "agent/policy_age.h"
#include "agent/saved_run.h"
#include "agent/trainer.h"
#include "estimators/gaussian.h"
#include "support/temp_dir.h"

#include "tiny_trainer_settings.h"

namespace m3po::agent {
namespace {

// A 1-D record: `uniform` uniform steps, then Gaussian collectors N(mu_i, 1)
// with mu_i = 0.01 * age_i, and pi_phi = N(0, 1) everywhere. The per-step TV of
// equal-variance Gaussians is 2 Phi(|mu| / 2) - 1, their KL mu^2 / 2.
struct Fixture {
  long uniform = 300, gaussian = 1700;
  CollectionRecord record{1};
  Fixture() {
    const long n = uniform + gaussian;
    for (long i = 0; i < n; ++i) {
      if (i < uniform) {
        record.AppendUniform();
      } else {
        Eigen::VectorXf mean(1), log_std = Eigen::VectorXf::Zero(1);
        mean(0) = static_cast<float>(0.01 * static_cast<double>(n - i));
        record.AppendGaussian(mean, log_std);
      }
    }
  }
  HeadsAt Heads() const {
    return [this](const std::vector<long>& steps) {
      const long n = static_cast<long>(steps.size());
      PolicyHeads h;
      h.mean_pi = Eigen::MatrixXd::Zero(n, 1);
      h.log_std_pi = Eigen::MatrixXd::Zero(n, 1);
      h.mean_d.resize(n, 1);
      h.log_std_d.resize(n, 1);
      h.uniform.resize(n);
      for (long i = 0; i < n; ++i) {
        const long s = steps[static_cast<size_t>(i)];
        h.uniform(i) = record.IsUniform(s) ? 1 : 0;
        h.mean_d(i, 0) = record.Mean(s)(0);
        h.log_std_d(i, 0) = record.LogStd(s)(0);
      }
      return h;
    };
  }
};

double Phi(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

TEST(PolicyAgeTest, RowsFollowTheAgesAndMatchTheClosedForms) {
  const Fixture f;
  PolicyAgeSettings s;
  s.edges = {10, 100, 1000, 5000};
  s.histories = 1000;
  s.policy_shift.mc_samples = 512;
  std::mt19937_64 rng(7);
  const std::vector<PolicyAgeRow> rows = PolicyShiftByAge(f.record, f.Heads(), s, rng);
  ASSERT_EQ(rows.size(), 7u);  // uniform, 5 age ranges, all.

  // The uniform steps are the oldest 300: ages 1701..2000.
  EXPECT_EQ(rows[0].collector, PolicyAgeRow::Collector::kUniform);
  EXPECT_EQ(rows[0].min_age, 1701);
  EXPECT_EQ(rows[0].max_age, 2000);
  EXPECT_EQ(rows[0].steps, 300);
  EXPECT_EQ(rows[0].sampled, 300);  // Fewer than histories: each once.
  // KL(U || N(0, 1)) of the pre-tanh uniform law (logistic, scale 1/2): E u^2 = pi^2 / 12, entropy 2 - log 2.
  const double kl_uniform = -(2.0 - std::log(2.0)) + 0.5 * std::log(2.0 * M_PI) + M_PI * M_PI / 24.0;
  EXPECT_NEAR(rows[0].values.kl, kl_uniform, 1e-9);
  EXPECT_TRUE(std::isnan(rows[0].mean_shift));  // No Gaussian collector to compare means with.

  // (youngest, oldest, steps): pi_phi's steps are ages 1..1700, so the range [1000, 5000) ends at 1700.
  const long ranges[5][3] = {{1, 9, 9}, {10, 99, 90}, {100, 999, 900}, {1000, 1700, 701}, {0, 0, 0}};
  for (int b = 0; b < 5; ++b) {
    const PolicyAgeRow& r = rows[static_cast<size_t>(b + 1)];
    SCOPED_TRACE("range " + std::to_string(b));
    EXPECT_EQ(r.collector, PolicyAgeRow::Collector::kPolicy);
    EXPECT_EQ(r.min_age, ranges[b][0]);
    EXPECT_EQ(r.steps, ranges[b][2]);
    if (r.steps == 0) {
      EXPECT_EQ(r.max_age, 0);
      EXPECT_EQ(r.sampled, 0);
      EXPECT_TRUE(std::isnan(r.values.tv_mean));
      continue;
    }
    EXPECT_EQ(r.max_age, ranges[b][1]);
    ASSERT_EQ(r.sampled, r.steps);  // Every step once, so the exact means are over the same steps.
    double tv = 0, kl = 0, tv_max = 0, shift = 0;
    for (long age = r.min_age; age < r.min_age + r.steps; ++age) {
      const double mu = static_cast<float>(0.01 * static_cast<double>(age));  // As the record stores it.
      shift += std::abs(mu);
      tv += 2 * Phi(std::abs(mu) / 2) - 1;
      kl += mu * mu / 2;
      tv_max = std::max(tv_max, 2 * Phi(std::abs(mu) / 2) - 1);
    }
    tv /= static_cast<double>(r.steps);
    kl /= static_cast<double>(r.steps);
    EXPECT_NEAR(r.values.tv_mean, tv, 4 * r.values.tv_mean_std_error + 1e-4);
    EXPECT_NEAR(r.values.kl, kl, 1e-6 * std::max(1.0, kl));
    EXPECT_NEAR(r.mean_shift, shift / static_cast<double>(r.steps), 1e-9);
    EXPECT_DOUBLE_EQ(r.pi_std, 1.0);
    EXPECT_LE(r.values.eps_pi, tv_max + 4 * r.values.eps_pi_std_error);
  }
  // Older collectors are further from pi_phi here, by construction.
  EXPECT_LT(rows[1].values.tv_mean, rows[2].values.tv_mean);
  EXPECT_LT(rows[2].values.tv_mean, rows[3].values.tv_mean);

  // All steps, sampled with replacement as the run's eps_pi samples them.
  EXPECT_EQ(rows[6].collector, PolicyAgeRow::Collector::kAll);
  EXPECT_EQ(rows[6].steps, 2000);
  EXPECT_EQ(rows[6].sampled, 1000);
  EXPECT_EQ(rows[6].min_age, 1);
  EXPECT_EQ(rows[6].max_age, 2000);
}

TEST(PolicyAgeTest, SameSeedSameRowsAndLargeRowsAreSampled) {
  const Fixture f;
  PolicyAgeSettings s;
  s.histories = 64;
  std::mt19937_64 a(3), b(3);
  const auto ra = PolicyShiftByAge(f.record, f.Heads(), s, a), rb = PolicyShiftByAge(f.record, f.Heads(), s, b);
  ASSERT_EQ(ra.size(), rb.size());
  for (size_t i = 0; i < ra.size(); ++i) {
    EXPECT_EQ(ra[i].sampled, rb[i].sampled);
    if (ra[i].sampled > 0) {
      EXPECT_EQ(ra[i].values.tv_mean, rb[i].values.tv_mean);
    }
    EXPECT_LE(ra[i].sampled, 64);
  }
  EXPECT_EQ(ra[0].sampled, 64);  // 300 uniform steps, 64 drawn.
}

TEST(PolicyAgeTest, BadSettingsAreRefusedByName) {
  const Fixture f;
  std::mt19937_64 rng(1);
  for (const std::vector<long>& edges : std::vector<std::vector<long>>{{}, {1, 10}, {10, 10}, {100, 10}}) {
    PolicyAgeSettings s;
    s.edges = edges;
    EXPECT_THROW(PolicyShiftByAge(f.record, f.Heads(), s, rng), std::invalid_argument);
  }
  PolicyAgeSettings s;
  s.histories = 1;
  try {
    PolicyShiftByAge(f.record, f.Heads(), s, rng);
    FAIL() << "histories 1 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("histories"), std::string::npos) << e.what();
  }
  // Non-finite heads are an error, not a row of nan.
  const HeadsAt bad = [&](const std::vector<long>& steps) {
    PolicyHeads h = f.Heads()(steps);
    h.mean_pi(0, 0) = std::nan("");
    return h;
  };
  EXPECT_THROW(PolicyShiftByAge(f.record, bad, PolicyAgeSettings(), rng), std::runtime_error);
}

std::map<std::string, std::string> Listing(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    std::ifstream in(e.path(), std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    files[e.path().filename().string()] = s.str();
  }
  return files;
}

TEST(SavedRunTest, ReadsARunWithoutTouchingItsFolder) {
  m3po::testing::TempDir tmp;
  const std::string dir = tmp.path() + "/run";
  TrainerSettings s = testing::TinyPointMass("m3po");
  s.epochs = 2;
  s.steps_per_epoch = 100;
  s.random_steps = 50;
  s.rollout_every = 50;
  s.model_train_every = 50;
  s.eval_every = 100;
  s.eval_episodes = 1;
  s.seed = 5;
  double eps_pi = 0;
  {
    Trainer t(s, dir);
    t.Run(nullptr);
    eps_pi = t.estimates().eps_pi;
  }
  const auto before = Listing(dir);
  {
    SavedRun run(dir);
    EXPECT_EQ(run.trainer().samples(), 200);
    EXPECT_EQ(run.trainer().epoch(), 2);
    ASSERT_NE(run.trainer().estimator(), nullptr);
    EXPECT_EQ(run.trainer().estimator()->collection().NumSteps(), 200);
    EXPECT_EQ(run.trainer().estimates().eps_pi, eps_pi);
    // The copy's heads are the run's: the uniform steps are flagged, pi_phi's are finite.
    TransitionBatch scratch;
    PolicyHeads heads;
    EXPECT_TRUE(CollectorHeadsAt(run.trainer().d_env(), run.trainer().estimator()->collection(), {0, 49, 50, 199},
                                 run.trainer().sac(), scratch, &heads));
    EXPECT_EQ(heads.uniform, (Eigen::VectorXi(4) << 1, 1, 0, 0).finished());
  }
  EXPECT_EQ(Listing(dir), before);  // No lock, no log, no byte changed.

  EXPECT_THROW(SavedRun(tmp.path() + "/none"), std::invalid_argument);
  std::filesystem::remove(dir + "/checkpoint.bin");
  try {
    SavedRun again(dir);
    FAIL() << "a folder without checkpoint.bin was read";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(dir + ": no checkpoint.bin"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace m3po::agent
