// plcbc rollout --env NAME --policy run:RUN_DIR [--law LAW] [--seed S] [--steps N] [--out F]
// [--json]: one episode of a finished run's evaluation policy (the trainer's agent.act, safety
// filter included), recorded as `plcbc rollout` records every policy. `plcbc` hands a rollout
// with a run: policy to this program; the other policies run in apps/cmd_rollout.cpp.
#include <torch/torch.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/cli_limits.h"
#include "apps/command.h"
#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/output_path.h"
#include "envs/rollout.h"
#include "rl/finished_run.h"

namespace {

struct RunRolloutArgs {
  std::string env, policy, law, out;
  std::uint64_t seed = 0;
  int steps = 0;
  bool json = false;
};

void run_rollout(const RunRolloutArgs& a) {
  torch::set_num_threads(1);
  if (a.policy.rfind("run:", 0) != 0)
    throw plcbc::InputError("rollout: plcbc-learn runs only --policy run:DIR (got '" + a.policy +
                            "')");
  const std::string dir = a.policy.substr(4);
  plcbc::rl::FinishedRun run = plcbc::rl::load_finished_run(dir, a.law);
  if (run.env->name() != a.env)
    throw plcbc::InputError(dir + "/run.yaml: field 'env' is " + run.env->name() +
                            ", not --env " + a.env);
  auto env = run.env->clone();
  const Eigen::VectorXd first = env->reset(a.seed);
  plcbc::rl::Agent& agent = *run.agent;
  const plcbc::RolloutResult result = plcbc::run_episode(
      *env, first, [&](const plcbc::Env& e, const Eigen::VectorXd& obs) { return agent.act(e, obs); },
      {}, true, a.steps);
  if (!a.out.empty()) plcbc::write_file_atomic(a.out, plcbc::rollout_csv(*env, result));
  if (a.json) {
    nlohmann::json j = {{"env", a.env},
                        {"policy", "run"},
                        {"run", dir},
                        {"seed", a.seed},
                        {"steps", result.steps()},
                        {"return", result.total_reward},
                        {"violations", result.total_violations},
                        {"filter", run.config.safety_filter ? "applied" : "none"}};
    if (!a.out.empty()) j["output"] = a.out;
    std::cout << j.dump() << "\n";
  } else {
    std::cout << a.env << " (run " << dir << ", seed " << a.seed << "): " << result.steps()
              << " steps, return " << result.total_reward << ", " << result.total_violations
              << " constraint violations" << (a.out.empty() ? "" : " -> " + a.out) << "\n";
  }
}

plcbc::cli::Registrar reg([](CLI::App& root) {
  auto args = std::make_shared<RunRolloutArgs>();
  CLI::App* s = root.add_subcommand(
      "rollout", "Run one episode of a finished run's evaluation policy (--policy run:DIR)");
  s->add_option("--env", args->env, "The run's env: pendulum | quadcopter | traffic | traffic-sumo")->required();
  s->add_option("--policy", args->policy, "run:DIR (a finished plcbc train run)")->required();
  s->add_option("--law", args->law, "The run's law (default: DIR/law.json, else solved)");
  plcbc::cli::add_seed_option(s, args->seed, "Episode seed (default 0)");
  s->add_option("--steps", args->steps, "Stop after N steps (default: the env's episode length)")
      ->check(CLI::Range(1, 100'000'000));
  s->add_option("--out", args->out, "Trajectory CSV to write (atomic)");
  s->add_flag("--json", args->json, "Print the summary as one JSON object");
  s->callback([args] { run_rollout(*args); });
});

}  // namespace
