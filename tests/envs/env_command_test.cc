// `m3po env ...` run as a user would.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "support/run_command.h"

namespace {

using m3po::testing::RunM3po;

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(EnvCommand, ListNamesEveryEnv) {
  const auto r = RunM3po("env list");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* n : {"point-mass", "halfcheetah-fwd-bwd", "halfcheetah-pier", "ant-fwd-bwd", "ant-crippled-leg",
                        "walker2d-randomparams", "humanoid-direc", "halfcheetah", "hopper"}) {
    // One name a line: "halfcheetah" must be a line of its own, not part of "halfcheetah-fwd-bwd".
    EXPECT_TRUE(Contains("\n" + r.out, "\n" + std::string(n) + "\n")) << n;
  }
}

TEST(EnvCommand, InfoPrintsDimensionsTimestepAndTaskProcess) {
  const auto r = RunM3po("env info walker2d-randomparams");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(Contains(r.out, "observation dim   17")) << r.out;
  EXPECT_TRUE(Contains(r.out, "action dim        6")) << r.out;
  EXPECT_TRUE(Contains(r.out, "0.002 s x frame skip 5 = dt 0.01 s")) << r.out;
  EXPECT_TRUE(Contains(r.out, "1.5^u")) << r.out;
  const auto j = RunM3po("env info humanoid-direc --json");
  ASSERT_EQ(j.exit_code, 0) << j.err;
  EXPECT_TRUE(Contains(j.out, "\"obs_dim\": 45")) << j.out;
  EXPECT_TRUE(Contains(j.out, "\"act_dim\": 17")) << j.out;
  EXPECT_TRUE(Contains(j.out, "\"frame_skip\": 5")) << j.out;
  EXPECT_TRUE(Contains(j.out, "\"model_error_resolution\": 1, \"model_error_resolution_per_std\": true")) << j.out;
  EXPECT_TRUE(Contains(r.out, "model errors      s = 1 x each output's std")) << r.out;
  const auto p = RunM3po("env info point-mass");
  EXPECT_TRUE(Contains(p.out, "model errors      s = 0.1 in target units")) << p.out;
}

TEST(EnvCommand, InfoPrintsTheReferenceAndEveryDeviation) {
  const auto r = RunM3po("env info halfcheetah-pier");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(Contains(r.out, "reference         L2A's HalfCheetahBlocksEnv (iclavera/learning_to_adapt")) << r.out;
  EXPECT_TRUE(Contains(r.out, "deviations        1. each block's friction is drawn too")) << r.out;
  EXPECT_TRUE(Contains(r.out, "                    2. ")) << r.out;  // Numbered, one a line.
  const auto p = RunM3po("env info point-mass");
  ASSERT_EQ(p.exit_code, 0) << p.err;
  EXPECT_TRUE(Contains(p.out, "reference         none: m3po's own task")) << p.out;
  const auto j = RunM3po("env info walker2d-randomparams --json");
  ASSERT_EQ(j.exit_code, 0) << j.err;
  EXPECT_TRUE(Contains(j.out, "\"reference\": \"rand_param_envs' Walker2DRandParamsEnv")) << j.out;
  EXPECT_TRUE(Contains(j.out, "\"deviations\": [\"randomised: the torso's mass")) << j.out;
}

TEST(EnvCommand, RolloutPrintsReturnsAndSwitchesDeterministically) {
  const auto a = RunM3po("env rollout point-mass --policy random --episodes 3 --seed 7");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_TRUE(Contains(a.out, "episodes 3, seed 7")) << a.out;
  EXPECT_TRUE(Contains(a.out, "truncated")) << a.out;
  EXPECT_TRUE(Contains(a.out, ": -x") || Contains(a.out, ": +x")) << a.out;  // A switch line.
  const auto b = RunM3po("env rollout point-mass --policy random --episodes 3 --seed 7");
  EXPECT_EQ(a.out, b.out);
  const auto c = RunM3po("env rollout point-mass --policy random --episodes 3 --seed 8");
  EXPECT_NE(a.out, c.out);
  const auto j = RunM3po("env rollout point-mass --policy zero --json");
  ASSERT_EQ(j.exit_code, 0) << j.err;
  EXPECT_TRUE(Contains(j.out, "\"steps\": 200")) << j.out;
  EXPECT_TRUE(Contains(j.out, "\"switches\": [{\"step\":")) << j.out;
}

TEST(EnvCommand, BadInputExitsNonZeroWithAClearMessage) {
  auto r = RunM3po("env info no-such-env");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(Contains(r.err, "unknown environment 'no-such-env'")) << r.err;
  r = RunM3po("env rollout point-mass --episodes 0");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(Contains(r.err, "--episodes must be >= 1")) << r.err;
  r = RunM3po("env rollout point-mass --policy greedy");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(Contains(r.err, "--policy")) << r.err;
  r = RunM3po("env rollout point-mass --seed -3");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(Contains(r.err, "option '--seed': '-3' is not a decimal integer")) << r.err;
  r = RunM3po("env frobnicate");
  EXPECT_NE(r.exit_code, 0);
  r = RunM3po("env info");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(Contains(r.err, "missing NAME")) << r.err;
}

// The PNG's width and height (IHDR, big-endian at bytes 16 and 20), or 0, 0 for no PNG.
std::pair<int, int> PngSize(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<unsigned char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (b.size() < 24 || std::string(b.begin() + 1, b.begin() + 4) != "PNG") return {0, 0};
  return {(b[18] << 8) | b[19], (b[22] << 8) | b[23]};
}

TEST(EnvCommand, RenderWritesFramesOfARollout) {
  const std::string dir = ::testing::TempDir() + "m3po-render-frames";
  const auto r = RunM3po("env render ant-crippled-leg --policy random --steps 4 --every 2 --width 96 --height 64 --out " +
                         dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(Contains(r.out, "wrote 3 frames (96 x 64) of 4 steps")) << r.out;
  EXPECT_TRUE(Contains(r.out, "step 0: leg ")) << r.out;  // The task at reset.
  for (const char* f : {"frame_00000.png", "frame_00001.png", "frame_00002.png"}) {
    EXPECT_EQ(PngSize(dir + "/" + f), std::make_pair(96, 64)) << f;
    std::remove((dir + "/" + f).c_str());
  }
  EXPECT_EQ(PngSize(dir + "/frame_00003.png"), std::make_pair(0, 0));

  auto bad = RunM3po("env render point-mass --out " + dir);
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_TRUE(Contains(bad.err, "not a MuJoCo env")) << bad.err;
  bad = RunM3po("env render hopper");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_TRUE(Contains(bad.err, "missing --out")) << bad.err;
  bad = RunM3po("env render hopper --every 0 --out " + dir);
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_TRUE(Contains(bad.err, "--every must be >= 1")) << bad.err;
  bad = RunM3po("env render hopper --width 0 --out " + dir);
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_TRUE(Contains(bad.err, "--width/--height")) << bad.err;
}

TEST(EnvCommand, MissingAssetNamesTheFile) {
  const std::string cmd = "env info ant-fwd-bwd";
  // M3PO_ASSET_DIR pointing at an empty folder: the error names the missing file.
  setenv("M3PO_ASSET_DIR", "/nonexistent-m3po-assets", 1);
  const auto bad = RunM3po(cmd);
  unsetenv("M3PO_ASSET_DIR");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_TRUE(Contains(bad.err, "/nonexistent-m3po-assets/ant.xml")) << bad.err;
}

}  // namespace
