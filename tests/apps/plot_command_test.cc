// m3po plot, run as a user would: images, the CSV beside them, and errors.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "plots/image_check.h"
#include "support/run_command.h"
#include "support/temp_dir.h"

namespace m3po::testing {
namespace {

const std::string kLogs = std::string(M3PO_TEST_DATA_DIR) + "/logs/";

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(PlotCommandTest, ContourPanelWritesPngCsvAndScript) {
  TempDir dir;
  const CommandResult r =
      RunM3po("plot contour --theorem 3 --panel --k-max 20 --eps-steps 21 --out " + dir.path() + "/fig5b.png");
  ASSERT_EQ(0, r.exit_code) << r.err;
  EXPECT_TRUE(Contains(r.out, "gamma 0.9, 0.99, 0.999")) << r.out;
  EXPECT_TRUE(Contains(r.out, "wrote " + dir.path() + "/fig5b.png")) << r.out;
  EXPECT_EQ("fig5b.csv fig5b.gp fig5b.png", dir.Listing());
  const PngInfo png = ReadPngHeader(dir.path() + "/fig5b.png");
  EXPECT_TRUE(png.valid);
  EXPECT_EQ(1500, png.width);  // 500 per panel by default.
  EXPECT_EQ(450, png.height);
  EXPECT_TRUE(Contains(ReadFile(dir.path() + "/fig5b.csv"), "gamma,k,eps_m_prime,eps_pi,C,argmin_k\n"));
}

TEST(PlotCommandTest, ContourSvgIsWellFormed) {
  TempDir dir;
  const CommandResult r = RunM3po("plot contour --theorem 2 --gamma 0.99 --k-max 10 --eps-steps 11 --width 640 "
                                  "--height 480 --out " + dir.path() + "/c.svg");
  ASSERT_EQ(0, r.exit_code) << r.err;
  EXPECT_EQ("", SvgProblem(dir.path() + "/c.svg"));
}

TEST(PlotCommandTest, BoundCompareAndCurvesDrawPngs) {
  TempDir dir;
  const std::string cases[] = {
      "plot bound --theorem 1 --out " + dir.path() + "/fig9.png",
      "plot compare --theorem 3 --gamma 0.99 --eps-pi 0.3 --eps-m-prime 0.1 --out " + dir.path() + "/cmp.png",
      "plot curves --runs " + kLogs + "m3po_s0 " + kLogs + "m3po_s1 " + kLogs + "pearl_s0 --metric eps_m --out " +
          dir.path() + "/curves.png",
  };
  for (const std::string& args : cases) {
    const CommandResult r = RunM3po(args);
    ASSERT_EQ(0, r.exit_code) << args << "\n" << r.err;
    const std::string image = args.substr(args.rfind(' ') + 1);
    const PngInfo png = ReadPngHeader(image);
    EXPECT_TRUE(png.valid) << args;
    EXPECT_GT(png.width, 0);
  }
  const CommandResult curves = RunM3po(cases[2]);
  EXPECT_TRUE(Contains(curves.out, "m3po / point-mass: 2 seeds, 3 points")) << curves.out;
  EXPECT_TRUE(Contains(curves.out, "pearl/point-mass: no measured eps_m (all nan), not drawn")) << curves.out;
}

TEST(PlotCommandTest, StudyPrintsTheSummaryAndDrawsEachResolution) {
  TempDir dir;
  const CommandResult r = RunM3po("plot study --runs " + kLogs + "study_s0 --metric eps_pi --out " + dir.path() + "/pi.png");
  ASSERT_EQ(0, r.exit_code) << r.err;
  EXPECT_TRUE(Contains(r.out, "plot study: eps_pi, units pre-tanh, joint, 1 run")) << r.out;
  // s = 0.1: values 1 and 0.75, one inside (0.05, 0.95); by hand in tests/plots/study_test.cc.
  EXPECT_TRUE(Contains(r.out, "         0.1     1       2  0.8750")) << r.out;
  EXPECT_TRUE(ReadPngHeader(dir.path() + "/pi.png").valid);
  const CommandResult bad = RunM3po("plot study --runs " + kLogs + "study_s0 --metric eps_pi --units std --out " +
                                    dir.path() + "/x.png");
  EXPECT_NE(0, bad.exit_code);
  EXPECT_TRUE(Contains(bad.err, "--units must be pre-tanh")) << bad.err;
}

// The same algo and seed from two sweeps: one curve each under its label, where
// without labels they would be the same (algo, seed) twice.
TEST(PlotCommandTest, LabelledRunsAreTheirOwnCurves) {
  TempDir dir;
  const std::string out = " --out " + dir.path() + "/curves.png";
  CommandResult r = RunM3po("plot curves --runs " + kLogs + "m3po_s0 " + kLogs + "m3po_s0" + out);
  EXPECT_NE(0, r.exit_code);
  EXPECT_TRUE(Contains(r.err, "appears twice")) << r.err;
  r = RunM3po("plot curves --runs first=" + kLogs + "m3po_s0 second=" + kLogs + "m3po_s0 second=" + kLogs +
              "m3po_s1" + out);
  ASSERT_EQ(0, r.exit_code) << r.err;
  EXPECT_TRUE(Contains(r.out, "first / point-mass: 1 seed, 3 points")) << r.out;
  EXPECT_TRUE(Contains(r.out, "second / point-mass: 2 seeds, 3 points")) << r.out;
  EXPECT_TRUE(Contains(ReadFile(dir.path() + "/curves.csv"), "\nfirst,point-mass,")) << ReadFile(dir.path() + "/curves.csv");
  r = RunM3po("plot curves --runs =" + kLogs + "m3po_s0" + out);
  EXPECT_NE(0, r.exit_code);
  EXPECT_TRUE(Contains(r.err, "LABEL=DIR needs both a label and a folder")) << r.err;
  r = RunM3po("plot curves --runs a,b=" + kLogs + "m3po_s0" + out);
  EXPECT_NE(0, r.exit_code);
  EXPECT_TRUE(Contains(r.err, "a label may not contain ','")) << r.err;
}

TEST(PlotCommandTest, MalformedLogNamesFileAndLineAndWritesNothing) {
  TempDir dir;
  const CommandResult r = RunM3po("plot curves --runs " + kLogs + "m3po_s0 " + kLogs + "bad_number --out " +
                                  dir.path() + "/curves.png");
  EXPECT_NE(0, r.exit_code);
  EXPECT_TRUE(Contains(r.err, kLogs + "bad_number/progress.csv:4: column 'eps_m': 'abc' is not a number")) << r.err;
  EXPECT_EQ("", dir.Listing());
}

TEST(PlotCommandTest, MissingGnuplotOrFolderFailsAndWritesNothing) {
  TempDir dir;
  CommandResult r = RunM3po("plot bound --gnuplot m3po-no-such-gnuplot --out " + dir.path() + "/b.png");
  EXPECT_NE(0, r.exit_code);
  EXPECT_TRUE(Contains(r.err, "gnuplot executable 'm3po-no-such-gnuplot' not found")) << r.err;
  r = RunM3po("plot bound --out " + dir.path() + "/missing/b.png");
  EXPECT_NE(0, r.exit_code);
  EXPECT_TRUE(Contains(r.err, "does not exist")) << r.err;
  // Checked before the work: nothing is printed as if the plot were made.
  r = RunM3po("plot contour --theorem 2 --out " + dir.path() + "/missing/c.png");
  EXPECT_NE(0, r.exit_code);
  EXPECT_EQ("", r.out);
  r = RunM3po("plot bound --out /proc/self/b.png");
  EXPECT_NE(0, r.exit_code);
  EXPECT_TRUE(Contains(r.err, "cannot write output folder")) << r.err;
  EXPECT_EQ("", dir.Listing());
}

TEST(PlotCommandTest, BadArgumentsNameTheParameter) {
  TempDir dir;
  const std::string out = " --out " + dir.path() + "/x.png";
  const struct {
    std::string args;
    const char* names;
  } cases[] = {
      {"plot contour --theorem 1" + out, "theorem 1 does not depend on k"},
      {"plot contour --theorem 2 --gamma 0.9,0.99" + out, "several gamma values need --panel"},
      {"plot contour --theorem 2 --gamma 1.0" + out, "gamma must be in [0, 1)"},
      {"plot contour --theorem 2 --gamma abc" + out, "gamma: 'abc' is not a number"},
      {"plot contour --theorem 2 --k-max 1" + out, "k-max"},
      {"plot contour --theorem 2 --eps-pi-rule half" + out, "eps-pi-rule"},
      {"plot contour --theorem 2 --out " + dir.path() + "/x.jpg", "must end in .png or .svg"},
      {"plot contour --theorem 2 --width 5" + out, "width"},
      {"plot compare --theorem 3 --gamma 0.9 --eps-pi 0.2" + out, "--eps-m-prime is required"},
      {"plot curves --runs " + kLogs + "m3po_s0 --metric loss" + out, "metric must be one of"},
      {"plot histogram" + out, "unknown plot action 'histogram'"},
  };
  for (const auto& c : cases) {
    const CommandResult r = RunM3po(c.args);
    EXPECT_NE(0, r.exit_code) << c.args;
    EXPECT_TRUE(Contains(r.err, c.names)) << c.args << "\n" << r.err;
  }
  EXPECT_EQ("", dir.Listing());
}

}  // namespace
}  // namespace m3po::testing
