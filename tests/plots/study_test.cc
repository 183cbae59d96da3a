// The estimator study's logs read back (plots/study.h), against a file whose
// summaries are worked out by hand.
#include "plots/study.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>

#include "common/csv.h"
#include "plots/image_check.h"
#include "support/temp_dir.h"

namespace m3po::plots {
namespace {

const std::string kLog = std::string(M3PO_TEST_DATA_DIR) + "/logs/study_s0/estimates-study.csv";

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

StudySelection Select(StudyMetric metric, const std::string& units, const std::string& aggregation = "joint") {
  StudySelection s;
  s.metric = metric;
  s.units = units;
  s.aggregation = aggregation;
  return s;
}

TEST(StudyTest, SummariesAreTheHandWorkedValues) {
  const StudySelection sel = Select(StudyMetric::kEpsM, "std");
  const std::vector<StudyPoint> points = ReadStudyLog(kLog, sel);
  ASSERT_EQ(points.size(), 6u);  // Only the std / joint rows: 3 at each s (one nan at s = 1).
  const StudyData d = ComputeStudy({{kLog, points}}, sel);
  ASSERT_EQ(d.resolutions, (std::vector<double>{0.1, 1}));
  // s = 0.1: values 0.97, 0.93, 0.95; errors 0.01, 0.03, 0.02; moves 0.04, 0.02; only 0.93 in (0.05, 0.95).
  const StudySummary& a = d.summaries[0];
  EXPECT_EQ(a.runs, 1);
  EXPECT_EQ(a.epochs, 3);
  EXPECT_NEAR(a.mean, 0.95, 1e-12);
  EXPECT_NEAR(a.median_std_error, 0.02, 1e-12);
  EXPECT_NEAR(a.mean_move, 0.03, 1e-12);
  EXPECT_NEAR(a.share_inside, 1.0 / 3, 1e-12);
  // s = 1: the nan epoch is skipped; values 0.5, 0.25; errors 0.02, 0.04.
  const StudySummary& b = d.summaries[1];
  EXPECT_EQ(b.epochs, 2);
  EXPECT_NEAR(b.mean, 0.375, 1e-12);
  EXPECT_NEAR(b.median_std_error, 0.03, 1e-12);
  EXPECT_NEAR(b.mean_move, 0.25, 1e-12);
  EXPECT_EQ(b.share_inside, 1.0);
  ASSERT_EQ(d.curves[1].size(), 2u);
  EXPECT_EQ(d.curves[1][1].samples, 3000);

  // eps_pi's own rows.
  const StudySelection pi = Select(StudyMetric::kEpsPi, "pre-tanh");
  const StudyData p = ComputeStudy({{kLog, ReadStudyLog(kLog, pi)}}, pi);
  EXPECT_NEAR(p.summaries[0].mean, 0.875, 1e-12);
  EXPECT_NEAR(p.summaries[0].median_std_error, (0.0078125 + 0.02) / 2, 1e-12);
  EXPECT_NEAR(p.summaries[0].mean_move, 0.25, 1e-12);
  EXPECT_EQ(p.summaries[0].share_inside, 0.5);
  EXPECT_TRUE(std::isnan(p.summaries[1].mean_move));  // One epoch at s = 1.
}

TEST(StudyTest, TwoRunsArePooledAndTheirMeanIsDrawn) {
  const StudySelection sel = Select(StudyMetric::kEpsMPrime, "std");
  std::vector<StudyPoint> second = ReadStudyLog(kLog, sel);
  for (StudyPoint& q : second) q.value /= 2;  // A second seed at half the values.
  const StudyData d = ComputeStudy({{"a", ReadStudyLog(kLog, sel)}, {"b", second}}, sel);
  EXPECT_EQ(d.summaries[0].runs, 2);
  EXPECT_EQ(d.summaries[0].epochs, 6);
  EXPECT_NEAR(d.curves[0][0].mean, 0.75 * 0.99, 1e-12);
  EXPECT_NEAR(d.curves[0][0].std, std::sqrt(2 * 0.2475 * 0.2475), 1e-12);
  m3po::testing::TempDir dir;
  const Rendered r = Render(StudyFigure(d), dir.path() + "/study.png", RenderSettings{});
  EXPECT_EQ("", r.messages);
  EXPECT_TRUE(m3po::testing::ReadPngHeader(dir.path() + "/study.png").valid);
  const common::CsvTable t = common::ReadCsv(r.data);
  EXPECT_EQ(t.header, (std::vector<std::string>{"resolution", "samples", "n", "mean", "std"}));
  EXPECT_EQ(t.rows.size(), 5u);
}

TEST(StudyTest, BadSelectionsAndValuesAreNamed) {
  EXPECT_NE(ErrorOf([] { Select(StudyMetric::kEpsPi, "std").Validate(); }).find("--units"), std::string::npos);
  EXPECT_NE(ErrorOf([] { Select(StudyMetric::kEpsM, "pre-tanh").Validate(); }).find("--units"), std::string::npos);
  EXPECT_NE(ErrorOf([] { Select(StudyMetric::kEpsM, "std", "max").Validate(); }).find("--aggregation"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseStudyMetric("slope"); }).find("eps_m, eps_m_prime, eps_pi"), std::string::npos);
  m3po::testing::TempDir dir;
  const std::string bad = dir.path() + "/estimates-study.csv";
  std::ofstream(bad) << "samples,epoch,resolution,units,aggregation,eps_m,eps_m_std_error,eps_m_prime,"
                        "eps_m_prime_std_error,eps_m_prime_by_depth\n"
                        "2000,1,0.1,std,joint,1.5,0,1,0,\n";
  EXPECT_NE(ErrorOf([&] { ReadStudyLog(bad, Select(StudyMetric::kEpsM, "std")); }).find(bad + ":2: eps_m 1.5"),
            std::string::npos);
  // A log written before eps_pi was studied has no eps_pi to select.
  EXPECT_NE(ErrorOf([&] { ReadStudyLog(bad, Select(StudyMetric::kEpsPi, "pre-tanh")); }).find("eps_pi"),
            std::string::npos);
  const StudySelection none = Select(StudyMetric::kEpsM, "target", "per-dim");
  EXPECT_NE(ErrorOf([&] { ComputeStudy({{kLog, ReadStudyLog(kLog, none)}}, none); }).find("no measured eps_m"),
            std::string::npos);
}

}  // namespace
}  // namespace m3po::plots
