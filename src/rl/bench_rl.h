#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace plcbc::rl {

/// One case of `plcbc bench rl`, one thread, process CPU time (robust to a busy machine).
struct BenchCase {
  std::string name;     // td3_pendulum_matched_seedK, ddpg_pendulum, plcbc_pendulum[_residual],
                        // plcbc_quadcopter[_residual]
  int64_t regions = 1;  // replay buffers / policy regions
  int64_t steps = 0;    // env steps timed
  int64_t updates = 0;  // gradient updates timed
  double seconds = 0.0;      // wall time of the timed training
  double cpu_seconds = 0.0;  // its process CPU time
  double steps_per_cpu_second = 0.0;
  double updates_per_cpu_second = 0.0;
  /// update() alone on a filled buffer (no env steps, no acting), per CPU-second: separates the
  /// cost of the update from the cost of locating states while acting (0 = not measured).
  double update_only_per_cpu_second = 0.0;
  double final_return = 0.0;  // matched TD3: mean return of 10 evaluation episodes after training
  double law_seconds = 0.0;   // time to solve the explicit law (PLCBC cases), not timed above
  std::string law_status;     // solver status; "time_limit" = a partial law (speed per region count)
  std::string error;          // why the case could not run (e.g. the law failed), else empty
};

struct BenchOptions {
  int episodes = 5;          // timed episodes of the DDPG and PLCBC cases (after one warm-up)
  int matched_seeds = 3;     // seeds of the matched TD3 case (0 = skip it)
  std::string pendulum_law;  // law JSON files; empty = solve the env's mpQP
  std::string quadcopter_law;
  double law_time_limit = 60.0;  // seconds for solving a law that was not given (partial after)
};

/// First the matched TD3 setting (RLtools' standalone Pendulum TD3: 20,000 steps, batch 100,
/// actor 64x64 and two 64x64 critics, 100 random warm-up steps, exploration 0.1), a whole
/// training run per seed; then DDPG (64x64, batch 64) on the pendulum and PLCBC-DDPG at the
/// pendulum's and the quadcopter's region counts, each without and with the residual h (64x64).
std::vector<BenchCase> bench_rl(const BenchOptions& opts);

}  // namespace plcbc::rl
