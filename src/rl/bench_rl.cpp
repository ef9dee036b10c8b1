#include "rl/bench_rl.h"

#include <torch/torch.h>

#include <chrono>

#include "control/condense.h"
#include "envs/make_env.h"
#include "mpqp/mpqp_solver.h"
#include "pwa/law_io.h"
#include "rl/agent.h"

namespace plcbc::rl {

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

PwaLaw law_of(const Env& env, const std::string& path, double& seconds) {
  const double t0 = now();
  PwaLaw law;
  if (!path.empty()) {
    law = load_law(path);
  } else {
    const MpcProblem p = env.mpc_problem();
    MpqpSolution s = solve_mpqp(condense(p));
    law = PwaLaw{p, std::move(s.regions), s.info};
  }
  seconds = now() - t0;
  return law;
}

BenchCase run_case(const std::string& name, Algo algo, const Env& env,
                   const std::optional<PwaLaw>& law, int episodes) {
  TrainConfig cfg = default_config(algo);
  cfg.off_policy.hidden = 64;
  cfg.off_policy.batch_size = 64;
  cfg.off_policy.random_steps = 0;
  cfg.off_policy.learning_starts = 64;  // the warm-up episode fills past this
  auto agent = make_agent(cfg, env, law, 1);
  agent->train(env, 0, 1);  // warm-up: buffer filling, first updates, allocator
  BenchCase c;
  c.name = name;
  c.regions = law ? static_cast<int64_t>(law->regions.size()) : 1;
  const int64_t u0 = agent->updates();
  const double t0 = now();
  for (int e = 1; e <= episodes; ++e) agent->train(env, e, 1);
  c.seconds = now() - t0;
  c.updates = agent->updates() - u0;
  c.updates_per_second = static_cast<double>(c.updates) / c.seconds;
  return c;
}

}  // namespace

std::vector<BenchCase> bench_rl(const BenchOptions& opts) {
  torch::set_num_threads(1);
  std::vector<BenchCase> out;
  const auto pendulum = make_env("pendulum");
  out.push_back(run_case("ddpg_pendulum", Algo::Ddpg, *pendulum, std::nullopt, opts.episodes));
  double secs = 0.0;
  const PwaLaw plaw = law_of(*pendulum, opts.pendulum_law, secs);
  out.push_back(run_case("plcbc_pendulum", Algo::Plcbc, *pendulum, plaw, opts.episodes));
  out.back().law_seconds = secs;
  const auto quad = make_env("quadcopter");
  const PwaLaw qlaw = law_of(*quad, opts.quadcopter_law, secs);
  out.push_back(run_case("plcbc_quadcopter", Algo::Plcbc, *quad, qlaw, opts.episodes));
  out.back().law_seconds = secs;
  return out;
}

}  // namespace plcbc::rl
