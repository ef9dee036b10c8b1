#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "envs/env.h"

namespace plcbc {

/// Options shared by the env factory (each env reads the ones that concern it; setting one an
/// env does not use is an InputError, so a typo'd experiment does not silently run without it).
struct EnvOptions {
  double mass_error = 0.0;    // quadcopter: true mass = (1 - eps) m0, eps in [0, 1)
  double demand_noise = 0.0;  // traffic: relative std of the per-cycle demand
  /// traffic, traffic-sumo: the table's demand times this; unset = the env's default
  /// (TrafficParams::demand_factor, docs/envs.md).
  std::optional<double> demand_factor;
};

/// The names make_env accepts: pendulum, quadcopter, traffic, traffic-sumo (traffic-sumo needs a
/// build with libsumo; without, make_env refuses it with an InputError that says so).
std::vector<std::string> env_names();

/// Builds an env by name; unknown name or an option the env does not use -> InputError.
std::unique_ptr<Env> make_env(const std::string& name, const EnvOptions& options = {});

}  // namespace plcbc
