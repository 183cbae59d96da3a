// The commands made of actions (env, estimate, plot, sweep) share one dispatcher: each lists its
// actions on no arguments or --help and names them when given one it does not have.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "support/run_command.h"

namespace m3po::testing {
namespace {

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

struct Group {
  std::string command;
  std::vector<std::string> actions;
};

const std::vector<Group>& Groups() {
  static const std::vector<Group> kGroups = {
      {"env", {"list", "info", "rollout", "render"}},
      {"estimate", {"policy-age"}},
      {"plot", {"contour", "bound", "compare", "curves", "study"}},
      {"sweep", {"plan", "run", "run-task", "collect"}},
  };
  return kGroups;
}

TEST(ActionsTest, NoArgumentsListsEveryActionOnStderrAndExitsTwo) {
  for (const Group& g : Groups()) {
    const CommandResult r = RunM3po(g.command);
    EXPECT_EQ(2, r.exit_code) << g.command;
    EXPECT_TRUE(r.out.empty()) << g.command << ": " << r.out;
    EXPECT_TRUE(Contains(r.err, "usage: m3po " + g.command)) << r.err;
    for (const std::string& a : g.actions) EXPECT_TRUE(Contains(r.err, "\n  " + a + " ")) << a << " not in " << r.err;
  }
}

TEST(ActionsTest, HelpListsEveryActionOnStdoutAndExitsZero) {
  for (const Group& g : Groups()) {
    for (const char* flag : {"--help", "-h"}) {
      const CommandResult r = RunM3po(g.command + " " + flag);
      EXPECT_EQ(0, r.exit_code) << g.command << " " << flag << ": " << r.err;
      for (const std::string& a : g.actions) EXPECT_TRUE(Contains(r.out, "\n  " + a + " ")) << a << " not in " << r.out;
    }
  }
}

TEST(ActionsTest, AnUnknownActionIsNamedWithTheActionsThereAre) {
  for (const Group& g : Groups()) {
    const CommandResult r = RunM3po(g.command + " frobnicate");
    EXPECT_EQ(1, r.exit_code) << g.command;
    std::string names;
    for (const std::string& a : g.actions) names += (names.empty() ? "" : ", ") + a;
    EXPECT_TRUE(Contains(r.err, "unknown " + g.command + " action 'frobnicate' (" + names + ")")) << r.err;
  }
}

TEST(ActionsTest, EnvListRefusesArguments) {
  const CommandResult r = RunM3po("env list point-mass");
  EXPECT_EQ(1, r.exit_code);
  EXPECT_TRUE(Contains(r.err, "env list takes no arguments (got 'point-mass')")) << r.err;
}

}  // namespace
}  // namespace m3po::testing
