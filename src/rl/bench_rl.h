#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace plcbc::rl {

/// One case of `plcbc bench rl`: gradient updates per second of the off-policy core inside the
/// real training loop (env steps, acting, replay sampling, one update per step), one thread.
struct BenchCase {
  std::string name;      // ddpg_pendulum, plcbc_pendulum[_residual], plcbc_quadcopter[_residual]
  int64_t regions = 1;   // replay buffers / policy regions
  int64_t updates = 0;   // updates timed
  double seconds = 0.0;  // wall time of the timed episodes
  double updates_per_second = 0.0;
  double cpu_seconds = 0.0;  // process CPU time of the timed episodes (robust to a busy machine)
  double updates_per_cpu_second = 0.0;
  /// update() alone on a filled buffer (no env steps, no acting), per CPU-second: separates the
  /// cost of the update from the cost of locating states while acting.
  double update_only_per_cpu_second = 0.0;
  double law_seconds = 0.0;  // time to solve the explicit law (PLCBC cases), not timed above
  std::string
      law_status;     // solver status; "time_limit" = a partial law (speed is per region count)
  std::string error;  // why the case could not run (e.g. the law failed), else empty
};

struct BenchOptions {
  int episodes = 5;          // timed episodes per case (after one warm-up episode)
  std::string pendulum_law;  // law JSON files; empty = solve the env's mpQP
  std::string quadcopter_law;
  double law_time_limit = 60.0;  // seconds for solving a law that was not given (partial after)
};

/// DDPG (64x64 MLPs, batch 64) on the pendulum, then PLCBC-DDPG at the pendulum's and the
/// quadcopter's region counts, each without and with the residual network (64x64).
std::vector<BenchCase> bench_rl(const BenchOptions& opts);

}  // namespace plcbc::rl
