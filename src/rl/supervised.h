#pragma once
#include <cstdint>

#include "envs/env.h"
#include "pwa/pwa_law.h"
#include <random>

#include "rl/mlp_actor.h"
#include "rl/rl_config.h"

namespace plcbc::rl {

/// Regression data for SP+DDPG: observations and the explicit MPC's env actions there.
struct SupervisedData {
  Eigen::MatrixXd observations;  // [N, n]
  Eigen::MatrixXd actions;       // [N, m]
};

/// MPC rollouts (env seeds 2'000'000 + i, noise free) plus start states env.reset(3'000'000 + i),
/// each labelled with the explicit MPC's action there (mpc_u0, mapped by env.action_from_mpc).
SupervisedData mpc_dataset(const Env& env, const PwaLaw& law, const SupervisedConfig& cfg);

/// SP+DDPG's pre-training: minimises mean ||pi(o) - u_mpc||^2 over the data set with Adam
/// (minibatches drawn from `rng`, the learner's stream), then copies the actor into its target.
/// Returns the final mean squared error over the whole data set.
double pretrain_actor(MlpActor& actor, std::mt19937_64& rng, const Env& env, const PwaLaw& law,
                      const SupervisedConfig& cfg);

}  // namespace plcbc::rl
