#include "rl/bench_rl.h"

#include <torch/torch.h>

#include <chrono>
#include <ctime>

#include "common/errors.h"
#include "envs/make_env.h"
#include "mpqp/mpqp_solver.h"
#include "pwa/law_io.h"
#include "rl/agent.h"
#include "rl/nn.h"
#include "rl/evaluate.h"
#include "rl/off_policy.h"

namespace plcbc::rl {

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double cpu_now() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

PwaLaw law_of(const Env& env, const std::string& path, double time_limit, double& seconds) {
  const double t0 = now();
  PwaLaw law;
  if (!path.empty()) {
    law = load_law(path);
    law.problem.require_mpc(path + ": bench rl");
  } else {
    MpqpSettings settings;
    settings.threads = 1;
    settings.time_limit_s = time_limit;
    law = solve_law(env.mpc_problem(), settings);  // a partial law is fine: speed per region
  }
  if (law.regions.empty())
    throw InputError("bench rl: the explicit law of " + env.name() + " has no regions (solver " +
                     to_string(law.info.status) + ")");
  seconds = now() - t0;
  return law;
}

/// Times episodes [first, first + count) of agent->train and fills the case's rates.
void time_training(Agent& agent, const Env& env, int64_t first, int64_t count, BenchCase& c) {
  const int64_t u0 = agent.updates();
  const double t0 = now(), c0 = cpu_now();
  for (int64_t e = first; e < first + count; ++e)
    for (const EpisodeStats& s : agent.train(env, e, 1)) c.steps += s.steps;
  c.seconds = now() - t0;
  c.cpu_seconds = cpu_now() - c0;
  c.updates = agent.updates() - u0;
  c.steps_per_cpu_second = static_cast<double>(c.steps) / c.cpu_seconds;
  c.updates_per_cpu_second = static_cast<double>(c.updates) / c.cpu_seconds;
}

/// update() alone, 1000 times, on a buffer filled by one exploring episode.
double update_only_rate(OffPolicy a, const Env& proto) {
  auto env = proto.clone();
  Observation o = a.actor->observe(*env, env->reset(7));
  for (int t = 0; t < env->max_steps(); ++t) o = explore_step(a, *env, o, 8 + t);
  for (int k = 0; k < 50; ++k) update(a);  // warm-up
  constexpr int kUpdates = 1000;
  const double c0 = cpu_now();
  for (int k = 0; k < kUpdates; ++k) update(a);
  return kUpdates / (cpu_now() - c0);
}

/// RLtools' standalone Pendulum TD3 settings, one whole training run of 20,000 steps.
BenchCase matched_td3(const Env& env, std::uint64_t seed) {
  TrainConfig cfg = default_config(Algo::Td3);
  OffPolicyConfig& oc = cfg.off_policy;
  oc.hidden = 64;
  oc.batch_size = 100;
  oc.random_steps = 100;
  oc.learning_starts = 100;
  oc.noise_std = 0.1;
  cfg.eval_episodes = 10;
  auto agent = make_agent(cfg, env, std::nullopt, seed);
  BenchCase c;
  c.name = "td3_pendulum_matched_seed" + std::to_string(seed);
  time_training(*agent, env, 0, 20000 / env.max_steps(), c);
  c.final_return = evaluate(*agent, env, cfg).mean_return;
  return c;
}

BenchCase run_case(const std::string& name, Algo algo, const Env& env,
                   const std::optional<PwaLaw>& law, int episodes, int residual_hidden = 0) {
  TrainConfig cfg = default_config(algo);
  cfg.off_policy.residual_hidden = residual_hidden;
  cfg.off_policy.hidden = 64;
  cfg.off_policy.batch_size = 64;
  cfg.off_policy.random_steps = 0;
  cfg.off_policy.learning_starts = 64;  // the warm-up episode fills past this
  // The quadcopter's exploration as in configs/rl/quadcopter/*.yaml: with the default 0.1 the
  // noisy MPC leaves its domain and the case would time point location outside it instead.
  if (env.name() == "quadcopter") cfg.off_policy.noise_std = 0.02;
  auto agent = make_agent(cfg, env, law, 1);
  agent->train(env, 0, 1);  // warm-up: buffer filling, first updates, allocator
  BenchCase c;
  c.name = name;
  c.regions = law ? static_cast<int64_t>(law->regions.size()) : 1;
  time_training(*agent, env, 1, episodes, c);
  c.update_only_per_cpu_second = update_only_rate(make_off_policy_learner(cfg, env, law, 1), env);
  return c;
}

}  // namespace

std::vector<BenchCase> bench_rl(const BenchOptions& opts) {
  torch::set_num_threads(1);
  nn::set_blas_threads(1);
  std::vector<BenchCase> out;
  const auto pendulum = make_env("pendulum");
  for (int s = 0; s < opts.matched_seeds; ++s)
    out.push_back(matched_td3(*pendulum, static_cast<std::uint64_t>(s)));
  out.push_back(run_case("ddpg_pendulum", Algo::Ddpg, *pendulum, std::nullopt, opts.episodes));
  // PLCBC cases: a law that cannot be built is reported in the case, not fatal to the bench.
  auto plcbc_case = [&](const std::string& name, const std::string& env_name,
                        const std::string& law_path) {
    const auto env = make_env(env_name);
    double secs = 0.0;
    try {
      const PwaLaw law = law_of(*env, law_path, opts.law_time_limit, secs);
      for (const int residual : {0, 64}) {  // without and with the residual h (64x64)
        out.push_back(run_case(name + (residual ? "_residual" : ""), Algo::Plcbc, *env, law,
                               opts.episodes, residual));
        out.back().law_seconds = secs;
        out.back().law_status = to_string(law.info.status);
      }
    } catch (const std::exception& e) {
      BenchCase c;
      c.name = name;
      c.error = e.what();
      out.push_back(c);
    }
  };
  plcbc_case("plcbc_pendulum", "pendulum", opts.pendulum_law);
  plcbc_case("plcbc_quadcopter", "quadcopter", opts.quadcopter_law);
  return out;
}

}  // namespace plcbc::rl
