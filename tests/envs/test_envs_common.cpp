#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "common/errors.h"
#include "control/active_set_qp.h"
#include "control/problem_yaml.h"
#include "envs/make_env.h"
#include "envs/mpc_policy.h"
#include "envs/problem_yaml_export.h"
#include "envs/rollout.h"

namespace plcbc {
namespace {

void expect_same_problem(const MpcProblem& a, const MpcProblem& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.A, b.A);
  EXPECT_EQ(a.B, b.B);
  EXPECT_EQ(a.c, b.c);
  EXPECT_EQ(a.Q, b.Q);
  EXPECT_EQ(a.R, b.R);
  EXPECT_EQ(a.horizon, b.horizon);
  EXPECT_EQ(a.terminal, b.terminal);
  // An LQR terminal is re-solved from the file; the same algorithm gives the same P.
  EXPECT_LT((a.P - b.P).norm(), 1e-9 * (1 + a.P.norm()));
  EXPECT_EQ(a.x_min, b.x_min);
  EXPECT_EQ(a.x_max, b.x_max);
  EXPECT_EQ(a.u_min, b.u_min);
  EXPECT_EQ(a.u_max, b.u_max);
  EXPECT_EQ(a.theta_min, b.theta_min);
  EXPECT_EQ(a.theta_max, b.theta_max);
}

TEST(Envs, ShippedConfigsAreTheEnvProblems) {
  for (const std::string& name : env_names()) {
    SCOPED_TRACE(name);
    const MpcProblem p = make_env(name)->mpc_problem();
    EXPECT_NO_THROW(validate(p));
    expect_same_problem(
        load_problem(std::string(PLCBC_SOURCE_DIR) + "/configs/" + name + "_n3.yaml"), p);
    expect_same_problem(parse_problem(problem_to_yaml(p, "round trip"), name), p);
  }
}

TEST(Envs, FactoryRejectsUnknownNamesAndOptions) {
  EXPECT_THROW(make_env("cartpole"), InputError);
  EnvOptions o;
  o.mass_error = 0.1;
  EXPECT_THROW(make_env("pendulum", o), InputError);
  EXPECT_THROW(make_env("traffic", o), InputError);
  EXPECT_EQ(make_env("quadcopter", o)->name(), "quadcopter");
  o.mass_error = 1.5;
  EXPECT_THROW(make_env("quadcopter", o), InputError);
  EnvOptions noise;
  noise.demand_noise = 0.1;
  EXPECT_THROW(make_env("quadcopter", noise), InputError);
  EXPECT_EQ(make_env("traffic", noise)->name(), "traffic");
}

TEST(Envs, ContractHoldsForEveryEnv) {
  for (const std::string& name : env_names()) {
    SCOPED_TRACE(name);
    auto env = make_env(name);
    const Eigen::VectorXd o = env->reset(1);
    EXPECT_EQ(o.size(), env->observation_low().size());
    EXPECT_EQ(env->state_names().size(), static_cast<std::size_t>(env->state().size()));
    EXPECT_EQ(env->action_names().size(), static_cast<std::size_t>(env->action_low().size()));
    EXPECT_EQ(env->info_names().size(), static_cast<std::size_t>(env->info().size()));
    EXPECT_EQ(env->mpc_parameter().size(), env->mpc_problem().nx());
    auto copy = env->clone();
    const Eigen::VectorXd a = 0.5 * (env->action_low() + env->action_high());
    // libsumo's one simulation cannot be copied: traffic-sumo's copy is reset to the same seed
    // after the original's step (envs/sumo_env.h).
    const bool sumo = name == "traffic-sumo";
    const StepResult r1 = env->step(a);
    if (sumo) env.reset(), copy->reset(1);
    const StepResult r2 = copy->step(a);
    EXPECT_EQ(r1.observation, r2.observation);
    EXPECT_EQ(r1.reward, r2.reward);
    Eigen::VectorXd bad = a;
    bad[0] = NAN;
    EXPECT_THROW((sumo ? copy : env)->step(bad), InputError);
  }
}

TEST(Envs, MpcPolicyIsTheQpSolution) {
  auto env = make_env("traffic");
  env->reset(3);
  MpcPolicy mpc(env->mpc_problem());
  const MpQp& qp = mpc.mpqp();
  const Eigen::VectorXd x = env->mpc_parameter();
  const QpSolution s = solve_qp(qp.H, qp.F.transpose() * x + qp.f, qp.G, qp.W + qp.E * x);
  ASSERT_EQ(s.status, QpStatus::Optimal);
  EXPECT_LT((mpc.u0(x) - s.z.head(4)).norm(), 1e-12);
  const Eigen::VectorXd u = mpc.u0(x);
  EXPECT_TRUE((u.array() >= env->mpc_problem().u_min.array() - 1e-9).all());
  EXPECT_TRUE((u.array() <= env->mpc_problem().u_max.array() + 1e-9).all());
  EXPECT_THROW(mpc.u0(Eigen::VectorXd::Zero(3)), InputError);
  // Pendulum: |thetadot| <= 8 cannot hold in the linear model from the bottom at full speed.
  MpcPolicy pend(make_env("pendulum")->mpc_problem());
  EXPECT_NO_THROW(pend.u0(Eigen::Vector2d(0.1, 0.0)));
  EXPECT_THROW(pend.u0(Eigen::Vector2d(3.0, 8.0)), InputError);
}

TEST(Envs, MpcBeatsTheZeroPolicy) {
  for (const std::string& name : {"quadcopter", "traffic"}) {
    SCOPED_TRACE(name);
    auto a = make_env(name), b = make_env(name);
    a->reset(0);
    b->reset(0);
    const RolloutResult mpc = rollout_episode(*a, implicit_mpc_policy(*a), 60);
    const RolloutResult zero = rollout_episode(*b, zero_policy(*b), 60);
    EXPECT_EQ(mpc.steps(), 60);
    EXPECT_GT(mpc.total_reward, zero.total_reward);
  }
}

TEST(Envs, RolloutCommandPendulumCsv) {
  const std::string dir = ::testing::TempDir();
  const std::string actions = dir + "/envs_actions.txt", out = dir + "/envs_traj.csv";
  std::ofstream(actions) << "# torques\n1.5\n-3\n\n0.25\n";
  const std::string cmd = std::string(PLCBC_BINARY) +
                          " rollout --env pendulum --init \"2.5,-1.25\" --actions " + actions +
                          " --out " + out + " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(out);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("step,theta,thetadot,action,reward", 0), 0u) << header;
  int rows = 0;
  std::vector<std::string> cells;
  while (std::getline(in, line)) {
    if (rows == 0) {
      std::stringstream ss(line);
      for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    }
    ++rows;
  }
  EXPECT_EQ(rows, 3);
  ASSERT_GE(cells.size(), 5u);
  EXPECT_EQ(std::stod(cells[1]), 2.5);
  EXPECT_EQ(std::stod(cells[2]), -1.25);
  EXPECT_EQ(std::stod(cells[4]), -0x1.9a24dd2f1a9fcp+2);  // the golden first reward
  // A NaN action is a clear input error (exit 2).
  std::ofstream(actions) << "nan\n";
  const std::string bad =
      std::string(PLCBC_BINARY) + " rollout --env pendulum --actions " + actions + " 2> /dev/null";
  EXPECT_EQ(WEXITSTATUS(std::system(bad.c_str())), 2);
}

// rollout --policy mpc --problem FILE: the implicit MPC of a problem file on the env. The env's
// own problem written by --write-problem and read back gives the env's MPC (same return to
// round-off); a problem of other sizes is an input error naming both; the CLI wires the option.
TEST(Envs, RolloutOfAProblemFileIsTheImplicitMpcOfThatProblem) {
  const std::string dir = ::testing::TempDir();
  const std::string problem = dir + "/envs_quad_problem.yaml";
  const std::string bin = std::string(PLCBC_BINARY);
  ASSERT_EQ(std::system((bin + " rollout --env quadcopter --write-problem " + problem).c_str()), 0);
  auto env = make_env("quadcopter");
  env->reset(1000000);
  const double own = rollout_episode(*env, implicit_mpc_policy(*env), 60).total_reward;
  env->reset(1000000);
  const double read =
      rollout_episode(*env, implicit_mpc_policy(*env, load_problem(problem), problem), 60).total_reward;
  EXPECT_NEAR(read, own, 1e-9 * std::abs(own));
  auto pendulum = make_env("pendulum");
  EXPECT_THROW(implicit_mpc_policy(*pendulum, load_problem(problem), problem), InputError);
  const std::string quiet = " > /dev/null 2>&1";
  EXPECT_EQ(std::system((bin + " rollout --env quadcopter --policy mpc --steps 5 --problem " +
                         problem + quiet).c_str()), 0);
  EXPECT_EQ(WEXITSTATUS(std::system((bin + " rollout --env pendulum --policy mpc --problem " +
                                     problem + quiet).c_str())), 2);
  EXPECT_EQ(WEXITSTATUS(std::system((bin + " rollout --env quadcopter --policy zero --problem " +
                                     problem + quiet).c_str())), 2);
}

TEST(Envs, ReadsNumberLists) {
  EXPECT_EQ(parse_number_list("3.14, -1", "--init"), Eigen::Vector2d(3.14, -1));
  EXPECT_THROW(parse_number_list("1,x", "--init"), InputError);
  EXPECT_THROW(parse_number_list("", "--init"), InputError);
}

}  // namespace
}  // namespace plcbc

namespace plcbc {
namespace {

TEST(Envs, ExplicitLawRolloutEqualsImplicitMpc) {
  const std::string dir = ::testing::TempDir();
  const std::string law = dir + "/envs_pendulum_law.json";
  const std::string bin = PLCBC_BINARY;
  ASSERT_EQ(std::system((bin + " solve " + PLCBC_SOURCE_DIR + "/configs/pendulum_n3.yaml -o " +
                         law + " > /dev/null")
                            .c_str()),
            0);
  auto implicit_env = make_env("pendulum"), explicit_env = make_env("pendulum");
  implicit_env->reset_to(Eigen::Vector2d(0.3, -0.2));
  explicit_env->reset_to(Eigen::Vector2d(0.3, -0.2));
  const RolloutResult a = rollout_episode(*implicit_env, implicit_mpc_policy(*implicit_env));
  const RolloutResult b = rollout_episode(*explicit_env, explicit_law_policy(law));
  ASSERT_EQ(a.steps(), 200);
  ASSERT_EQ(b.steps(), 200);
  for (int k = 0; k < 200; ++k) ASSERT_NEAR(a.rows[k].action[0], b.rows[k].action[0], 1e-6) << k;
  EXPECT_LT(std::fabs(implicit_env->mpc_parameter()[0]), 1e-3);  // balanced at the top
}

}  // namespace
}  // namespace plcbc
