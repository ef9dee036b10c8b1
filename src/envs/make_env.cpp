#include "envs/make_env.h"

#include "common/errors.h"
#include "envs/pendulum_env.h"
#include "envs/quadcopter_env.h"
#include "envs/traffic_env.h"

namespace plcbc {

std::vector<std::string> env_names() { return {"pendulum", "quadcopter", "traffic"}; }

std::unique_ptr<Env> make_env(const std::string& name, const EnvOptions& options) {
  auto unused = [&](bool set, const std::string& option) {
    if (set) throw InputError("env '" + name + "' has no " + option + " option");
  };
  if (name == "pendulum") {
    unused(options.mass_error != 0.0, "mass error");
    unused(options.demand_noise != 0.0, "demand noise");
    return std::make_unique<PendulumEnv>();
  }
  if (name == "quadcopter") {
    unused(options.demand_noise != 0.0, "demand noise");
    QuadcopterParams p;
    p.mass_error = options.mass_error;
    return std::make_unique<QuadcopterEnv>(p);
  }
  if (name == "traffic") {
    unused(options.mass_error != 0.0, "mass error");
    TrafficParams p;
    p.demand_noise = options.demand_noise;
    return std::make_unique<TrafficEnv>(p);
  }
  throw InputError("unknown env '" + name + "' (expected pendulum, quadcopter or traffic)");
}

}  // namespace plcbc
