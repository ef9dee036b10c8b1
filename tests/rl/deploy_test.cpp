// plcbc deploy's library side on short pendulum PLCBC runs: the header, compiled by the system's
// cc, applies the trainer's evaluation policy (RegionActor::act) state by state and episode by
// episode; the law file beside it is an ordinary law; bad run directories are refused.
#include "rl/deploy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <iostream>
#include <random>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/tolerances.h"
#include "envs/compiled_controller.h"
#include "envs/make_env.h"
#include "pwa/law_io.h"
#include "pwa/locate.h"
#include "pwa/retuned_law_report.h"
#include "rl/evaluate.h"
#include "rl/finished_run.h"
#include "rl/region_actor.h"
#include "rl_test_util.h"

namespace plcbc::rl {
namespace {

using testing::TempDir;
using testing::write_config;

// Short runs: learning starts after 64 steps, so 3 episodes of 200 steps make ~540 updates of
// every visited region (and of h from the first update on).
constexpr const char* kNoResidual =
    "train: {eval_every: 100, eval_episodes: 1, safety_filter: false}\n"
    "off_policy: {residual_hidden: 0, learning_starts: 64}\n";
constexpr const char* kResidual =
    "train: {eval_every: 100, eval_episodes: 1, safety_filter: false}\n"
    "off_policy: {residual_hidden: 16, residual_start: 0, learning_starts: 64}\n";

void train(const TempDir& dir, const std::string& yaml, Algo algo = Algo::Plcbc,
           int64_t episodes = 3) {
  const auto env = make_env("pendulum");
  TrainOptions o;
  o.algo = algo;
  o.episodes = episodes;
  o.seed = 4;
  o.out_dir = dir.str();
  o.show_progress = false;
  // As `plcbc train` runs it: the per-env overrides, then the test's.
  o.config_files = {write_config(dir, "c.yaml", yaml)};
  if (algo == Algo::Plcbc)
    o.config_files.insert(o.config_files.begin(),
                          std::string(PLCBC_SOURCE_DIR) + "/configs/rl/pendulum/plcbc.yaml");
  run_training(*env, o);
  std::filesystem::remove(dir.file("c.yaml"));
}

std::string input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

/// The header of the run in `dir`, written to dir/controller.h and compiled.
std::unique_ptr<CompiledController> compile(const TempDir& dir, const DeployedPolicy& p) {
  write_file_atomic(dir.file("controller.h"), deploy_header(p, "pend", dir.str()));
  return std::make_unique<CompiledController>(dir.file("controller.h"));
}

/// 10,000 true pendulum states: angles over two turns (the MPC state wraps them), speeds beyond
/// the MPC's |thetadot| <= 8 too (outside the law's domain: the least-violation region).
std::vector<Eigen::Vector2d> states() {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> th(-2 * M_PI, 2 * M_PI), thd(-9.0, 9.0);
  std::vector<Eigen::Vector2d> out;
  for (int i = 0; i < 10000; ++i) out.emplace_back(th(rng), thd(rng));
  return out;
}

/// The actor's own action and region at the env's state (OffPolicyAgent::policy_action).
struct ActorAction {
  Eigen::VectorXd u;
  int64_t region;
};
ActorAction actor_action(FinishedRun& run, const Env& env, const Eigen::VectorXd& obs) {
  Actor& actor = *run.agent->off_policy()->actor;
  const Observation o = actor.observe(env, obs);
  return {actor.to_env(env, actor.act(o)), o.region};
}

/// The header's closed-loop episodes (P_control_state on the env's observation and MPC state)
/// against the run's evaluation episodes from the same seeds: the same steps, the same return
/// within `rel` (relative).
void expect_same_episodes(FinishedRun& run, const CompiledController& cc,
                          const std::vector<std::uint64_t>& seeds, double rel) {
  for (std::uint64_t seed : seeds) {
    const RolloutResult ev = evaluation_episode(*run.agent, *run.env, seed);
    auto env = run.env->clone();
    const Eigen::VectorXd first = env->reset(seed);
    const RolloutResult h = run_episode(*env, first, [&](const Env& e, const Eigen::VectorXd& obs) {
      const Eigen::VectorXd x = e.mpc_parameter();
      Eigen::VectorXd u(1);
      EXPECT_GE(cc.control_state(obs.data(), x.data(), u.data()), 0);
      return u;
    });
    ASSERT_EQ(h.steps(), ev.steps());
    EXPECT_NEAR(h.total_reward, ev.total_reward, rel * std::fabs(ev.total_reward))
        << "seed " << seed;
  }
}

TEST(Deploy, AffineLawsGiveTheEvaluationActionOn10000States) {
  TempDir dir("deploy_affine");
  train(dir, kNoResidual);
  FinishedRun run = load_finished_run(dir.str());
  const DeployedPolicy p = deployed_policy(run);
  EXPECT_FALSE(p.residual.has_value());
  // Training moved the laws: otherwise this test would only compare the MPC with itself.
  double moved = 0.0;
  for (std::size_t r = 0; r < p.law.regions.size(); ++r)
    moved = std::max(moved, (p.law.regions[r].F.topRows(1) - run.law->regions[r].F.topRows(1))
                                .cwiseAbs()
                                .maxCoeff());
  EXPECT_GT(moved, 1e-6);
  const auto cc = compile(dir, p);
  ASSERT_EQ(cc->obs_dim(), 3);
  ASSERT_EQ(cc->x_dim(), 2);
  ASSERT_EQ(cc->u_dim(), 1);
  EXPECT_FALSE(cc->filter_missing());
  auto env = run.env->clone();
  double worst = 0.0, worst_obs = 0.0;
  int same_region_obs = 0;
  for (const Eigen::Vector2d& s : states()) {
    const Eigen::VectorXd obs = env->reset_to(s);
    const Eigen::VectorXd x = env->mpc_parameter();
    const Eigen::VectorXd a = run.agent->act(*env, obs);  // the evaluation action (no filter)
    const ActorAction ref = actor_action(run, *env, obs);
    double u = NAN, u_obs = NAN;
    ASSERT_EQ(cc->control_state(obs.data(), x.data(), &u), ref.region) << s.transpose();
    worst = std::max(worst, std::fabs(u - a[0]));
    // From the float32 observation alone: the angle and speed to ~1e-7, so close, not equal.
    same_region_obs += cc->control(obs.data(), &u_obs) == ref.region;
    worst_obs = std::max(worst_obs, std::fabs(u_obs - a[0]));
  }
  EXPECT_LE(worst, tol::kDeployAffine);
  EXPECT_GE(same_region_obs, 9990);
  EXPECT_LE(worst_obs, 1e-3);
  std::cout << "affine: max |du| " << worst << " from the MPC state, " << worst_obs
            << " from the observation (" << same_region_obs << " of 10000 in the same region)\n";
}

TEST(Deploy, ResidualRunMatchesWithinFloatPrecision) {
  TempDir dir("deploy_residual");
  train(dir, kResidual);
  FinishedRun run = load_finished_run(dir.str());
  const DeployedPolicy p = deployed_policy(run);
  ASSERT_TRUE(p.residual.has_value());
  const auto cc = compile(dir, p);
  auto env = run.env->clone();
  // The bound on |h| over the box: every state inside it (|thetadot| <= 8) has |h| within it;
  // the applied h is |clip(base + h) - base| <= |h| for base in the clip box.
  const RetunedLawReport report = retuned_law_report(*run.law, p.law);
  const double h_bound = residual_bound(p, *run.env, report).value().magnitude()[0];
  double worst = 0.0, largest_h = 0.0, largest_h_in_box = 0.0;
  for (const Eigen::Vector2d& s : states()) {
    const Eigen::VectorXd obs = env->reset_to(s);
    const Eigen::VectorXd x = env->mpc_parameter();
    const Eigen::VectorXd a = run.agent->act(*env, obs);
    const ActorAction ref = actor_action(run, *env, obs);
    double u = NAN;
    ASSERT_EQ(cc->control_state(obs.data(), x.data(), &u), ref.region);
    worst = std::max(worst, std::fabs(u - a[0]));
    // What h adds: the header's action against the clipped affine part alone.
    const Eigen::VectorXd lin = p.box.clip(region_u0(p.law, static_cast<int>(ref.region), x));
    largest_h = std::max(largest_h, std::fabs(u - lin[0]));
    if (std::fabs(s[1]) <= 8.0)
      largest_h_in_box = std::max(largest_h_in_box, std::fabs(u - lin[0]));
  }
  EXPECT_LE(largest_h_in_box, h_bound + tol::kDeployFloat);
  std::cout << "residual: |h| <= " << h_bound << " over the box (interval), largest seen "
            << largest_h_in_box << "\n";
  EXPECT_LE(worst, tol::kDeployFloat);
  EXPECT_GT(largest_h, 1e-4);  // h is trained and in the header
  std::cout << "residual: max |du| " << worst << ", largest |h| effect " << largest_h << "\n";
}

TEST(Deploy, ClosedLoopReturnsOfTheHeaderEqualTheEvaluationEpisodes) {
  for (const char* yaml : {kNoResidual, kResidual}) {
    TempDir dir("deploy_loop");
    train(dir, yaml);
    FinishedRun run = load_finished_run(dir.str());
    const auto cc = compile(dir, deployed_policy(run));
    expect_same_episodes(run, *cc, {0u, 1u, 1000000u}, 1e-9);
  }
}

TEST(Deploy, NanObservationGivesMinusOneAndLeavesUUntouched) {
  TempDir dir("deploy_nan");
  train(dir, kResidual, Algo::Plcbc, 1);
  FinishedRun run = load_finished_run(dir.str());
  const auto cc = compile(dir, deployed_policy(run));
  const double obs[3] = {1.0, NAN, 0.0}, x[2] = {NAN, 0.0}, good_obs[3] = {1.0, 0.0, 0.0};
  double u = 123.0;
  EXPECT_EQ(cc->control(obs, &u), -1);
  EXPECT_EQ(cc->control_state(good_obs, x, &u), -1);
  EXPECT_EQ(u, 123.0);
}

// A residual run trained with the safety filter (configs/rl/pendulum/plcbc.yaml's setting).
constexpr const char* kFiltered =
    "train: {eval_every: 100, eval_episodes: 1, safety_filter: true}\n"
    "off_policy: {residual_hidden: 16, residual_start: 0, learning_starts: 64}\n";

TEST(Deploy, WithoutItsExplicitFormTheFilterIsDeclaredMissing) {
  TempDir dir("deploy_filter_missing");
  train(dir, kFiltered, Algo::Plcbc, 1);
  FinishedRun run = load_finished_run(dir.str());
  const DeployedPolicy p = deployed_policy(run);
  EXPECT_TRUE(p.safety_filter);
  const std::string header = deploy_header(p, "pend", dir.str());
  EXPECT_NE(header.find("Safety filter: NOT INCLUDED"), std::string::npos);
  const auto cc = compile(dir, p);
  EXPECT_TRUE(cc->filter_missing());
  EXPECT_FALSE(cc->has_filter());
}

/// 10,000 states for the filter: half of states(), half near the speed bound (|thetadot| in
/// [7, 9]), where the filter acts.
std::vector<Eigen::Vector2d> filter_states() {
  std::vector<Eigen::Vector2d> out = states();
  out.resize(5000);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> th(-2 * M_PI, 2 * M_PI), thd(7.0, 9.0);
  std::bernoulli_distribution sign(0.5);
  for (int i = 0; i < 5000; ++i) out.emplace_back(th(rng), sign(rng) ? thd(rng) : -thd(rng));
  return out;
}

/// The header of `p` against Agent::act (the run's h, clip and online filter) on the 10,000
/// filter_states (speeds beyond the box too: there the explicit route's dense QP filters): the same
/// region, and the action within `tolerance`; then the closed loop, whose episodes return what
/// the evaluation episodes return.
void expect_filtered_evaluation(const TempDir& dir, FinishedRun& run, const DeployedPolicy& p,
                                double tolerance) {
  const auto cc = compile(dir, p);
  EXPECT_TRUE(cc->has_filter());
  EXPECT_FALSE(cc->filter_missing());
  auto env = run.env->clone();
  double worst = 0.0;
  int outcomes[3] = {0, 0, 0};  // what the run's filter did: accepted, projected, outside
  for (const Eigen::Vector2d& s : filter_states()) {
    const Eigen::VectorXd obs = env->reset_to(s);
    const Eigen::VectorXd x = env->mpc_parameter();
    const Eigen::VectorXd a = run.agent->act(*env, obs);  // filtered
    const ActorAction ref = actor_action(run, *env, obs);  // before the filter
    double u = NAN;
    ASSERT_EQ(cc->control_state(obs.data(), x.data(), &u), ref.region) << s.transpose();
    worst = std::max(worst, std::fabs(u - a[0]));
    ++outcomes[static_cast<int>(run.agent->safety_filter()->filter(x, ref.u).outcome)];
  }
  EXPECT_LE(worst, tolerance);
  // Each of the filter's answers was compared.
  for (int o : outcomes) EXPECT_GT(o, 0);
  std::cout << (p.filter_laws ? "explicit" : "dense QP") << " filter: max |du| " << worst
            << " (the run's filter accepted " << outcomes[0] << ", projected " << outcomes[1]
            << ", outside " << outcomes[2] << " of 10000)\n";
  expect_same_episodes(run, *cc, {0u, 1000000u}, 1e-6);
}

// Both routes of the filter on one run. The explicit filter: h's float precision plus its
// agreement with the online filter (the filter moves its answer no more than its input). The
// dense QP is the online filter's algorithm: h's float precision alone.
TEST(Deploy, TheFilterInTheHeaderGivesTheFilteredEvaluationActionOn10000States) {
  TempDir dir("deploy_filter");
  train(dir, kFiltered);
  FinishedRun run = load_finished_run(dir.str());
  DeployedPolicy p = deployed_policy(run);
  ASSERT_TRUE(p.safety_filter);
  p.filter_qp = *run.agent->safety_filter();
  p.filter_laws = solve_run_filter(run, MpqpSettings{});
  ASSERT_EQ(p.filter_laws->accept.info.status, MpqpStatus::Solved);
  ASSERT_EQ(p.filter_laws->projection.info.status, MpqpStatus::Solved);
  expect_filtered_evaluation(dir, run, p, tol::kDeployFloat + tol::kExplicitFilter);
  p.filter_laws.reset();
  expect_filtered_evaluation(dir, run, p, tol::kDeployFloat);
}

// DDPG and TD3: the MLP actor in float and tanh in double, then the filter (explicit), against
// Agent::act; the header returns region 0, as Observation::region of the MLP actor is.
TEST(Deploy, DdpgAndTd3ActorsGiveTheFilteredEvaluationActionOn10000States) {
  for (Algo algo : {Algo::Ddpg, Algo::Td3}) {
    SCOPED_TRACE(to_string(algo));
    TempDir dir("deploy_mlp");
    train(dir,
          "train: {eval_every: 100, eval_episodes: 1, safety_filter: true}\n"
          "off_policy: {learning_starts: 64}\n",
          algo, 2);
    FinishedRun run = load_finished_run(dir.str());
    DeployedPolicy p = deployed_policy(run);
    ASSERT_TRUE(p.actor.has_value());
    EXPECT_EQ(p.actor->in(), 3);  // the pendulum's observation
    const std::string header = deploy_header(p, "pend", dir.str());
    EXPECT_EQ(header.find("pend_law_"), std::string::npos);  // no law in it
    p.filter_qp = *run.agent->safety_filter();
    p.filter_laws = solve_run_filter(run, MpqpSettings{});
    expect_filtered_evaluation(dir, run, p, tol::kDeployFloat + tol::kExplicitFilter);
    // A law given for a run that has none is not the run's.
    EXPECT_NE(input_error([&] { load_finished_run(dir.str(), dir.file("any.json")); })
                  .find("any.json: not the run's law"),
              std::string::npos);
  }
}

TEST(Deploy, TheLawFileIsAnOrdinaryLawWithTheTrainedU0) {
  TempDir dir("deploy_law");
  train(dir, kNoResidual, Algo::Plcbc, 2);
  FinishedRun run = load_finished_run(dir.str());
  const DeployedPolicy p = deployed_policy(run);
  save_law(p.law, dir.file("trained.law.json"));
  const PwaLaw back = load_law(dir.file("trained.law.json"));
  ASSERT_EQ(back.regions.size(), run.law->regions.size());
  const Actor& actor = *run.agent->off_policy()->actor;
  const auto& ra = dynamic_cast<const RegionActor&>(actor);
  for (std::size_t r = 0; r < back.regions.size(); ++r) {
    EXPECT_EQ(back.regions[r].F.topRows(1), ra.weight(static_cast<int64_t>(r)));
    EXPECT_EQ(back.regions[r].g.head(1), ra.bias(static_cast<int64_t>(r)));
    EXPECT_EQ(back.regions[r].H, run.law->regions[r].H);  // the MPC's regions
  }
}

TEST(Deploy, TheRegionReportBoundsEveryAppliedUnclippedInput) {
  TempDir dir("deploy_report");
  train(dir, kNoResidual);
  FinishedRun run = load_finished_run(dir.str());
  const DeployedPolicy p = deployed_policy(run);
  // The MPC itself keeps its input bounds and its next state within the speed bound in every
  // region (its constraints at k = 0 and k = 1).
  const RetunedLawReport mpc = retuned_law_report(*run.law, *run.law);
  EXPECT_EQ(mpc.u_within, 15);
  EXPECT_EQ(mpc.x_within, 15);
  EXPECT_EQ(mpc.max_dF, 0.0);
  // The trained law: the LP range of each region holds every sampled state's unclipped u0.
  const RetunedLawReport rep = retuned_law_report(*run.law, p.law);
  ASSERT_EQ(rep.lp_failures, 0);
  EXPECT_GT(rep.max_dF, 0.0);
  auto env = run.env->clone();
  int checked = 0;
  for (const Eigen::Vector2d& s : states()) {
    env->reset_to(s);
    const Eigen::VectorXd x = env->mpc_parameter();
    const int r = locate_sequential(p.law, x);
    if (r < 0) continue;
    const double u = region_u0(p.law, r, x)[0];
    const RetunedRegion& g = rep.regions[static_cast<std::size_t>(r)];
    EXPECT_LE(u, g.u_high(0) + 1e-9);
    EXPECT_GE(u, g.u_low(0) - 1e-9);
    if (g.u_within) EXPECT_LE(std::fabs(u), 2.0 + 1e-9);  // the pendulum's torque bound
    ++checked;
  }
  EXPECT_GT(checked, 1000);
}


TEST(Deploy, BadRunDirectoriesAreRefusedNamingTheFile) {
  TempDir dir("deploy_bad");
  train(dir, kNoResidual, Algo::Plcbc, 1);
  // Not finished: final_episode.csv is written when a run completes.
  std::filesystem::rename(dir.file("final_episode.csv"), dir.file("f"));
  EXPECT_NE(input_error([&] { load_finished_run(dir.str()); }).find("final_episode.csv"),
            std::string::npos);
  std::filesystem::rename(dir.file("f"), dir.file("final_episode.csv"));
  // A config that is not the checkpoint's.
  const std::string config = read_file(dir.file("config.yaml"));
  std::string edited = config;
  edited.replace(edited.find("actor_lr: "), 10, "actor_lr: 0.5 #");
  write_file_atomic(dir.file("config.yaml"), edited);
  const std::string e = input_error([&] { load_finished_run(dir.str()); });
  EXPECT_NE(e.find("checkpoint.pt"), std::string::npos) << e;
  EXPECT_NE(e.find("actor_lr"), std::string::npos) << e;
  write_file_atomic(dir.file("config.yaml"), config);
  // A law that is not the run's.
  PwaLaw other = load_finished_run(dir.str()).law.value();
  other.regions[0].g(0) += 1.0;
  save_law(other, dir.file("other.json"));
  EXPECT_NE(input_error([&] { load_finished_run(dir.str(), dir.file("other.json")); })
                .find("law_content"),
            std::string::npos);
  // Another algorithm.
  TempDir mpc("deploy_mpc");
  train(mpc, "train: {eval_every: 100, eval_episodes: 1}\n", Algo::Mpc, 1);
  const std::string a = input_error([&] { deployed_policy(load_finished_run(mpc.str())); });
  EXPECT_NE(a.find("run.yaml: field 'algo' is mpc"), std::string::npos) << a;
}

}  // namespace
}  // namespace plcbc::rl
