#include "apps/commands.h"

namespace m3po::apps {

const std::vector<Command>& AllCommands() {
  static const std::vector<Command> kCommands = {
      {"bounds", "evaluate a theorem's discrepancy C (published, series, tight)", RunBounds},
      {"choose-k", "the branch length k in [1, k_max] that minimises C", RunChooseK},
      {"train", "train M3PO (Algorithm 2), M2PO, PEARL, SAC or MBPO on an environment", RunTrain},
      {"env", "the environments: list, info NAME (reference, deviations), rollout NAME, render NAME (PNG frames)", RunEnv},
      {"verify", "check every theorem exactly on finite MDPs and search for counterexamples", RunVerify},
      {"estimate", "a saved run's estimates: policy-age RUN (eps_pi by the age of the collecting policy)", RunEstimate},
      {"plot", "draw figures: contour (Fig. 5), bound (Fig. 9), compare (forms), curves (logs)", RunPlot},
      {"sweep", "grids of training runs: plan, run (local processes or a Slurm job array), collect", RunSweep},
  };
  return kCommands;
}

}  // namespace m3po::apps
