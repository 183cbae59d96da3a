#include "agent/data/branch_store.h"

#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>

namespace m3po::agent {
namespace {

WindowLayout Layout(int h) {
  WindowLayout l;
  l.obs_dim = 1;
  l.act_dim = 1;
  l.horizon = h;
  return l;
}

// Real episode: o_t = t, a_t = 100 + t, r_t = t.
EpisodeStore RealEpisodes(int h, int len) {
  EpisodeStore s(Layout(h));
  s.BeginEpisode(Eigen::VectorXf::Constant(1, 0.0f));
  for (int t = 0; t < len; ++t) {
    s.Append(Eigen::VectorXf::Constant(1, 100.0f + t), static_cast<float>(t), Eigen::VectorXf::Constant(1, t + 1.0f),
             false);
  }
  return s;
}

// A fictitious branch of length len: o'_j = -(j + 1) - 1000 * id, a_j = -100 - j, r_j = -j.
void AddBranch(BranchStore& b, StepIndex start, int len, int id, bool terminal_last = false) {
  Eigen::MatrixXf a(len, 1), o(len, 1);
  Eigen::VectorXf r(len);
  std::vector<std::uint8_t> done(len, 0);
  for (int j = 0; j < len; ++j) {
    a(j, 0) = -100.0f - j;
    o(j, 0) = -(j + 1.0f) - 1000.0f * id;
    r(j) = -static_cast<float>(j);
  }
  if (terminal_last) done[len - 1] = 1;
  b.AddBranch(start, a, r, o, done);
}

TEST(BranchStoreTest, BranchStartsAtTheRealObservationAndChainsItsSteps) {
  const EpisodeStore env = RealEpisodes(8, 10);
  BranchStore b(env, 100);
  AddBranch(b, {0, 6}, 3, 0, true);
  ASSERT_EQ(b.NumSteps(), 3);
  const BranchStep first = b.Oldest();
  EXPECT_EQ(b.Depth(first), 0);
  EXPECT_FLOAT_EQ(b.Observation(first)(0), 6.0f);  // o_6 from D_env.
  EXPECT_FLOAT_EQ(b.Observation(first + 1)(0), -1.0f);
  EXPECT_FLOAT_EQ(b.Observation(first + 2)(0), -2.0f);
  EXPECT_FLOAT_EQ(b.NextObservation(first + 2)(0), -3.0f);
  EXPECT_TRUE(b.Terminated(first + 2));
  EXPECT_FALSE(b.Terminated(first + 1));
  EXPECT_EQ(b.Start(first + 2).t, 6);
  EXPECT_EQ(b.BranchLength(first + 1), 3);
}

TEST(BranchStoreTest, WindowIsRealPrefixFollowedByFictitiousSteps) {
  const EpisodeStore env = RealEpisodes(4, 10);
  BranchStore b(env, 100);
  AddBranch(b, {0, 6}, 3, 0);
  HistoryWindows w;
  w.Resize(env.layout(), 1);
  // Depth 2 at t0 = 6: real steps 4, 5, then fictitious steps 0, 1.
  EXPECT_EQ(b.FillWindow(b.Oldest() + 2, w, 0), 4);
  w.Validate();
  EXPECT_FLOAT_EQ(w.Slot(0)(0, 0), 4.0f);
  EXPECT_FLOAT_EQ(w.Slot(0)(0, 1), 104.0f);
  EXPECT_FLOAT_EQ(w.Slot(1)(0, 0), 5.0f);
  EXPECT_FLOAT_EQ(w.Slot(2)(0, 0), 6.0f);     // Fictitious step 0 acts at the real o_6 ...
  EXPECT_FLOAT_EQ(w.Slot(2)(0, 1), -100.0f);  // ... with the policy's action.
  EXPECT_FLOAT_EQ(w.Slot(3)(0, 0), -1.0f);
  EXPECT_FLOAT_EQ(w.Slot(3)(0, 2), -1.0f);    // r of fictitious step 1.
  // The window of a branch's first step equals D_env's window of its start.
  HistoryWindows real;
  real.Resize(env.layout(), 1);
  env.FillWindow(0, 6, real, 0);
  b.FillWindow(b.Oldest(), w, 0);
  EXPECT_EQ(w.steps, real.steps);
  EXPECT_EQ(w.mask, real.mask);
}

// A policy batch mixes D_env rows with D_model rows (Algorithm 2, line 11; the real-data ratio):
// a branch that repeats D_env's own steps (an exact model, D_env's actions) must give D_env's
// transition rows exactly, window, o, a, r, o' and done, at every depth.
TEST(BranchStoreTest, ABranchRepeatingDEnvsStepsGivesDEnvsRows) {
  const EpisodeStore env = RealEpisodes(4, 10);
  BranchStore b(env, 100);
  const int t0 = 5, len = 3;
  Eigen::MatrixXf a(len, 1), o(len, 1);
  Eigen::VectorXf r(len);
  for (int j = 0; j < len; ++j) {
    a(j, 0) = 100.0f + (t0 + j);
    r(j) = static_cast<float>(t0 + j);
    o(j, 0) = t0 + j + 1.0f;
  }
  b.AddBranch({0, t0}, a, r, o, std::vector<std::uint8_t>(len, 0));
  TransitionBatch from_env, from_model;
  from_env.Resize(env.layout(), len);
  from_model.Resize(env.layout(), len);
  for (int j = 0; j < len; ++j) {
    env.FillTransition({0, t0 + j}, from_env, j);
    b.FillTransition(b.Oldest() + j, from_model, j);
  }
  EXPECT_EQ(from_model.window.steps, from_env.window.steps);
  EXPECT_EQ(from_model.window.mask, from_env.window.mask);
  EXPECT_EQ(from_model.window.length, from_env.window.length);
  EXPECT_EQ(from_model.obs, from_env.obs);
  EXPECT_EQ(from_model.action, from_env.action);
  EXPECT_EQ(from_model.reward, from_env.reward);
  EXPECT_EQ(from_model.next_obs, from_env.next_obs);
  EXPECT_EQ(from_model.done, from_env.done);
}

TEST(BranchStoreTest, ShortPrefixIsPadded) {
  const EpisodeStore env = RealEpisodes(5, 10);
  BranchStore b(env, 100);
  AddBranch(b, {0, 1}, 2, 0);
  HistoryWindows w;
  w.Resize(env.layout(), 1);
  EXPECT_EQ(b.FillWindow(b.Oldest() + 1, w, 0), 2);
  w.Validate();
  EXPECT_FLOAT_EQ(w.Slot(3)(0, 0), 0.0f);   // real o_0
  EXPECT_FLOAT_EQ(w.Slot(3)(0, 1), 100.0f);
  EXPECT_FLOAT_EQ(w.Slot(4)(0, 0), 1.0f);   // real o_1, fictitious action
  EXPECT_FLOAT_EQ(w.Slot(4)(0, 1), -100.0f);
}

TEST(BranchStoreTest, FifoEvictsWholeBranchesOldestFirst) {
  const EpisodeStore env = RealEpisodes(4, 10);
  BranchStore b(env, 7);
  AddBranch(b, {0, 1}, 3, 0);
  AddBranch(b, {0, 2}, 3, 1);
  EXPECT_EQ(b.NumSteps(), 6);
  AddBranch(b, {0, 3}, 3, 2);  // 9 > 7: the first branch goes, not a part of the second.
  EXPECT_EQ(b.NumSteps(), 6);
  EXPECT_EQ(b.Depth(b.Oldest()), 0);
  EXPECT_EQ(b.Start(b.Oldest()).t, 2);
  // Every stored step's window is intact after wrapping around the ring.
  HistoryWindows w;
  w.Resize(env.layout(), 1);
  for (BranchStep s = b.Oldest(); s < b.Oldest() + b.NumSteps(); ++s) {
    b.FillWindow(s, w, 0);
    const int j = b.Depth(s);
    const int id = b.Start(s).t - 1;
    if (j > 0) {
      EXPECT_FLOAT_EQ(w.Slot(3)(0, 0), j == 1 ? b.Start(s).t : -(j - 1.0f) - 1000.0f * id) << s;
    }
    EXPECT_FLOAT_EQ(b.NextObservation(s)(0), -(j + 1.0f) - 1000.0f * id) << s;
  }
  EXPECT_THROW(b.Depth(b.Oldest() - 1), std::out_of_range);
  EXPECT_THROW(AddBranch(b, {0, 1}, 8, 3), std::invalid_argument);
}

TEST(BranchStoreTest, SamplesOnlyStoredSteps) {
  const EpisodeStore env = RealEpisodes(4, 10);
  BranchStore b(env, 5);
  for (int i = 0; i < 6; ++i) AddBranch(b, {0, i}, 2, i);
  std::mt19937_64 rng(1);
  for (int i = 0; i < 1000; ++i) {
    const BranchStep s = b.Sample(rng);
    EXPECT_GE(s, b.Oldest());
    EXPECT_LT(s, b.Oldest() + b.NumSteps());
  }
}

TEST(BranchStoreTest, SaveLoadRoundTrips) {
  const EpisodeStore env = RealEpisodes(4, 10);
  BranchStore b(env, 7);
  for (int i = 0; i < 4; ++i) AddBranch(b, {0, i}, 3, i);
  common::ByteWriter w;
  b.Save(w);
  BranchStore c(env, 7);
  common::ByteReader r(w.bytes(), "test");
  c.Load(r);
  ASSERT_EQ(c.NumSteps(), b.NumSteps());
  ASSERT_EQ(c.Oldest(), b.Oldest());
  for (BranchStep s = b.Oldest(); s < b.Oldest() + b.NumSteps(); ++s) {
    EXPECT_EQ(c.Observation(s), b.Observation(s));
    EXPECT_EQ(c.Action(s), b.Action(s));
  }
  BranchStore d(env, 8);
  common::ByteReader r2(w.bytes(), "test");
  EXPECT_THROW(d.Load(r2), std::runtime_error);
}

}  // namespace
}  // namespace m3po::agent
