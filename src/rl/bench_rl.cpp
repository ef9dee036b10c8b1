#include "rl/bench_rl.h"

#include <torch/torch.h>

#include <chrono>
#include <ctime>

#include "common/errors.h"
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

PwaLaw law_of(const Env& env, const std::string& path, double time_limit, double& seconds) {
  const double t0 = now();
  PwaLaw law;
  if (!path.empty()) {
    law = load_law(path);
  } else {
    const MpcProblem p = env.mpc_problem();
    MpqpSettings settings;
    settings.threads = 1;
    settings.time_limit_s = time_limit;
    MpqpSolution s = solve_mpqp(condense(p), settings);
    law = PwaLaw{p, std::move(s.regions), s.info};
  }
  if (law.regions.empty())
    throw InputError("bench rl: the explicit law of " + env.name() + " has no regions (solver " +
                     to_string(law.info.status) + ")");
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
  const std::clock_t c0 = std::clock();
  for (int e = 1; e <= episodes; ++e) agent->train(env, e, 1);
  c.seconds = now() - t0;
  c.cpu_seconds = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  c.updates_per_cpu_second = static_cast<double>(agent->updates() - u0) / c.cpu_seconds;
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
  // PLCBC cases: a law that cannot be built is reported in the case, not fatal to the bench.
  auto plcbc_case = [&](const std::string& name, const std::string& env_name,
                        const std::string& law_path) {
    const auto env = make_env(env_name);
    double secs = 0.0;
    try {
      const PwaLaw law = law_of(*env, law_path, opts.law_time_limit, secs);
      out.push_back(run_case(name, Algo::Plcbc, *env, law, opts.episodes));
      out.back().law_seconds = secs;
      out.back().law_status = to_string(law.info.status);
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
