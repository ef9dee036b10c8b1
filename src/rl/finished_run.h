#pragma once
// A finished `plcbc train` run read back from its directory, with the checks `--resume` makes:
// what `plcbc deploy` and `plcbc rollout --policy run:DIR` start from.
#include <memory>
#include <optional>
#include <string>

#include "envs/env.h"
#include "pwa/pwa_law.h"
#include "rl/agent.h"
#include "rl/rl_config.h"
#include "rl/train.h"

namespace plcbc::rl {

struct FinishedRun {
  std::string dir;
  TrainOptions options;  // algo, seed, env options of DIR/run.yaml
  TrainConfig config;    // DIR/config.yaml
  std::unique_ptr<Env> env;
  std::optional<PwaLaw> law;     // the run's explicit law (plcbc, sp-ddpg, mpc)
  std::string law_origin;        // where it was read from, or "solved" (the env's own MPC)
  std::unique_ptr<Agent> agent;  // the checkpoint's agent: act() is the evaluation policy
  int64_t episodes = 0;          // episodes trained
};

/// Reads DIR: run.yaml (env, algo, seed, env options), config.yaml, the law (`law_path`, else
/// DIR/law.json, else the env's MPC solved in memory; it must be the run's: run.yaml's
/// law_content), checkpoint.pt (its config and run record must be DIR's), progress.csv (one row
/// per episode of the checkpoint) and final_episode.csv (written when a run completes).
/// InputError naming the file and field for anything else: a missing file, a run that did not
/// finish, a checkpoint or law that is not the run's.
FinishedRun load_finished_run(const std::string& dir, const std::string& law_path = "");

}  // namespace plcbc::rl
