#include "apps/sweep/sweep_file.h"

#include <gtest/gtest.h>

#include <chrono>

#include <stdexcept>
#include <string>

#include "sweep_test_util.h"
#include "support/error_of.h"

namespace m3po::sweep {
namespace {

using m3po::testing::TempDir;

// The message of the std::invalid_argument that parsing text throws.
std::string ErrorOf(const std::string& text, const std::string& path = "/x/s.ini") {
  return m3po::testing::ErrorOf([&] { ParseSweepFile(text, path); });
}

const char* kGood =
    "# a comment\n"
    "name = q2\n"
    "out = ../out/q2   # relative to the file\n"
    "[grid]\n"
    "envs = point-mass halfcheetah-fwd-bwd\n"
    "algos = m3po\n"
    "k_schedules = fixed:1 fixed:5 linear:1,25,20,100 bound\n"
    "seeds = 0..2 7\n"
    "epochs = 40\n"
    "[train]\n"
    "steps_per_epoch = 200\n"
    "eval-episodes = 5\n"
    "[slurm]\n"
    "cpus-per-task = 2\n"
    "mem = 2G\n"
    "time = 1-00:00:00\n"
    "partition = short\n"
    "max_parallel = 8\n"
    "[collect]\n"
    "metrics = return k\n"
    "last = 10\n";

TEST(SweepFileTest, ParsesEveryField) {
  const SweepFile f = ParseSweepFile(kGood, "/work/sweeps/q2.ini");
  EXPECT_EQ(f.name, "q2");
  EXPECT_EQ(f.out, "/work/out/q2");
  EXPECT_EQ(f.envs, (std::vector<std::string>{"point-mass", "halfcheetah-fwd-bwd"}));
  EXPECT_EQ(f.algos, (std::vector<std::string>{"m3po"}));
  EXPECT_EQ(f.k_schedules, (std::vector<std::string>{"fixed:1", "fixed:5", "linear:1,25,20,100", "bound"}));
  EXPECT_EQ(f.seeds, (std::vector<long>{0, 1, 2, 7}));
  EXPECT_EQ(f.epochs, 40);
  ASSERT_EQ(f.train_flags.size(), 2u);
  EXPECT_EQ(f.train_flags[0], (std::pair<std::string, std::string>{"steps-per-epoch", "200"}));
  EXPECT_EQ(f.train_flags[1], (std::pair<std::string, std::string>{"eval-episodes", "5"}));
  EXPECT_EQ(f.slurm.cpus_per_task, 2);
  EXPECT_EQ(f.slurm.mem, "2G");
  EXPECT_EQ(f.slurm.time, "1-00:00:00");
  EXPECT_EQ(f.slurm.partition, "short");
  EXPECT_EQ(f.slurm.account, "");
  EXPECT_EQ(f.slurm.max_parallel, 8);
  EXPECT_EQ(f.metrics, (std::vector<std::string>{"return", "k"}));
  EXPECT_EQ(f.last, 10);
  EXPECT_TRUE(f.trainer.empty());
}

TEST(SweepFileTest, DefaultsWhenSectionsAreLeftOut) {
  const SweepFile f = ParseSweepFile(
      "name = a\nout = /abs\n[grid]\nenvs = e\nalgos = pearl\nk_schedules = fixed:1\nseeds = 3\nepochs = 1\n", "s.ini");
  EXPECT_EQ(f.out, "/abs");
  EXPECT_EQ(f.dir, ".");
  EXPECT_EQ(f.slurm.cpus_per_task, 1);
  EXPECT_EQ(f.slurm.mem, "4G");
  EXPECT_EQ(f.slurm.max_parallel, 0);
  EXPECT_EQ(f.metrics, (std::vector<std::string>{"return"}));
  EXPECT_EQ(f.last, 2);
  EXPECT_TRUE(f.train_flags.empty());
}

TEST(SweepFileTest, ErrorsNameTheFileAndLine) {
  const std::string head = "name = a\nout = o\n[grid]\n";  // lines 1-3
  const std::string grid = "envs = e\nalgos = m3po\nk_schedules = fixed:1\nseeds = 0\nepochs = 2\n";  // 4-8
  auto has = [](const std::string& msg, const std::string& part) {
    return msg.find(part) != std::string::npos ? ::testing::AssertionSuccess()
                                               : ::testing::AssertionFailure() << "'" << msg << "' lacks '" << part << "'";
  };
  EXPECT_EQ("", ErrorOf(head + grid));
  EXPECT_TRUE(has(ErrorOf(head + grid + "colour = red\n"), "/x/s.ini:9: unknown key 'colour' in [grid]"));
  EXPECT_TRUE(has(ErrorOf(head + grid + "[extras]\n"), "/x/s.ini:9: unknown section [extras]"));
  EXPECT_TRUE(has(ErrorOf(head + grid + "epochs = 3\n"), "/x/s.ini:9: 'epochs' is set twice in [grid]"));
  EXPECT_TRUE(has(ErrorOf(head + "envs = e\nalgos = m3po ppo\n"), "/x/s.ini:5: [grid] algos: 'ppo' is not one of m3po"));
  EXPECT_TRUE(has(ErrorOf(head + "seeds = 0 x\n"), "/x/s.ini:4: [grid] seeds: 'x' is not an integer"));
  EXPECT_TRUE(has(ErrorOf(head + "seeds = 0 0..2\n"), "/x/s.ini:4: [grid] seeds: seed 0 is listed twice"));
  EXPECT_TRUE(has(ErrorOf(head + "seeds = 3..1\n"), "range '3..1' is empty"));
  EXPECT_TRUE(has(ErrorOf(head + "seeds = -1\n"), "seeds must be >= 0"));
  EXPECT_TRUE(has(ErrorOf(head + "epochs = 0\n"), "/x/s.ini:4: [grid] epochs: must be in [1, 1000000], got 0"));
  EXPECT_TRUE(has(ErrorOf(head + "k_schedules = fixed:1 banana:2\n"), "/x/s.ini:4: [grid] k-schedules: 'banana:2'"));
  EXPECT_TRUE(has(ErrorOf(head + "envs = a b a\n"), "'a' is listed twice"));
  EXPECT_TRUE(has(ErrorOf(head + "envs = a/b\n"), "'a/b' is not a valid name"));
  EXPECT_TRUE(has(ErrorOf(head + grid + "[train]\nseed = 4\n"), "/x/s.ini:10: [train] seed: is set by the grid"));
  EXPECT_TRUE(has(ErrorOf(head + grid + "[train]\nconfig = nowhere.ini\n"), "/x/s.ini:10: [train] config: no such file '/x/nowhere.ini'"));
  EXPECT_TRUE(has(ErrorOf(head + grid + "[slurm]\ncpus_per_task = 0\n"), "/x/s.ini:10: [slurm] cpus-per-task: must be in [1, 1024]"));
  EXPECT_TRUE(has(ErrorOf(head + grid + "[slurm]\nmem = 4 G\n"), "/x/s.ini:10: [slurm] mem: expected one word"));
  EXPECT_TRUE(has(ErrorOf(head + grid + "[collect]\nmetrics = speed\n"), "/x/s.ini:10: [collect] metrics: metric must be one of"));
  EXPECT_TRUE(has(ErrorOf(head + grid + "[collect]\nlast = 0\n"), "/x/s.ini:10: [collect] last: must be in [1, 1000000], got 0"));
  EXPECT_TRUE(has(ErrorOf(head + grid + "just words\n"), "/x/s.ini:9: expected `key = value`"));
  EXPECT_TRUE(has(ErrorOf("name = a\n[grid]\n"), "/x/s.ini: missing `out = FOLDER`"));
  EXPECT_TRUE(has(ErrorOf("out = o\n"), "/x/s.ini: missing `name = ...`"));
  EXPECT_TRUE(has(ErrorOf("name = a b\n"), "/x/s.ini:1: name: must match"));
  EXPECT_TRUE(has(ErrorOf(head + "envs = e\nalgos = m3po\nk_schedules = fixed:1\nseeds = 0\n"),
                  "missing [grid] epochs"));
  EXPECT_TRUE(has(ErrorOf(head + "envs = e\n"), "missing [grid] algos"));
  EXPECT_TRUE(has(ErrorOf("name = a\nout = o\nflavour = x\n"), "/x/s.ini:3: unknown key 'flavour' before any section"));
}

TEST(SweepFileTest, SeedRangesNearTheIntegerLimitAndLargeGridsAreQuickAndBounded) {
  const std::string head = "name = a\nout = o\n[grid]\nenvs = e\nalgos = m3po\nk_schedules = fixed:1\nepochs = 2\n";
  // The loop ran past the largest long (signed overflow) before.
  const SweepFile top = ParseSweepFile(head + "seeds = 9223372036854775805..9223372036854775807\n", "/x/s.ini");
  EXPECT_EQ(top.seeds, (std::vector<long>{9223372036854775805, 9223372036854775806, 9223372036854775807}));
  EXPECT_NE(ErrorOf(head + "seeds = 0..9223372036854775807\n").find("more than 100000 seeds"), std::string::npos);
  // 100,000 seeds: the duplicate check was quadratic (minutes); now a set.
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(ParseSweepFile(head + "seeds = 0..99999\n", "/x/s.ini").seeds.size(), 100000u);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.0);
  EXPECT_NE(ErrorOf(head + "seeds = 0..49999 50000..100000\n").find("more than 100000 seeds (at '50000..100000')"),
            std::string::npos);
  EXPECT_NE(ErrorOf(head + "seeds = 5 0..99990\n").find("seed 5 is listed twice"), std::string::npos);
  // The grid's product is bounded too: 2 algos x 60,000 seeds.
  EXPECT_NE(ErrorOf("name = a\nout = o\n[grid]\nenvs = e\nalgos = m3po m2po\nk_schedules = fixed:1\nepochs = 2\n"
                    "seeds = 0..59999\n")
                .find("/x/s.ini: [grid] has more than 100000 runs"),
            std::string::npos);
}

TEST(SweepFileTest, LoneCrLineEndsReadLikeLf) {
  const std::string lf = "name = a\nout = o\n[grid]\nenvs = e\nalgos = m3po\nk_schedules = fixed:1\nseeds = 0..2\n"
                         "epochs = 2\n[train]\nsteps-per-epoch = 10\n";
  std::string cr = lf;
  for (char& c : cr) c = c == '\n' ? '\r' : c;
  const SweepFile a = ParseSweepFile(lf, "/x/s.ini"), b = ParseSweepFile(cr, "/x/s.ini");
  EXPECT_EQ(a.seeds, b.seeds);
  EXPECT_EQ(a.train_flags, b.train_flags);
  EXPECT_EQ(b.train_where, (std::vector<std::string>{"/x/s.ini:10: [train] steps-per-epoch: "}));
}

TEST(SweepFileTest, ConfigPathResolvesAgainstTheFileAndMustExist) {
  TempDir dir;
  testing::WriteText(dir / "cfg/small.ini", "epochs = 2\n");
  const std::string text = "name = a\nout = o\n[grid]\nenvs = e\nalgos = m3po\nk_schedules = fixed:1\n"
                           "seeds = 0\nepochs = 2\n[train]\nconfig = cfg/small.ini\n";
  testing::WriteText(dir / "s.ini", text);
  const SweepFile f = LoadSweepFile(dir / "s.ini");
  ASSERT_EQ(f.train_flags.size(), 1u);
  EXPECT_EQ(f.train_flags[0].second, dir / "cfg/small.ini");
  EXPECT_EQ(f.out, dir / "o");
}

TEST(SweepFileTest, UnreadableFileIsNamed) {
  try {
    LoadSweepFile("/nonexistent/sweep.ini");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/sweep.ini"), std::string::npos);
  }
}

}  // namespace
}  // namespace m3po::sweep
