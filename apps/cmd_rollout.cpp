// plcbc rollout --env pendulum|quadcopter|traffic|traffic-sumo
//   [--init "x1,x2,..."] (--actions FILE | --policy mpc|zero [--law LAW.json | --problem P.yaml]
//                         | --policy header:CONTROLLER.h | --policy run:RUN_DIR)
//   [--seed S] [--steps N] [--mass-error EPS] [--demand-noise SIGMA]
//   [--demand-factor F] [--out TRAJ.csv] [--json]
// plcbc rollout --env NAME --write-problem FILE   (the env's MPC problem as a YAML file)
// (--policy run:DIR runs in plcbc-learn: apps/learn/cmd_rollout_run.cpp.)
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "apps/cli_limits.h"
#include "apps/command.h"
#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/output_path.h"
#include "control/problem_yaml.h"
#include "envs/compiled_controller.h"
#include "envs/make_env.h"
#include "envs/problem_yaml_export.h"
#include "envs/rollout.h"
#include "envs/traffic_env.h"

namespace {

constexpr const char* kHeader = "header:";

/// The `plcbc deploy` header compiled and loaded, as an env policy: its PREFIX_control_state on
/// the env's observation and MPC state (what the trainer's policy reads), or with
/// `from_observation` its PREFIX_control on the observation alone.
plcbc::StepPolicy header_policy(const plcbc::CompiledController& c, const plcbc::Env& env,
                                bool from_observation, const std::string& header) {
  if (c.obs_dim() != env.observation_low().size() || c.x_dim() != env.mpc_parameter().size() ||
      c.u_dim() != env.mpc_problem().nu())
    throw plcbc::InputError(header + ": its sizes (obs " + std::to_string(c.obs_dim()) + ", x " +
                            std::to_string(c.x_dim()) + ", u " + std::to_string(c.u_dim()) +
                            ") are not the " + env.name() + " env's");
  return [&c, from_observation](const plcbc::Env& e, const Eigen::VectorXd& obs) {
    const Eigen::VectorXd x = e.mpc_parameter();
    Eigen::VectorXd u = Eigen::VectorXd::Zero(c.u_dim());
    const int r = from_observation ? c.control(obs.data(), u.data())
                                   : c.control_state(obs.data(), x.data(), u.data());
    if (r < 0) throw std::runtime_error("rollout: the header returned -1 at a finite state");
    return e.action_from_mpc(u);
  };
}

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
  const bool header = a.policy.rfind(kHeader, 0) == 0;
  if (a.policy != "mpc" && a.policy != "zero" && !header && !a.policy.empty())
    throw plcbc::InputError("rollout: unknown --policy '" + a.policy +
                            "' (mpc, zero, header:FILE, run:DIR)");
  if ((!a.law.empty() || !a.problem.empty()) && a.policy != "mpc") {
    throw plcbc::InputError("rollout: --law and --problem need --policy mpc");
  }
  if (!a.law.empty() && !a.problem.empty()) {
    throw plcbc::InputError("rollout: give at most one of --law and --problem");
  }
  Eigen::VectorXd first = env->reset(a.seed);
  if (!a.init.empty()) first = env->reset_to(plcbc::parse_number_list(a.init, "--init"));
  const std::unique_ptr<plcbc::Env> start = env->clone();

  plcbc::RolloutResult result;
  std::optional<plcbc::RolloutResult> from_obs;  // header: PREFIX_control on the observation
  std::unique_ptr<plcbc::CompiledController> compiled;
  if (header) {
    const std::string file = a.policy.substr(std::string(kHeader).size());
    compiled = std::make_unique<plcbc::CompiledController>(file);
    result = plcbc::run_episode(*env, first, header_policy(*compiled, *env, false, file), {},
                                true, a.steps);
    from_obs = plcbc::run_episode(*start, first, header_policy(*compiled, *start, true, file),
                                  {}, true, a.steps);
  } else if (!a.actions.empty()) {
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

  const std::string policy = header               ? "header"
                             : !a.actions.empty() ? "actions"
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
    if (header) {
      j["header"] = a.policy.substr(std::string(kHeader).size());
      j["return_from_observation"] = from_obs->total_reward;
      j["filter"] = compiled->has_filter()       ? "in the header"
                    : compiled->filter_missing() ? "not in the header (the run applied one)"
                                                 : "none";
    }
    if (a.env == "quadcopter") j["mass_error"] = a.options.mass_error;
    if (const auto* traffic = dynamic_cast<const plcbc::TrafficEnv*>(env.get())) {
      const plcbc::TrafficCounters& c = traffic->counters();
      j["demand_noise"] = a.options.demand_noise;
      j["demand_factor"] = traffic->params().demand_factor;
      j["vehicles_initial"] = c.initial;
      j["vehicles_in"] = c.entered;
      j["vehicles_out"] = c.exited();
      j["max_queue"] = c.max_waiting;
    }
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
    if (header)
      std::cout << "  from the observation alone (PREFIX_control): return "
                << from_obs->total_reward
                << (compiled->filter_missing() ? "; the run's safety filter is not in the header"
                                               : "")
                << "\n";
  }
}

plcbc::cli::Registrar reg([](CLI::App& root) {
  auto args = std::make_shared<RolloutArgs>();
  CLI::App* s = root.add_subcommand("rollout", "Run one episode of an env and record it");
  s->add_option("--env", args->env, "pendulum | quadcopter | traffic | traffic-sumo")->required();
  s->add_option("--init", args->init,
                "Initial true state, comma-separated (pendulum: theta,thetadot)");
  s->add_option("--actions", args->actions, "File of actions, one per line");
  s->add_option("--policy", args->policy,
                "mpc (implicit MPC) | zero (MPC input 0) | header:FILE (a plcbc deploy header, "
                "compiled with cc) | run:DIR (a finished run's evaluation policy)");
  s->add_option("--law", args->law,
                "Explicit law (LAW.json): the one --policy mpc applies, or run:DIR's law");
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
  s->add_option("--demand-factor", args->options.demand_factor,
                "traffic, traffic-sumo: the table's demand times this (default: the env's, "
                "docs/envs.md)");
  s->add_option("--out", args->out, "Trajectory CSV to write (atomic)");
  s->add_option("--write-problem", args->write_problem,
                "Write the env's MPC problem (YAML problem file) and exit");
  s->add_flag("--json", args->json, "Print the summary as one JSON object");
  s->callback([args] { run_rollout(*args); });
});

}  // namespace
