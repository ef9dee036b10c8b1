#include <gtest/gtest.h>

#include <cmath>

#include "common/errors.h"
#include "envs/seeded_rng.h"
#include "envs/traffic_env.h"

namespace plcbc {
namespace {

double total(const Eigen::VectorXd& state, int from, int n) { return state.segment(from, n).sum(); }

TEST(Traffic, ConservesVehicles) {
  for (double noise : {0.0, 0.3}) {
    TrafficParams params;
    params.demand_noise = noise;
    TrafficEnv env(params);
    env.reset(11);
    const int L = env.network().n_links();
    const Eigen::VectorXd s0 = env.state();
    SeededRng rng(5);
    for (int k = 0; k < 60; ++k) {
      Eigen::VectorXd a(4);
      for (int i = 0; i < 4; ++i) a[i] = rng.uniform(-10.0, 90.0);  // some out of range
      env.step(a);
      const Eigen::VectorXd s = env.state();
      const TrafficCounters& c = env.counters();
      // in = out + stored, at the links and at the entry queues
      ASSERT_NEAR(c.entered, c.exited() + total(s, 0, L) - total(s0, 0, L), 1e-8) << k;
      ASSERT_NEAR(c.arrived, c.entered + total(s, L, L) - total(s0, L, L), 1e-8) << k;
    }
    EXPECT_GT(env.counters().exited_junction, 0.0);
    EXPECT_GT(env.counters().exited_inside, 0.0);
  }
}

TEST(Traffic, GreensHonourSumsAndMinimums) {
  TrafficEnv env;
  const TrafficNetwork& n = env.network();
  EXPECT_EQ(env.action_low(), Eigen::Vector4d::Constant(5.0));
  EXPECT_EQ(env.action_high(), Eigen::Vector4d::Constant(75.0));
  for (const Eigen::Vector4d& a : {Eigen::Vector4d(40, 40, 40, 40), Eigen::Vector4d(0, 100, -3, 75),
                                   Eigen::Vector4d(5, 74.5, 12.25, 1e9)}) {
    const Eigen::VectorXd g = env.stage_greens(a);
    ASSERT_EQ(g.size(), 9);
    for (int j = 0; j < n.n_junctions(); ++j) {
      const int s = n.first_stage(j);
      double sum = 0;
      for (int i = 0; i < n.stages_of_junction[static_cast<std::size_t>(j)]; ++i) {
        EXPECT_GE(g[s + i], n.min_green[j]);
        sum += g[s + i];
      }
      EXPECT_NEAR(sum, n.cycle - n.lost_time[j], 1e-12) << "junction " << j;
    }
  }
  EXPECT_EQ(env.stage_greens(Eigen::Vector4d(0, 100, 30, 30))[0], 5.0);
  EXPECT_EQ(env.stage_greens(Eigen::Vector4d(0, 100, 30, 30))[3], 75.0);
  EXPECT_EQ(env.stage_greens(Eigen::Vector4d(0, 100, 30, 30))[2], 80.0);  // junction B
}

TEST(Traffic, OccupancyStaysInTheUnitInterval) {
  TrafficParams params;
  params.demand_noise = 0.5;
  TrafficEnv env(params);
  env.reset(2);
  SeededRng rng(9);
  for (int k = 0; k < 80; ++k) {
    const StepResult r = env.step(Eigen::Vector4d(rng.uniform(5, 75), rng.uniform(5, 75),
                                                  rng.uniform(5, 75), rng.uniform(5, 75)));
    const Eigen::VectorXd occ = env.occupancy();
    ASSERT_GE(occ.minCoeff(), 0.0);
    ASSERT_LE(occ.maxCoeff(), 1.0);
    EXPECT_EQ(env.info().head(11), occ);
    for (int z = 0; z < 11; ++z) {
      EXPECT_GE(r.observation[z], env.observation_low()[z]);
      EXPECT_LE(r.observation[z], env.observation_high()[z]);
    }
    EXPECT_LT(r.reward, 0.0);
  }
}

TEST(Traffic, RewardIsMinusTheTimeSpent) {
  // Empty network and no demand: nothing moves, nothing is spent.
  TrafficEnv env;
  env.reset_to(Eigen::VectorXd::Zero(11));
  const StepResult r = env.step(Eigen::Vector4d::Constant(40));
  EXPECT_GT(r.reward,
            -100.0 * env.counters().arrived / 3600.0 - 1e-12);  // at most all arrivals x 100 s
  EXPECT_LT(r.reward, 0.0);
  // A full network: the time spent is at least the vehicles held for the cycle, in hours.
  TrafficEnv full;
  full.reset_to(full.network().x_max);
  const StepResult f = full.step(Eigen::Vector4d::Constant(40));
  EXPECT_LT(f.reward, 0.0);
  EXPECT_GT(-f.reward, 0.0);
}

TEST(Traffic, JammedLinksAcceptNothing) {
  // Links 3 and 7 feed each other. Both full: with whole-link gating they deadlock (neither
  // moves, nobody can enter them); gating by turn lets link 3 discharge towards link 6.
  Eigen::VectorXd x = Eigen::VectorXd::Constant(11, 1.0);
  x[2] = 60;
  x[6] = 40;
  TrafficParams literal;
  literal.whole_link_gating = true;
  TrafficEnv stuck(literal), flowing;
  stuck.reset_to(x);
  flowing.reset_to(x);
  stuck.step(Eigen::Vector4d::Constant(40));
  flowing.step(Eigen::Vector4d::Constant(40));
  EXPECT_EQ(stuck.state()[2], 60.0);
  EXPECT_EQ(stuck.state()[6], 40.0);
  // Link 3 discharged towards link 6, so demand could enter it: less waits at its entry.
  EXPECT_LT(flowing.state()[11 + 2], stuck.state()[11 + 2]);
  EXPECT_NEAR(stuck.state()[11 + 2], 100.0 * 1500 / 3600, 1e-9);  // every arrival waited
}

TEST(Traffic, SeedingAndBadActions) {
  TrafficParams params;
  params.demand_noise = 0.2;
  TrafficEnv a(params), b(params);
  EXPECT_EQ(a.reset(4), b.reset(4));
  EXPECT_NE(TrafficEnv(params).reset(5), a.state().head(11));
  for (int k = 0; k < 20; ++k) {
    const StepResult ra = a.step(Eigen::Vector4d(30, 40, 50, 20));
    const StepResult rb = b.step(Eigen::Vector4d(30, 40, 50, 20));
    ASSERT_EQ(ra.observation, rb.observation);
    ASSERT_EQ(ra.reward, rb.reward);
  }
  EXPECT_THROW(a.step(Eigen::Vector4d(30, NAN, 50, 20)), InputError);
  EXPECT_THROW(a.step(Eigen::VectorXd::Constant(9, 40)), InputError);
  EXPECT_THROW(a.reset_to(Eigen::VectorXd::Constant(11, -1)), InputError);
  EXPECT_THROW(a.reset_to(Eigen::VectorXd::Constant(5, 1)), InputError);
  params.demand_noise = -1;
  EXPECT_THROW(TrafficEnv{params}, InputError);
}

TEST(Traffic, MpcEliminatesTheGreenEqualities) {
  TrafficEnv env;
  const MpcProblem p = env.mpc_problem();
  EXPECT_NO_THROW(validate(p));
  const TrafficNetwork& n = env.network();
  const Eigen::MatrixXd B = n.sfm_B();
  SeededRng rng(1);
  for (int t = 0; t < 5; ++t) {
    Eigen::VectorXd x(11), u(4);
    for (int z = 0; z < 11; ++z) x[z] = rng.uniform(0, n.x_max[z]);
    for (int i = 0; i < 4; ++i) u[i] = rng.uniform(p.u_min[i], p.u_max[i]);
    const Eigen::VectorXd full =
        x + B * env.stage_greens(env.action_from_mpc(u)) + n.cycle * n.demand;
    EXPECT_LT((p.A * x + p.B * u + p.c - full).norm(), 1e-10);
  }
  EXPECT_EQ(p.Q(0, 0), 1.0 / 60);
  EXPECT_EQ(p.R(3, 3), 1e-4);
  EXPECT_EQ(p.horizon, 3);
  EXPECT_TRUE(std::isinf(p.x_max[0]));
  EXPECT_EQ(p.theta_max, n.x_max);
  EXPECT_EQ(p.theta_min, Eigen::VectorXd::Zero(11));
  EXPECT_EQ(env.action_from_mpc(Eigen::Vector4d::Zero()), Eigen::Vector4d::Constant(40));
}

TEST(Traffic, NetworkTables) {
  const TrafficNetwork& n = five_junction_network();
  EXPECT_EQ(n.n_links(), 11);
  EXPECT_EQ(n.n_junctions(), 5);
  EXPECT_EQ(n.n_stages(), 9);
  // Each link sends at most all its vehicles on (shares per source link sum to <= 1).
  for (int c = 0; c < 11; ++c) EXPECT_LE(n.split.col(c).sum(), 1.0 + 1e-12) << "link " << c + 1;
  EXPECT_EQ(n.split(3, 0), 0.6);  // table row 4, column 1
  EXPECT_EQ(n.exit[4], 0.1);
  EXPECT_DOUBLE_EQ(n.saturation[9], 600.0 / 3600);
}

}  // namespace
}  // namespace plcbc
