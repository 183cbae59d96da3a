#include "envs/render.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "envs/half_cheetah.h"
#include "tests/envs/test_util.h"

namespace m3po::envs {
namespace {

// The cheetah drawn from the side: the picture holds the sky, the floor and
// the cheetah's own colours, and moves when the cheetah does.
TEST(Render, DrawsTheEnvAndWritesPng) {
  HalfCheetahEnv env;
  env.Reset(1);
  RenderSettings s;
  s.width = 160;
  s.height = 120;
  OffscreenRenderer renderer(env.Model(), s);
  std::vector<std::uint8_t> first, later;
  renderer.Render(env.Model(), env.Data(), first);
  ASSERT_EQ(first.size(), 160u * 120u * 3u);
  // The limbs' colour (0.9, 0.6, 0.6) shaded: reddish pixels, red well above blue.
  int reddish = 0;
  for (size_t p = 0; p < first.size(); p += 3) reddish += first[p] > first[p + 2] + 40 && first[p] > 90;
  EXPECT_GT(reddish, 20);
  for (int t = 0; t < 20; ++t) env.Step(Eigen::VectorXd::Constant(6, t % 2 ? 1.0 : -1.0));
  renderer.Render(env.Model(), env.Data(), later);
  EXPECT_NE(first, later);

  const std::string path = ::testing::TempDir() + "m3po-render-test.png";
  WritePng(path, s.width, s.height, later);
  std::ifstream in(path, std::ios::binary);
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 33u);
  // PNG signature, then the IHDR chunk: width and height big-endian at bytes 16 and 20.
  EXPECT_EQ(std::string(bytes.begin() + 1, bytes.begin() + 4), "PNG");
  EXPECT_EQ((bytes[18] << 8) | bytes[19], 160);
  EXPECT_EQ((bytes[22] << 8) | bytes[23], 120);
  std::remove(path.c_str());
}

TEST(Render, BadInputIsAClearError) {
  RenderSettings s;
  s.width = 0;
  EXPECT_THROW(s.Validate(), std::invalid_argument);
  HalfCheetahEnv env;
  RenderSettings body;
  body.track_body = "no-such-body";
  try {
    OffscreenRenderer r(env.Model(), body);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("track_body"), std::string::npos) << e.what();
  }
  EXPECT_THROW(WritePng("/nonexistent-m3po-dir/x.png", 1, 1, {0, 0, 0}), RenderError);
  EXPECT_THROW(WritePng("/tmp/x.png", 2, 1, {0, 0, 0}), std::invalid_argument);
}

}  // namespace
}  // namespace m3po::envs
