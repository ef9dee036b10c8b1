// train.violation_cost: the reward a learner stores is the env's reward minus the price of the
// step's constraint violations; the env's own reward (what returns report) is unchanged.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/errors.h"
#include "envs/make_env.h"
#include "rl/learning_reward.h"
#include "rl/rl_config.h"

namespace plcbc::rl {
namespace {

// The price on real pendulum steps: one that violates (the speed clip) and one that does not.
TEST(LearningReward, ARewardCarriesThePriceOfTheStepsViolations) {
  const auto env = make_env("pendulum");
  const double cost = 10.0;
  int priced = 0, free = 0;
  // From theta = pi/2 at thetadot 7.9, gravity alone (15 sin theta dt = 0.75) pushes the
  // speed past the |thetadot| <= 8 clip whatever the torque (+-0.15); from rest upright it cannot.
  for (const Eigen::Vector2d start : {Eigen::Vector2d(M_PI / 2, 7.9), Eigen::Vector2d(0.0, 0.0)}) {
    env->reset_to(start);
    const StepResult res = env->step(Eigen::VectorXd::Zero(1));
    const int v = env->last_step_violations();
    EXPECT_DOUBLE_EQ(learning_reward(res.reward, v, cost), res.reward - cost * v);
    EXPECT_EQ(learning_reward(res.reward, v, 0.0), res.reward);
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
