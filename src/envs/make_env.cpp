#include "envs/make_env.h"

#include "common/errors.h"
#include "envs/pendulum_env.h"
#include "envs/quadcopter_env.h"
#include "envs/traffic_env.h"
#ifdef PLCBC_WITH_SUMO
#include "envs/sumo_env.h"
#endif

namespace plcbc {

std::vector<std::string> env_names() {
  return {"pendulum", "quadcopter", "traffic", "traffic-sumo"};
}

std::unique_ptr<Env> make_env(const std::string& name, const EnvOptions& options) {
  auto unused = [&](bool set, const std::string& option) {
    if (set) throw InputError("env '" + name + "' has no " + option + " option");
  };
  if (name == "pendulum") {
    unused(options.mass_error != 0.0, "mass error");
    unused(options.demand_noise != 0.0, "demand noise");
    unused(options.demand_factor.has_value(), "demand factor");
    return std::make_unique<PendulumEnv>();
  }
  if (name == "quadcopter") {
    unused(options.demand_noise != 0.0, "demand noise");
    unused(options.demand_factor.has_value(), "demand factor");
    QuadcopterParams p;
    p.mass_error = options.mass_error;
    return std::make_unique<QuadcopterEnv>(p);
  }
  if (name == "traffic" || name == "traffic-sumo") {
    unused(options.mass_error != 0.0, "mass error");
    TrafficParams p = name == "traffic" ? TrafficParams{} : sumo_traffic_params();
    p.demand_noise = options.demand_noise;
    if (options.demand_factor) p.demand_factor = *options.demand_factor;
    if (name == "traffic") return std::make_unique<TrafficEnv>(p);
#ifdef PLCBC_WITH_SUMO
    return std::make_unique<SumoTrafficEnv>(p);
#else
    throw InputError("env 'traffic-sumo' is not in this build: CMake found no libsumo (install "
                     "the package sumo, as scripts/setup.sh does, and configure again)");
#endif
  }
  throw InputError("unknown env '" + name +
                   "' (expected pendulum, quadcopter, traffic or traffic-sumo)");
}

}  // namespace plcbc
