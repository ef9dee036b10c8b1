// traffic-sumo (envs/sumo_env.h): SUMO driven through libsumo, with traffic's interface.
#include <gtest/gtest.h>

#include <thread>

#include "common/errors.h"
#include "envs/make_env.h"
#include "envs/rollout.h"

#ifdef PLCBC_WITH_SUMO
#include "envs/sumo_env.h"

namespace plcbc {
namespace {

TrafficParams short_episodes(int steps) {
  TrafficParams p = sumo_traffic_params();
  p.max_steps = steps;
  return p;
}

TEST(SumoEnv, ConservesVehicles) {
  // Every vehicle placed or arrived is on a link, on an exit edge, in an entry queue, or gone.
  SumoTrafficEnv env(short_episodes(8));
  env.reset(4);
  const Eigen::VectorXd a = 0.5 * (env.action_low() + env.action_high());
  for (int k = 0; k < 7; ++k) {
    env.step(k % 2 ? env.action_low() : a);
    const TrafficCounters& c = env.counters();
    const Eigen::VectorXd s = env.state();
    const double stored = s.head(11).sum() + env.on_exit_edges() + s.tail(11).sum();
    ASSERT_EQ(c.initial + c.arrived, c.exited() + stored) << "cycle " << k;
    ASSERT_GE(c.arrived, c.entered);
  }
  EXPECT_GT(env.counters().exited_junction, 0.0);
  EXPECT_GT(env.counters().exited_inside, 0.0);
  EXPECT_GT(env.counters().initial, 0.0);
}

TEST(SumoEnv, SameSeedSameEpisode) {
  auto run = [](std::uint64_t seed) {
    SumoTrafficEnv env(short_episodes(4));
    std::vector<Eigen::VectorXd> xs{env.reset(seed)};
    double ret = 0;
    for (int k = 0; k < 4; ++k) {
      const StepResult r = env.step(Eigen::Vector4d(20, 60, 40, 30));
      xs.push_back(r.observation);
      ret += r.reward;
    }
    return std::make_pair(xs, ret);
  };
  const auto a = run(9), b = run(9), c = run(10);
  EXPECT_EQ(a.first, b.first);
  EXPECT_EQ(a.second, b.second);
  EXPECT_NE(a.first, c.first);
}

TEST(SumoEnv, OneSimulationPerProcess) {
  SumoTrafficEnv first(short_episodes(2)), second(short_episodes(2));
  first.reset(1);
  // The same thread cannot wait for itself: a clear refusal while `first` is mid-episode.
  EXPECT_THROW(second.reset(1), InputError);
  // Another thread waits until the episode ends (truncated after 2 cycles), then runs.
  double other_reward = 0;
  std::thread worker([&] {
    SumoTrafficEnv third(short_episodes(1));
    third.reset(2);
    other_reward = third.step(third.action_low()).reward;
  });
  first.step(first.action_low());
  const StepResult last = first.step(first.action_low());
  EXPECT_TRUE(last.truncated);
  worker.join();
  EXPECT_LT(other_reward, 0.0);
  EXPECT_THROW(first.step(first.action_low()), InputError);  // its episode ended: reset first
  EXPECT_NO_THROW(second.reset(1));
  // A copy has the settings, not the simulation.
  auto copy = second.clone();
  EXPECT_THROW(copy->step(copy->action_low()), InputError);
}

TEST(SumoEnv, StateAndActionsAreTraffics) {
  SumoTrafficEnv env(short_episodes(2));
  const Eigen::VectorXd x = env.reset(3);
  EXPECT_EQ(x.size(), 11);
  EXPECT_TRUE((x.array() >= 0).all());
  EXPECT_TRUE((x.array() <= env.network().x_max.array()).all());
  EXPECT_EQ(env.action_low(), Eigen::Vector4d::Constant(5.0));
  EXPECT_EQ(env.mpc_parameter(), x);
  Eigen::Vector4d bad = Eigen::Vector4d::Constant(40.0);
  bad[1] = NAN;
  EXPECT_THROW(env.step(bad), InputError);
  EXPECT_THROW(env.reset_to(Eigen::VectorXd::Constant(11, 1e3)), InputError);
  const Eigen::VectorXd placed = env.reset_to(Eigen::VectorXd::Constant(11, 4.0));
  EXPECT_EQ(env.counters().initial, 44.0);
  EXPECT_LE(placed.sum(), 44.0);
}

TEST(SumoEnv, MpcBeatsTheEqualSplit) {
  // At the env's demand (docs/envs.md, "Demand factor") the MPC keeps the entry queues
  // bounded; the equal split lets them grow (seed 0: -403 against -2415 over 200 cycles).
  // Each env is destroyed before the next one resets (one simulation per process).
  auto run = [](bool use_mpc) {
    auto env = make_env("traffic-sumo");
    env->reset(0);
    return rollout_episode(*env, use_mpc ? implicit_mpc_policy(*env) : zero_policy(*env), 80);
  };
  const RolloutResult mpc = run(true), equal = run(false);
  EXPECT_GT(mpc.total_reward, equal.total_reward);
  EXPECT_LT(mpc.total_violations, equal.total_violations);
}

}  // namespace
}  // namespace plcbc

#else

TEST(SumoEnv, AbsentWithoutLibsumo) {
  EXPECT_THROW(plcbc::make_env("traffic-sumo"), plcbc::InputError);
}

#endif
