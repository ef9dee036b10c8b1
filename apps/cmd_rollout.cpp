// plcbc rollout --env pendulum|quadcopter|traffic
//   [--init "x1,x2,..."] (--actions FILE | --policy mpc|zero [--law LAW.json | --problem P.yaml])
//   [--seed S] [--steps N] [--mass-error EPS] [--demand-noise SIGMA] [--out TRAJ.csv] [--json]
// plcbc rollout --env NAME --write-problem FILE   (the env's MPC problem as a YAML file)
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/cli_limits.h"
#include "apps/command.h"
#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/output_path.h"
#include "control/problem_yaml.h"
#include "envs/make_env.h"
#include "envs/problem_yaml_export.h"
#include "envs/rollout.h"

namespace {

struct RolloutArgs {
  std::string env, init, actions, policy, law, problem, out, write_problem;
  std::uint64_t seed = 0;
  int steps = 0;
  plcbc::EnvOptions options;
  bool json = false;
};

void run_rollout(const RolloutArgs& a) {
  for (const std::string* out : {&a.out, &a.write_problem}) {
    if (out->empty()) continue;
    if (!a.actions.empty()) plcbc::require_distinct(*out, a.actions, "the actions file");
    if (!a.law.empty()) plcbc::require_distinct(*out, a.law, "the law file");
    if (!a.problem.empty()) plcbc::require_distinct(*out, a.problem, "the problem file");
  }
  auto env = plcbc::make_env(a.env, a.options);
  if (!a.write_problem.empty()) {
    const plcbc::MpcProblem p = env->mpc_problem();
    plcbc::write_file_atomic(
        a.write_problem,
        plcbc::problem_to_yaml(p, "MPC problem of env '" + a.env +
                                      "', written by: plcbc rollout --env " + a.env +
                                      " --write-problem (see docs/envs.md)"));
    return;
  }
  if (a.actions.empty() == a.policy.empty()) {
    throw plcbc::InputError("rollout: give exactly one of --actions FILE or --policy mpc|zero");
  }
  if ((!a.law.empty() || !a.problem.empty()) && a.policy != "mpc") {
    throw plcbc::InputError("rollout: --law and --problem need --policy mpc");
  }
  if (!a.law.empty() && !a.problem.empty()) {
    throw plcbc::InputError("rollout: give at most one of --law and --problem");
  }
  env->reset(a.seed);
  if (!a.init.empty()) env->reset_to(plcbc::parse_number_list(a.init, "--init"));

  plcbc::RolloutResult result;
  if (!a.actions.empty()) {
    result = plcbc::run_actions(*env, plcbc::read_actions(a.actions));
  } else {
    const plcbc::EnvPolicy policy =
        a.policy == "zero"   ? plcbc::zero_policy(*env)
        : !a.law.empty()     ? plcbc::explicit_law_policy(a.law)
        : !a.problem.empty() ? plcbc::implicit_mpc_policy(*env, plcbc::load_problem(a.problem),
                                                          a.problem)
                             : plcbc::implicit_mpc_policy(*env);
    result = plcbc::rollout_episode(*env, policy, a.steps);
  }
  if (!a.out.empty()) plcbc::write_file_atomic(a.out, plcbc::rollout_csv(*env, result));

  const std::string policy = !a.actions.empty()   ? "actions"
                             : !a.law.empty()     ? "explicit-law"
                             : !a.problem.empty() ? "mpc-of-problem"
                                                  : a.policy;
  if (a.json) {
    nlohmann::json j = {{"env", a.env},
                        {"policy", policy},
                        {"seed", a.seed},
                        {"steps", result.steps()},
                        {"return", result.total_reward},
                        {"violations", result.total_violations}};
    if (a.env == "quadcopter") j["mass_error"] = a.options.mass_error;
    if (a.env == "traffic") j["demand_noise"] = a.options.demand_noise;
    const auto names = env->info_names();
    const Eigen::VectorXd info = env->info();
    nlohmann::json final_info = nlohmann::json::object();
    for (std::size_t i = 0; i < names.size(); ++i)
      final_info[names[i]] = info[static_cast<Eigen::Index>(i)];
    j["final_info"] = final_info;
    if (!a.out.empty()) j["output"] = a.out;
    std::cout << j.dump() << "\n";
  } else {
    std::cout << a.env << " (" << policy << ", seed " << a.seed << "): " << result.steps()
              << " steps, return " << result.total_reward << ", " << result.total_violations
              << " constraint violations" << (a.out.empty() ? "" : " -> " + a.out) << "\n";
  }
}

plcbc::cli::Registrar reg([](CLI::App& root) {
  auto args = std::make_shared<RolloutArgs>();
  CLI::App* s = root.add_subcommand("rollout", "Run one episode of an env and record it");
  s->add_option("--env", args->env, "pendulum | quadcopter | traffic")->required();
  s->add_option("--init", args->init,
                "Initial true state, comma-separated (pendulum: theta,thetadot)");
  s->add_option("--actions", args->actions, "File of actions, one per line");
  s->add_option("--policy", args->policy, "mpc (implicit MPC) | zero (MPC input 0)")
      ->check(CLI::IsMember({"mpc", "zero"}));
  s->add_option("--law", args->law, "Use this explicit law (LAW.json) for --policy mpc");
  s->add_option("--problem", args->problem,
                "For --policy mpc: the implicit MPC of this problem file (the env's sizes), e.g. "
                "the --write-problem output with a longer horizon");
  plcbc::cli::add_seed_option(s, args->seed, "Episode seed (default 0)");
  s->add_option("--steps", args->steps, "Stop after N steps (default: the env's episode length)")
      ->check(CLI::Range(1, 100'000'000));
  s->add_option("--mass-error", args->options.mass_error,
                "quadcopter: true mass = (1 - EPS) x model mass (0, 0.1, 0.4)");
  s->add_option("--demand-noise", args->options.demand_noise,
                "traffic: relative std of the per-cycle demand");
  s->add_option("--out", args->out, "Trajectory CSV to write (atomic)");
  s->add_option("--write-problem", args->write_problem,
                "Write the env's MPC problem (YAML problem file) and exit");
  s->add_flag("--json", args->json, "Print the summary as one JSON object");
  s->callback([args] { run_rollout(*args); });
});

}  // namespace
