#include "apps/sweep/grid.h"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>

namespace m3po::sweep {
namespace {

SweepFile Sweep(const std::string& ks) {
  return ParseSweepFile("name = g\nout = /o\n[grid]\nenvs = a b\nalgos = m3po pearl\nk_schedules = " + ks +
                            "\nseeds = 0..2\nepochs = 5\n[train]\nsteps-per-epoch = 10\neval-episodes = 2\n",
                        "/s/g.ini");
}

TEST(GridTest, ProductInOrderWithSeedsFastest) {
  const std::vector<sweep::Run> runs = ExpandGrid(Sweep("fixed:1 linear:1,25,20,100"));
  // Per env: m3po x 2 k schedules x 3 seeds, then pearl (no k) x 3 seeds.
  ASSERT_EQ(runs.size(), 2u * (2u * 3u + 3u));
  std::set<std::string> names;
  for (size_t i = 0; i < runs.size(); ++i) {
    EXPECT_EQ(runs[i].index, static_cast<int>(i));
    names.insert(runs[i].name);
  }
  EXPECT_EQ(names.size(), runs.size());
  EXPECT_EQ(runs[0].name, "a__m3po__fixed-1__seed0");
  EXPECT_EQ(runs[1].seed, 1);
  EXPECT_EQ(runs[3].k_schedule, "linear:1,25,20,100");
  EXPECT_EQ(runs[3].name, "a__m3po__linear-1-25-20-100__seed0");
  EXPECT_EQ(runs[6].algo, "pearl");
  EXPECT_EQ(runs[6].k_schedule, "");
  EXPECT_EQ(runs[6].name, "a__pearl__none__seed0");
  EXPECT_EQ(runs[9].env, "b");
  EXPECT_EQ(runs[9].dir, "/o/b__m3po__fixed-1__seed0");
}

TEST(GridTest, FolderCollisionsAreRefused) {
  EXPECT_THROW(ExpandGrid(Sweep("fixed:1 fixed-1")), std::invalid_argument);
  EXPECT_EQ(FolderSafe("bound:theorem=3,kmax=20"), "bound-theorem-3-kmax-20");
}

TEST(GridTest, FindRunByName) {
  const std::vector<sweep::Run> runs = ExpandGrid(Sweep("fixed:1"));
  EXPECT_EQ(FindRun(runs, "b__pearl__none__seed2", "/s/g.ini").index, 11);
  EXPECT_THROW(FindRun(runs, "nope", "/s/g.ini"), std::invalid_argument);
}

TEST(GridTest, TrainArgsForFreshAndResumedRuns) {
  const SweepFile s = Sweep("fixed:1");
  const sweep::Run r = ExpandGrid(s)[1];
  EXPECT_EQ(TrainArgs(s, r, false),
            (std::vector<std::string>{"train", "--env", "a", "--algo", "m3po", "--k-schedule", "fixed:1", "--seed", "1",
                                      "--epochs", "5", "--steps-per-epoch", "10", "--eval-episodes", "2", "--out",
                                      "/o/a__m3po__fixed-1__seed1"}));
  EXPECT_EQ(TrainArgs(s, r, true), (std::vector<std::string>{"train", "--resume", "/o/a__m3po__fixed-1__seed1"}));
  // A thread count for every run, fresh or resumed, in place of the file's.
  EXPECT_EQ(TrainArgs(s, r, true, 2),
            (std::vector<std::string>{"train", "--resume", "/o/a__m3po__fixed-1__seed1", "--threads", "2"}));
  SweepFile with_threads = s;
  with_threads.train_flags.insert(with_threads.train_flags.begin(), {"threads", "1"});
  EXPECT_EQ(TrainArgs(with_threads, r, false, 0),
            (std::vector<std::string>{"train", "--env", "a", "--algo", "m3po", "--k-schedule", "fixed:1", "--seed", "1",
                                      "--epochs", "5", "--steps-per-epoch", "10", "--eval-episodes", "2", "--out",
                                      "/o/a__m3po__fixed-1__seed1", "--threads", "0"}));
  // pearl: no --k-schedule (the trainer refuses one; it has no model rollouts).
  const sweep::Run p = ExpandGrid(s)[3];
  ASSERT_EQ(p.algo, "pearl");
  EXPECT_EQ(TrainArgs(s, p, false),
            (std::vector<std::string>{"train", "--env", "a", "--algo", "pearl", "--seed", "0", "--epochs", "5",
                                      "--steps-per-epoch", "10", "--eval-episodes", "2", "--out",
                                      "/o/a__pearl__none__seed0"}));
}

TEST(GridTest, ShellQuoting) {
  EXPECT_EQ(ShellQuote("linear:1,25,20,100"), "linear:1,25,20,100");
  EXPECT_EQ(ShellQuote("a b"), "'a b'");
  EXPECT_EQ(ShellQuote("it's"), "'it'\\''s'");
  EXPECT_EQ(ShellQuote(""), "''");
  EXPECT_EQ(ShellJoin({"x", "y z"}), "x 'y z'");
}

}  // namespace
}  // namespace m3po::sweep
