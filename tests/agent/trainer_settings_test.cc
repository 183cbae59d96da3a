#include "agent/trainer_settings.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "envs/registry.h"
#include "support/error_of.h"

namespace m3po::agent {
namespace {

using m3po::testing::ErrorOf;

TEST(TrainerSettingsTest, DefaultsAreValidAndFollowTheIssue) {
  const TrainerSettings s;
  EXPECT_NO_THROW(s.Validate());
  EXPECT_EQ(s.gamma, 0.99);
  EXPECT_EQ(s.batch_size, 256);
  EXPECT_EQ(s.policy_lr, 3e-4);
  EXPECT_EQ(s.tau, 0.005);
  EXPECT_EQ(s.random_steps, 5000);
  EXPECT_EQ(s.real_ratio, 0.05);
  EXPECT_EQ(s.model_train_every, 250);
  EXPECT_EQ(s.latent_size, 5);
  EXPECT_EQ(s.kl_weight, 0.1);
  EXPECT_EQ(s.steps_per_epoch, 1000);
  EXPECT_EQ(s.eval_every, 1000);
  EXPECT_EQ(s.eval_episodes, 50);
}

TEST(TrainerSettingsTest, ValidateNamesTheParameter) {
  TrainerSettings s;
  s.gamma = 1.0;
  EXPECT_NE(ErrorOf([&] { s.Validate(); }).find("gamma"), std::string::npos);
  s = TrainerSettings();
  s.algo = "grbal";  // l2a's other name, not one the table accepts.
  EXPECT_NE(ErrorOf([&] { s.Validate(); }).find("algo"), std::string::npos);
  s = TrainerSettings();
  s.l2a.mppi.horizon = 0;
  EXPECT_NE(ErrorOf([&] { s.Validate(); }).find("l2a-mppi-horizon"), std::string::npos);
  s = TrainerSettings();
  s.l2a.model.past = 0;
  EXPECT_NE(ErrorOf([&] { s.Validate(); }).find("l2a-past"), std::string::npos);
  s = TrainerSettings();
  s.elites = 9;
  EXPECT_NE(ErrorOf([&] { s.Validate(); }).find("elites"), std::string::npos);
  s = TrainerSettings();
  s.k_schedule = "fixed:0";
  EXPECT_NE(ErrorOf([&] { s.Validate(); }).find("k-schedule"), std::string::npos);
  s = TrainerSettings();
  EXPECT_EQ(s.eps_pi_reference, "collectors");
  s.eps_pi_reference = "gaussian";
  EXPECT_NE(ErrorOf([&] { s.Validate(); }).find("eps_pi_reference"), std::string::npos);
  for (double bad : {-0.1, 10.5}) {
    s = TrainerSettings();
    EXPECT_EQ(s.eps_pi_resolution, 0.0);  // Definition 2 as printed unless asked.
    s.eps_pi_resolution = bad;
    EXPECT_NE(ErrorOf([&] { s.Validate(); }).find("eps_pi_resolution"), std::string::npos) << bad;
  }
  for (double bad : {-0.1, 2.5}) {
    s = TrainerSettings();
    EXPECT_EQ(s.eps_pi_cell, 0.0);  // Off unless asked.
    s.eps_pi_cell = bad;
    EXPECT_NE(ErrorOf([&] { s.Validate(); }).find("eps_pi_cell"), std::string::npos) << bad;
  }
  s = TrainerSettings();
  s.eps_pi_cell = 0.1;
  EXPECT_NO_THROW(s.Validate());
  s.eps_pi_resolution = 0.3;
  EXPECT_NE(ErrorOf([&] { s.Validate(); }).find("eps_pi_cell must be 0 when eps_pi_resolution is set (0.3)"),
            std::string::npos)
      << ErrorOf([&] { s.Validate(); });
}

TEST(TrainerSettingsTest, SplitOracleModelsNeedOneStepBranches) {
  TrainerSettings s;
  s.model = "oracle-dynamics";
  EXPECT_NO_THROW(s.Validate());
  s.k_schedule = "fixed:5";
  EXPECT_NE(ErrorOf([&] { s.Validate(); }).find("model"), std::string::npos);
  s.k_schedule = "bound:kmax=10";
  EXPECT_NE(ErrorOf([&] { s.Validate(); }).find("fixed:1"), std::string::npos);
  s = TrainerSettings();
  s.model = "oracle-rewards";
  EXPECT_NE(ErrorOf([&] { s.Validate(); }).find("oracle-reward or oracle-dynamics"), std::string::npos);
  s = TrainerSettings();
  s.algo = "sac";
  s.model = "oracle-reward";
  EXPECT_NE(ErrorOf([&] { s.Validate(); }).find("without a model"), std::string::npos);
}

TEST(TrainerSettingsTest, IniRoundTripsEverySetting) {
  TrainerSettings s;
  s.env = "halfcheetah-fwd-bwd";
  s.seed = 12345678901ull;
  s.policy_lr = 1.0 / 3.0;
  s.model_hidden = {32, 16};
  s.k_schedule = "linear:1,25,20,100";
  TrainerSettings back;
  LoadSettingsIni(SettingsToIni(s), "resolved.ini", &back);
  EXPECT_EQ(SettingsToIni(back), SettingsToIni(s));
  EXPECT_EQ(back.policy_lr, s.policy_lr);
  EXPECT_EQ(back.model_hidden, s.model_hidden);
  EXPECT_EQ(back.seed, s.seed);
}

// A config.ini written before `auto` existed says target-entropy = -1000000000
// (then: any value <= -1e8 meant -|A|); it must run again as it ran.
TEST(TrainerSettingsTest, OlderConfigsAutomaticEntropyTargetReadsAsAuto) {
  TrainerSettings s;
  LoadSettingsIni("target-entropy = -1000000000\n", "old/config.ini", &s);
  EXPECT_TRUE(std::isnan(s.target_entropy));
  EXPECT_NE(SettingsToIni(s).find("\ntarget-entropy = auto\n"), std::string::npos);
  ApplySetting("target-entropy", "-1e8", &s);
  EXPECT_TRUE(std::isnan(s.target_entropy));
  ApplySetting("target-entropy", "-99999999", &s);  // A number, however large, is the user's.
  EXPECT_EQ(s.target_entropy, -99999999.0);
  ApplySetting("target_entropy", "-3", &s);
  EXPECT_EQ(s.target_entropy, -3.0);
}

TEST(TrainerSettingsTest, IniErrorsNameFileAndLine) {
  TrainerSettings s;
  EXPECT_NE(ErrorOf([&] { LoadSettingsIni("epochs = 3\n\nbogus = 1\n", "run.ini", &s); }).find("run.ini:3"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { LoadSettingsIni("# c\nepochs = three\n", "run.ini", &s); }).find("run.ini:2"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { LoadSettingsIni("epochs\n", "run.ini", &s); }).find("name = value"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { LoadSettingsIni("seed = -1\n", "run.ini", &s); }).find("seed"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { LoadSettingsIni("epochs = 1\nepochs = 2\n", "r.ini", &s); }).find("already set"),
            std::string::npos);
  LoadSettingsIni("model_hidden = 8, 8  # snake case and a comment\nepochs=7", "run.ini", &s);
  EXPECT_EQ(s.model_hidden, std::vector<int>({8, 8}));
  EXPECT_EQ(s.epochs, 7);
}

TEST(TrainerSettingsTest, SizesAboveTheirLimitsAreRefusedNamingThem) {
  // Each would otherwise allocate, overflow or run for days before failing.
  const struct {
    const char* key;
    const char* value;
    const char* named;
  } cases[] = {
      {"latent-size", "2147483647", "latent_size must be in [1, 1024]"},
      {"ensemble-size", "1000000", "ensemble_size must be in [1, 100]"},
      {"eval-episodes", "5000000", "eval_episodes must be in [1, 1000]"},
      {"policy-hidden", "64,100000", "policy_hidden must be in [1, 4096]"},
      {"model-hidden", "4096,4096,4096", "model_hidden must be at most 16777216 hidden-to-hidden weights"},
      {"encoder-product-hidden", "8,8,8,8,8,8,8,8,8,8,8,8,8,8,8,8,8", "encoder_product_hidden must be at most 16 layers"},
      {"encoder-hidden", "4097", "encoder_hidden must be in [1, 1024]"},
      {"model-hidden", "4096,4096", "ensemble_size x model_hidden must be at most 67108864 hidden-to-hidden weights in "
                                    "all, got 7 x 16777216"},
      {"history-length", "100000", "history_length must be in [1, 1000]"},
      {"batch-size", "1000000", "batch_size must be in [1, 16384]"},
      {"rollouts-per-step", "2000000000", "rollouts_per_step must be in [1, 10000]"},
      {"steps-per-epoch", "2147483647", "steps_per_epoch must be in [1, 10000000]"},
      {"k-schedule", "fixed:1000000", "k_schedule must be at most k = 10000"},
      {"l2a-mppi-samples", "100000", "l2a_mppi_samples * l2a_mppi_horizon must be at most 10000000"},
  };
  for (const auto& c : cases) {
    TrainerSettings s;
    if (std::string(c.key) == "l2a-mppi-samples") s.l2a.mppi.horizon = 1000;
    ApplySetting(c.key, c.value, &s);
    EXPECT_NE(ErrorOf([&] { s.Validate(); }).find(c.named), std::string::npos)
        << c.key << " = " << c.value << ": " << ErrorOf([&] { s.Validate(); });
  }
  // The product of two in-range counts: 10^5 epochs x 10^3 steps, computed without overflow.
  TrainerSettings s;
  s.epochs = 100000;
  EXPECT_EQ("TrainerSettings.epochs * steps_per_epoch must be at most 10000000 environment steps, got 100000 x 1000 = "
            "100000000",
            ErrorOf([&] { s.Validate(); }));
  s.epochs = 10000;  // Exactly the limit.
  EXPECT_NO_THROW(s.Validate());
}

TEST(TrainerSettingsTest, ListsWithEmptyItemsAreRefusedNamingTheSetting) {
  TrainerSettings s;
  for (const char* bad : {"64,", "64,,64", ",64"}) {
    EXPECT_NE(ErrorOf([&] { ApplySetting("policy-hidden", bad, &s); }).find("policy-hidden = '" + std::string(bad) + "'"),
              std::string::npos)
        << bad;
  }
  EXPECT_NE(ErrorOf([&] { LoadSettingsIni("model_hidden = 8,\n", "run.ini", &s); }).find("run.ini:1: model-hidden"),
            std::string::npos);
  ApplySetting("policy-hidden", "64, 32", &s);
  EXPECT_EQ(s.policy_hidden, std::vector<int>({64, 32}));
}

// eps_study is a list of resolutions, parsed when the settings are validated.
TEST(TrainerSettingsTest, EstimatorStudyResolutionsAreCheckedNamingTheSetting) {
  TrainerSettings s;
  EXPECT_TRUE(EpsStudyResolutions(s).empty());
  s.eps_study = "0.03, 0.1,1";
  EXPECT_EQ(EpsStudyResolutions(s), std::vector<double>({0.03, 0.1, 1.0}));
  EXPECT_NO_THROW(s.Validate());
  for (const char* bad : {"0.1,,1", "0.1,x", "0", "-1", "auto", "1e10"}) {
    s.eps_study = bad;
    EXPECT_NE(ErrorOf([&] { s.Validate(); }).find("eps_study"), std::string::npos) << bad;
  }
  s.eps_study = "1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1";
  EXPECT_NE(ErrorOf([&] { s.Validate(); }).find("at most 16"), std::string::npos);
  s.eps_study = "0.1";
  s.algo = "pearl";
  EXPECT_NE(ErrorOf([&] { s.Validate(); }).find("no model errors to study"), std::string::npos);
}

// `auto` takes s and its units from the environment (EnvSpec): point-mass's
// 0.1 in target units, 1 output std on every MuJoCo task; a number takes
// eps_resolution_per_std's units, which alone would be ambiguous with `auto`.
TEST(TrainerSettingsTest, EpsResolutionAutoIsTheEnvironmentsAndANumberIsTheUsers) {
  TrainerSettings s;
  EXPECT_TRUE(std::isnan(s.eps_resolution));
  EXPECT_NE(SettingsToIni(s).find("eps-resolution = auto"), std::string::npos);
  for (const std::string& name : envs::EnvNames()) {
    const envs::ModelErrorResolution r = EpsResolutionOf(s, envs::MakeEnv(name)->Spec());
    if (name == "point-mass") {
      EXPECT_EQ(r.s, 0.1);
      EXPECT_FALSE(r.per_std);
    } else {
      EXPECT_EQ(r.s, 1.0) << name;
      EXPECT_TRUE(r.per_std) << name;
    }
  }
  const envs::EnvSpec cheetah = envs::MakeEnv("halfcheetah-fwd-bwd")->Spec();
  ApplySetting("eps-resolution", "0.3", &s);
  EXPECT_NO_THROW(s.Validate());
  EXPECT_EQ(EpsResolutionOf(s, cheetah).s, 0.3);
  EXPECT_FALSE(EpsResolutionOf(s, cheetah).per_std);
  s.eps_resolution_per_std = 1;
  EXPECT_TRUE(EpsResolutionOf(s, cheetah).per_std);
  ApplySetting("eps-resolution", "auto", &s);
  EXPECT_NE(ErrorOf([&] { s.Validate(); }).find("eps_resolution_per_std"), std::string::npos);
  s = TrainerSettings();
  for (const char* bad : {"0", "-1", "2e9"}) {
    ApplySetting("eps-resolution", bad, &s);
    EXPECT_NE(ErrorOf([&] { s.Validate(); }).find("eps_resolution"), std::string::npos) << bad;
  }
}

}  // namespace
}  // namespace m3po::agent
