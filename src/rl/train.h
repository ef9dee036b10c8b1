#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "envs/env.h"
#include "envs/make_env.h"
#include "pwa/pwa_law.h"
#include "rl/progress.h"
#include "rl/rl_config.h"

namespace plcbc::rl {

/// What `plcbc train` asks for. Files in DIR: plcbc.lock (held while a process works on the
/// run), config.yaml (resolved), run.yaml (env, algo, seed, env options, law size: --resume
/// must match it and config.yaml), law.json (plcbc, sp-ddpg, mpc), progress.csv (after every
/// episode), checkpoint.pt (every K episodes and at the end), final_episode.csv (the trained
/// policy's evaluation episode on seed eval_seed, in `plcbc rollout`'s trajectory format, written
/// when the run completes).
struct TrainOptions {
  Algo algo = Algo::Ddpg;
  int64_t episodes = 0;  // M
  std::uint64_t seed = 0;
  EnvOptions env_options;  // what the env was made with (recorded in run.yaml)
  std::string out_dir;
  std::vector<std::string> config_files;  // YAML overrides applied in order over the defaults
  bool resume = false;   // continue the run in DIR (from DIR/checkpoint.pt; fresh if none)
  std::string law_path;  // explicit law JSON; else DIR/law.json, else solved
  /// Accept a law whose problem is not the env's MPC problem (otherwise an InputError).
  bool allow_foreign_law = false;
  bool show_progress = true;
  /// Testing hook: stop after this many episodes of THIS invocation without the final
  /// checkpoint, as a crash would (-1 = never).
  int64_t crash_after = -1;
};

struct TrainResult {
  TrainConfig config;
  std::vector<ProgressRow> rows;
  bool resumed = false;
  int64_t resumed_from = 0;  // episode count of the checkpoint resumed from
};

/// Defaults of opts.algo, then opts.config_files in order, validated.
TrainConfig resolve_config(const TrainOptions& opts);

/// The law of a run: opts.law_path, else DIR/law.json, else solve_mpqp(condense(env's problem))
/// saved to DIR/law.json. A law read from a file must have the env's MPC problem (every field
/// but the name; InputError naming the first differing field) unless opts.allow_foreign_law.
PwaLaw law_for_run(const Env& env, const TrainOptions& opts);

/// The training loop (the caller of the agents): evaluation before episodes 0, E, 2E, ...,
/// one progress row per episode, atomic checkpoints every K episodes and at the end.
/// Resuming drops progress rows after the checkpoint and recomputes them: the result equals
/// that of an uninterrupted run (bit for bit, except the seconds column).
TrainResult run_training(const Env& env, const TrainOptions& opts);

/// Mean return and mean violations of cfg.eval_episodes deterministic episodes (seeds
/// eval_seed + i) of an agent; exposed for tests and the bench.
struct EvalResult {
  double mean_return = 0.0;
  double mean_violations = 0.0;
};

/// The checkpoint path of a run directory.
std::string checkpoint_path(const std::string& out_dir);

/// What makes a run the run it is besides its config (the text of DIR/run.yaml): compared on
/// --resume and stored in each checkpoint.
std::string run_identity(const Env& env, const TrainOptions& opts,
                         const std::optional<PwaLaw>& law);

/// Throws InputError naming the first field where `stored` (the text of `stored_origin`)
/// and `now` differ.
void require_same(const std::string& stored, const std::string& now,
                  const std::string& stored_origin, const std::string& now_what);

class Agent;
/// Loads the checkpoint at `path` into `agent` after the checks --resume makes (checksum, its
/// config and run record against `config` and `identity`, its counters against its progress
/// rows); returns its episode count. InputError naming the file otherwise.
int64_t load_run_checkpoint(const std::string& path, Agent& agent, const std::string& config,
                            const std::string& identity);

}  // namespace plcbc::rl
