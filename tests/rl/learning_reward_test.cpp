// train.violation_cost: the reward a learner stores is the env's reward minus the price of the
// step's constraint violations; the env's own reward (what returns report) is unchanged.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <limits>

#include "common/errors.h"
#include "envs/make_env.h"
#include "rl/explore.h"
#include "rl/mlp_learner.h"
#include "rl/rl_config.h"

namespace plcbc::rl {
namespace {

TEST(LearningReward, StoredRewardCarriesThePriceOfTheStepsViolations) {
  torch::set_num_threads(1);
  const auto proto = make_env("pendulum");
  OffPolicyConfig cfg = ddpg_defaults();
  cfg.random_steps = 0;
  cfg.noise_std = 0.0;
  MlpLearner l = make_mlp_learner(cfg, *proto, 3);
  const double cost = 10.0;
  auto env = proto->clone();
  int priced = 0, free = 0;
  // From theta = pi/2 at thetadot 7.9, gravity alone (15 sin theta dt = 0.75) pushes the
  // speed past the |thetadot| <= 8 clip whatever the torque (+-0.15); from rest upright it cannot.
  for (const Eigen::Vector2d start : {Eigen::Vector2d(M_PI / 2, 7.9), Eigen::Vector2d(0.0, 0.0)}) {
    Observation o = observe(l, *env, env->reset_to(start));
    const int64_t before = l.core.buffer.region_size(0);
    const StepResult res = explore_step(l, *env, o, nullptr, nullptr, cost);
    const int v = env->last_step_violations();
    const Batch b = region_contents(l.core.buffer, 0);
    ASSERT_EQ(b.reward.size(0), before + 1);
    EXPECT_DOUBLE_EQ(b.reward[before][0].item<double>(), res.reward - cost * v);
    (v > 0 ? priced : free) += 1;
  }
  EXPECT_EQ(priced, 1);
  EXPECT_EQ(free, 1);
}

TEST(LearningReward, TheCostMustBeFiniteAndNonNegative) {
  for (const char* bad : {"-1", ".nan", ".inf"}) {
    TrainConfig c = default_config(Algo::Ddpg);
    apply_yaml(c, std::string("train: {violation_cost: ") + bad + "}\n", "v.yaml");
    EXPECT_THROW(validate(c), InputError) << bad;
  }
  TrainConfig c = default_config(Algo::Ddpg);
  apply_yaml(c, "train: {violation_cost: 5}\n", "v.yaml");
  validate(c);
  EXPECT_EQ(c.violation_cost, 5.0);
}

}  // namespace
}  // namespace plcbc::rl
