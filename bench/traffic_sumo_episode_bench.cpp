// CPU time of traffic-sumo episodes (200 cycles = 20,000 SUMO seconds, mesoscopic) under the
// implicit MPC, the equal split and uniformly random greens (what a learner explores with).
// Usage: traffic_sumo_episode_bench [SEEDS]   (default 3; seeds 0 .. SEEDS-1)
// One CSV row per policy and seed: policy, seed, CPU-s, return, jam violations.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "bench/cpu_time.h"
#include "envs/make_env.h"
#include "envs/rollout.h"
#include "envs/seeded_rng.h"

int main(int argc, char** argv) {
#ifndef PLCBC_WITH_SUMO
  std::fprintf(stderr, "this build has no libsumo (env traffic-sumo)\n");
  return 2;
#else
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 3;
  std::printf("policy,seed,cpu_s,return,jam_violations\n");
  for (const std::string policy : {"mpc", "zero", "random"}) {
    for (int seed = 0; seed < seeds; ++seed) {
      auto env = plcbc::make_env("traffic-sumo");
      plcbc::SeededRng rng(static_cast<std::uint64_t>(seed));
      const plcbc::EnvPolicy random = [&](const plcbc::Env& e) {
        Eigen::VectorXd a(e.action_low().size());
        for (Eigen::Index i = 0; i < a.size(); ++i)
          a[i] = rng.uniform(e.action_low()[i], e.action_high()[i]);
        return a;
      };
      const double t0 = plcbc::bench::process_cpu_seconds();
      env->reset(static_cast<std::uint64_t>(seed));
      const plcbc::RolloutResult r = plcbc::rollout_episode(
          *env, policy == "mpc"    ? plcbc::implicit_mpc_policy(*env)
                : policy == "zero" ? plcbc::zero_policy(*env)
                                   : random);
      const double t1 = plcbc::bench::process_cpu_seconds();
      std::printf("%s,%d,%.2f,%.1f,%d\n", policy.c_str(), seed, t1 - t0, r.total_reward,
                  r.total_violations);
    }
  }
  return 0;
#endif
}
