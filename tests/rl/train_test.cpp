// End-to-end tests of `plcbc train`'s loop on the pendulum: learning, PLCBC = MPC at episode 0,
// resume equivalence and crash safety of checkpoints.
#include "rl/train.h"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "common/errors.h"
#include "common/run_lock.h"
#include "envs/make_env.h"
#include "envs/rollout.h"
#include "pwa/law_io.h"
#include "rl/checkpoint_file.h"
#include "rl_test_util.h"

namespace plcbc::rl {
namespace {

using testing::TempDir;
using testing::write_config;

/// The resume-equivalence comparison: every column but the wall-clock seconds.
void expect_same_rows(const std::vector<ProgressRow>& a, const std::vector<ProgressRow>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE("row " + std::to_string(i));
    EXPECT_EQ(a[i].episode, b[i].episode);
    EXPECT_EQ(a[i].steps, b[i].steps);
    EXPECT_EQ(a[i].ret, b[i].ret);  // bit for bit
    EXPECT_EQ(a[i].eval_return, b[i].eval_return);
    EXPECT_EQ(a[i].violations, b[i].violations);
    EXPECT_EQ(a[i].eval_violations, b[i].eval_violations);
    EXPECT_EQ(a[i].updates, b[i].updates);
  }
}

TrainOptions options(Algo algo, const TempDir& dir, int64_t episodes, std::uint64_t seed) {
  TrainOptions o;
  o.algo = algo;
  o.episodes = episodes;
  o.seed = seed;
  o.out_dir = dir.str();
  o.show_progress = false;
  return o;
}

/// A random policy's mean return on the evaluation seeds (uniform torques).
double random_policy_return(const Env& proto, const TrainConfig& cfg) {
  std::mt19937_64 rng(99);
  double total = 0.0;
  for (int i = 0; i < cfg.eval_episodes; ++i) {
    auto env = proto.clone();
    env->reset(cfg.eval_seed + static_cast<std::uint64_t>(i));
    for (int t = 0; t < env->max_steps(); ++t) {
      Eigen::VectorXd u(1);
      u[0] = -2.0 + 4.0 * static_cast<double>(rng() >> 11) * 0x1.0p-53;
      const auto r = env->step(u);
      total += r.reward;
      if (r.truncated || r.terminated) break;
    }
  }
  return total / cfg.eval_episodes;
}

TEST(Train, DdpgOnPendulumImprovesClearlyOverRandom) {
  const auto env = make_env("pendulum");
  TempDir dir("ddpg_learn");
  auto o = options(Algo::Ddpg, dir, 21, 1);
  o.config_files = {write_config(dir, "h.yaml",
                                 "train: {eval_every: 20, eval_episodes: 5}\n"
                                 "off_policy: {random_steps: 600, learning_starts: 600}\n")};
  const auto r = run_training(*env, o);
  ASSERT_EQ(r.rows.size(), 21u);
  const double random = random_policy_return(*env, r.config);
  ASSERT_TRUE(r.rows[20].eval_return.has_value());
  const double trained = *r.rows[20].eval_return;
  std::cout << "random " << random << ", untrained " << *r.rows[0].eval_return << ", after 20 "
            << trained << "\n";
  EXPECT_GT(trained, random + 400.0);
  EXPECT_GT(trained, *r.rows[0].eval_return + 400.0);
}

TEST(Train, ProgressCsvHasHeaderAndOneRowPerEpisode) {
  const auto env = make_env("pendulum");
  TempDir dir("csv");
  auto o = options(Algo::Mpc, dir, 3, 4);
  o.config_files = {write_config(dir, "h.yaml", "train: {eval_every: 2, eval_episodes: 1}\n")};
  run_training(*env, o);
  std::ifstream in(dir.file("progress.csv"));
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("episode,steps,return,eval_return,violations,seconds", 0), 0u) << header;
  int rows = 0;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  rows = static_cast<int>(lines.size());
  EXPECT_EQ(rows, 3);
  const auto parsed = parse_progress_csv(read_file(dir.file("progress.csv")));
  ASSERT_EQ(parsed.size(), 3u);
  EXPECT_TRUE(parsed[0].eval_return.has_value());  // episode 0: before any training
  EXPECT_FALSE(parsed[1].eval_return.has_value());
  EXPECT_TRUE(parsed[2].eval_return.has_value());  // every E = 2 episodes
  EXPECT_EQ(parsed[0].steps, 200);
}

TEST(Train, SecondsColumnIsTheWallTimeEvenWithCheckpointsEveryEpisode) {
  // With a checkpoint after every episode the column must still count each interval once.
  const auto env = make_env("pendulum");
  TempDir dir("secs");
  auto o = options(Algo::Mpc, dir, 12, 4);
  o.config_files = {write_config(dir, "h.yaml", "train: {eval_every: 100, checkpoint_every: 1}\n")};
  const auto t0 = std::chrono::steady_clock::now();
  const auto res = run_training(*env, o);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(res.rows.size(), 12u);
  for (std::size_t i = 1; i < res.rows.size(); ++i)
    EXPECT_GE(res.rows[i].seconds, res.rows[i - 1].seconds);
  EXPECT_LE(res.rows.back().seconds, wall);
  // Also the file written at the end: the trained policy's evaluation episode, step by step.
  std::ifstream traj(dir.file("final_episode.csv"));
  std::string header, line;
  std::getline(traj, header);
  EXPECT_EQ(header.rfind("step,", 0), 0u) << header;
  int steps = 0;
  while (std::getline(traj, line)) ++steps;
  EXPECT_EQ(steps, 200);
}

TEST(Train, PlcbcAtEpisodeZeroEvaluatesExactlyAsMpc) {
  const auto env = make_env("pendulum");
  TempDir law_dir("law");
  TrainOptions lo = options(Algo::Mpc, law_dir, 0, 0);
  const PwaLaw law = law_for_run(*env, lo);  // solved once, cached as law_dir/law.json
  ASSERT_GT(law.regions.size(), 1u);
  double evals[2];
  int i = 0;
  for (Algo algo : {Algo::Mpc, Algo::Plcbc}) {
    TempDir dir("eq");
    auto o = options(algo, dir, 1, 7);
    o.law_path = law_dir.file("law.json");
    o.config_files = {write_config(dir, "h.yaml", "train: {eval_episodes: 3}\n")};
    const auto r = run_training(*env, o);
    ASSERT_TRUE(r.rows.at(0).eval_return.has_value());
    evals[i++] = *r.rows[0].eval_return;
  }
  EXPECT_NEAR(evals[1], evals[0], 1e-9 * std::abs(evals[0]))
      << "plcbc " << evals[1] << " mpc " << evals[0];
}

/// Small, fast settings so that a few episodes exercise warm-up, updates and evaluation.
const char* kSmall =
    "train: {eval_every: 2, eval_episodes: 1, checkpoint_every: 2}\n"
    "off_policy: {batch_size: 16, learning_starts: 100, buffer_size: 500}\n"
    "supervised: {rollout_episodes: 1, sampled_states: 50, epochs: 3}\n"
    "ppo: {workers: 2, epochs: 2, minibatch: 100}\n";

class Resume : public ::testing::TestWithParam<Algo> {};

TEST(Train, PlcbcWithResidualAndSafetyFilterResumesExactly) {
  const auto env = make_env("pendulum");
  TempDir whole("whole_rf"), cut("cut_rf");
  const std::string yaml =
      "train: {eval_every: 2, eval_episodes: 1, checkpoint_every: 2, safety_filter: true}\n"
      "off_policy: {batch_size: 16, learning_starts: 100, buffer_size: 500, "
      "residual_hidden: 8}\n";
  auto a = options(Algo::Plcbc, whole, 6, 3);
  a.config_files = {write_config(whole, "h.yaml", yaml)};
  const auto full = run_training(*env, a);
  auto b = options(Algo::Plcbc, cut, 6, 3);
  b.config_files = a.config_files;
  b.crash_after = 5;
  run_training(*env, b);
  b.crash_after = -1;
  b.resume = true;
  const auto resumed = run_training(*env, b);
  EXPECT_EQ(resumed.resumed_from, 4);
  expect_same_rows(full.rows, resumed.rows);
}

TEST(Train, SafetyFilterCountsWhatItDoesInProgressCsv) {
  // DDPG's first 1,000 steps act uniformly at random: on the pendulum some of those inputs make
  // the MPC's |thetadot| <= 8 unsatisfiable over its horizon (projected) and some states are
  // outside its feasible set (fallback). Without the filter both columns stay 0.
  const auto env = make_env("pendulum");
  int64_t counted[2][2] = {{0, 0}, {0, 0}};
  for (int on = 0; on < 2; ++on) {
    TempDir dir(on ? "filter_on" : "filter_off");
    auto o = options(Algo::Ddpg, dir, 3, 5);
    o.config_files = {write_config(dir, "h.yaml",
                                   std::string("train: {eval_episodes: 1, safety_filter: ") +
                                       (on ? "true" : "false") + "}\n")};
    for (const auto& r : run_training(*env, o).rows) {
      counted[on][0] += r.interventions;
      counted[on][1] += r.outside;
    }
  }
  EXPECT_EQ(counted[0][0], 0);
  EXPECT_EQ(counted[0][1], 0);
  EXPECT_GT(counted[1][0], 0);
  EXPECT_GT(counted[1][1], 0);
}

TEST_P(Resume, CrashThenResumeEqualsAnUninterruptedRun) {
  const auto env = make_env("pendulum");
  const Algo algo = GetParam();
  TempDir whole("whole"), cut("cut");
  auto a = options(algo, whole, 6, 3);
  a.config_files = {write_config(whole, "h.yaml", kSmall)};
  const auto full = run_training(*env, a);
  ASSERT_EQ(full.rows.size(), 6u);

  auto b = options(algo, cut, 6, 3);
  b.config_files = a.config_files;
  b.crash_after = 5;  // checkpoint at 4, progress rows up to 5, then "killed"
  if (algo == Algo::Dppo) b.crash_after = 3;  // iterations of 2: checkpoint at 2, rows to 4
  const auto partial = run_training(*env, b);
  EXPECT_GT(partial.rows.size(), 2u);
  EXPECT_EQ(parse_progress_csv(read_file(cut.file("progress.csv"))).size(), partial.rows.size());
  // A later crash in the middle of writing the next checkpoint leaves its temporary file.
  { std::ofstream(checkpoint_path(cut.str()) + ".tmp.12345") << "half a checkpoi"; }

  b.crash_after = -1;
  b.resume = true;
  const auto resumed = run_training(*env, b);
  EXPECT_TRUE(resumed.resumed);
  EXPECT_EQ(resumed.resumed_from, algo == Algo::Dppo ? 2 : 4);
  expect_same_rows(full.rows, resumed.rows);
  expect_same_rows(full.rows, parse_progress_csv(read_file(cut.file("progress.csv"))));
}

TEST_P(Resume, ExtendingAFinishedRunEqualsAnUninterruptedLongerRun) {
  // A finished 4-episode run continued by `train --resume --episodes 6` (4 is a whole number of
  // DPPO iterations of kSmall's 2 workers) must equal a 6-episode run started at once.
  const auto env = make_env("pendulum");
  const Algo algo = GetParam();
  TempDir whole("whole_ext"), cut("cut_ext");
  auto a = options(algo, whole, 6, 4);
  a.config_files = {write_config(whole, "h.yaml", kSmall)};
  const auto full = run_training(*env, a);
  auto b = options(algo, cut, 4, 4);
  b.config_files = a.config_files;
  run_training(*env, b);
  b.episodes = 6;
  b.resume = true;
  const auto extended = run_training(*env, b);
  EXPECT_EQ(extended.resumed_from, 4);
  expect_same_rows(full.rows, extended.rows);
}

TEST(TrainResume, ADppoRunEndedInsideAnIterationIsNotExtended) {
  // kSmall: ppo.workers 2. A 3-episode run's last iteration collected one episode and updated on
  // it; an uninterrupted 5-episode run updates on episodes 2-3 together, so the extension is
  // refused (naming the option), not run into a different result.
  const auto env = make_env("pendulum");
  TempDir dir("dppo_odd");
  auto o = options(Algo::Dppo, dir, 3, 2);
  o.config_files = {write_config(dir, "h.yaml", kSmall)};
  run_training(*env, o);
  o.episodes = 5;
  o.resume = true;
  try {
    run_training(*env, o);
    FAIL() << "extension accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ppo.workers = 2"), std::string::npos) << e.what();
  }
  o.episodes = 3;  // the same budget resumes (nothing to do)
  EXPECT_NO_THROW(run_training(*env, o));
}

INSTANTIATE_TEST_SUITE_P(Algos, Resume,
                         ::testing::Values(Algo::Ddpg, Algo::Td3, Algo::Plcbc, Algo::SpDdpg,
                                           Algo::Dppo),
                         [](const auto& info) {
                           std::string s = to_string(info.param);
                           s.erase(std::remove(s.begin(), s.end(), '-'), s.end());
                           return s;
                         });

TEST(Train, TruncatedCheckpointIsAnInputErrorNotACrash) {
  const auto env = make_env("pendulum");
  TempDir dir("trunc");
  auto o = options(Algo::Ddpg, dir, 2, 1);
  o.config_files = {write_config(dir, "h.yaml", kSmall)};
  run_training(*env, o);
  const std::string ck = checkpoint_path(dir.str());
  const std::string bytes = read_file(ck);
  { std::ofstream(ck, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 2); }
  o.resume = true;
  o.episodes = 4;
  EXPECT_THROW(run_training(*env, o), InputError);
}

TEST(Train, RefusesToOverwriteARunWithoutResume) {
  const auto env = make_env("pendulum");
  TempDir dir("twice");
  auto o = options(Algo::Mpc, dir, 1, 1);
  o.config_files = {write_config(dir, "h.yaml", "train: {eval_episodes: 1}\n")};
  run_training(*env, o);
  EXPECT_THROW(run_training(*env, o), InputError);
}

TEST(Train, UnknownConfigKeyIsRejected) {
  const auto env = make_env("pendulum");
  TempDir dir("badkey");
  auto o = options(Algo::Ddpg, dir, 1, 1);
  o.config_files = {write_config(dir, "h.yaml", "off_policy: {batchsize: 3}\n")};
  EXPECT_THROW(run_training(*env, o), InputError);
}

/// The InputError message of run_training(env, o), or "" if it succeeds.
std::string train_error(const Env& env, const TrainOptions& o) {
  try {
    run_training(env, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void expect_contains(const std::string& msg, const std::string& fragment) {
  EXPECT_NE(msg.find(fragment), std::string::npos) << "message: '" << msg << "'";
}

/// A finished 2-episode DDPG run (checkpoint at 2) in dir, and the options that made it.
TrainOptions finished_run(const Env& env, const TempDir& dir) {
  auto o = options(Algo::Ddpg, dir, 2, 1);
  o.config_files = {write_config(dir, "h.yaml", kSmall)};
  run_training(env, o);
  o.resume = true;
  return o;
}

TEST(TrainResume, AnotherSeedIsRefusedNamingTheField) {
  const auto env = make_env("pendulum");
  TempDir dir("seed");
  auto o = finished_run(*env, dir);
  o.seed = 2;
  o.episodes = 4;
  const std::string msg = train_error(*env, o);
  expect_contains(msg,
                  dir.file("run.yaml") + ": field 'seed' is 1 in the run, but 2 from this command");
}

TEST(TrainResume, AnEditedConfigIsRefusedNamingTheField) {
  const auto env = make_env("pendulum");
  TempDir dir("config");
  auto o = finished_run(*env, dir);
  o.episodes = 4;
  write_config(dir, "h.yaml", std::string(kSmall) + "train: {eval_every: 3}\n");
  expect_contains(train_error(*env, o), "duplicate key 'train'");  // a repeated section
  write_config(dir, "h.yaml",
               std::string(kSmall).replace(std::string(kSmall).find("batch_size: 16"), 14,
                                           "batch_size: 32"));
  expect_contains(
      train_error(*env, o),
      "field 'off_policy.batch_size' is 16 in the run, but 32 from the defaults and --config "
      "files of this command");
  // Editing the run's own config.yaml instead is caught the same way.
  write_config(dir, "h.yaml", kSmall);
  const std::string stored = read_file(dir.file("config.yaml"));
  write_config(dir, "config.yaml",
               std::string(stored).replace(stored.find("batch_size: 16"), 14, "batch_size: 8"));
  expect_contains(train_error(*env, o),
                  dir.file("config.yaml") + ": field 'off_policy.batch_size' is 8");
  write_config(dir, "config.yaml", stored);
  EXPECT_EQ(train_error(*env, o), "");  // the same options resume (to 4 episodes)
}

// The pendulum's law, solved once (cached in a directory that lives as long as the tests).
const std::string& pendulum_law_file() {
  static TempDir dir("pendulum_law");
  static const std::string path = [] {
    const auto env = make_env("pendulum");
    save_law(solve_complete_law(env->mpc_problem(), "pendulum"), dir.file("law.json"));
    return dir.file("law.json");
  }();
  return path;
}

// Another problem's law of the right sizes was accepted for the env's MPC.
TEST(TrainLaw, ALawOfAnotherProblemIsRefusedUnlessAllowed) {
  const auto env = make_env("pendulum");
  TempDir dir("foreign");
  PwaLaw law = load_law(pendulum_law_file());
  law.problem.mpc()->R *= 2.0;  // another problem with the same sizes (and regions)
  save_law(law, dir.file("foreign.json"));
  auto o = options(Algo::Mpc, dir, 0, 0);
  o.law_path = dir.file("foreign.json");
  expect_contains(train_error(*env, o), dir.file("foreign.json") +
                                            ": field 'problem.R' differs from the pendulum");
  o.allow_foreign_law = true;
  EXPECT_EQ(train_error(*env, o), "");
}

// --resume with another law of the same region count continued the run.
TEST(TrainResume, AnotherLawOfTheSameRegionCountIsRefused) {
  const auto env = make_env("pendulum");
  TempDir dir("other_law");
  auto o = options(Algo::Mpc, dir, 1, 0);
  o.config_files = {write_config(dir, "h.yaml", kSmall)};
  o.law_path = pendulum_law_file();
  run_training(*env, o);
  PwaLaw law = load_law(pendulum_law_file());
  law.regions[0].g(0) += 1e-3;  // same problem, same region count, other numbers
  save_law(law, dir.file("edited.json"));
  o.law_path = dir.file("edited.json");
  o.resume = true;
  o.episodes = 2;
  const std::string msg = train_error(*env, o);
  expect_contains(msg, dir.file("run.yaml") + ": field 'law_content' is ");
}

TEST(TrainResume, FewerEpisodesThanDoneIsAnError) {
  const auto env = make_env("pendulum");
  TempDir dir("fewer");
  auto o = finished_run(*env, dir);
  o.episodes = 1;
  expect_contains(train_error(*env, o), "--episodes 1 is fewer than the 2 episodes");
  o.episodes = 2;  // as many as done: nothing to add, accepted
  EXPECT_EQ(train_error(*env, o), "");
}

TEST(TrainResume, AStartedRunWithoutCheckpointIsNotOverwrittenByAFreshOne) {
  const auto env = make_env("pendulum");
  TempDir dir("nockpt");
  auto o = options(Algo::Ddpg, dir, 5, 1);
  o.config_files = {write_config(dir, "h.yaml", kSmall)};
  o.crash_after = 1;  // killed after episode 0, before the first checkpoint (at 2)
  run_training(*env, o);
  ASSERT_FALSE(std::filesystem::exists(checkpoint_path(dir.str())));
  o.crash_after = -1;
  o.seed = 9;
  expect_contains(train_error(*env, o), "already holds a run; pass --resume");
  o.resume = true;
  expect_contains(train_error(*env, o), "field 'seed' is 1 in the run, but 9 from this command");
}

TEST(TrainCheckpoint, AFlippedByteIsAChecksumMismatch) {
  const auto env = make_env("pendulum");
  TempDir dir("flip");
  auto o = finished_run(*env, dir);
  o.episodes = 3;
  const std::string ck = checkpoint_path(dir.str());
  std::string bytes = read_file(ck);
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x10);
  write_file_atomic(ck, bytes);
  const std::string msg = train_error(*env, o);
  expect_contains(msg, "checkpoint '" + ck + "'");
  expect_contains(msg, "checksum mismatch");
}

TEST(TrainCheckpoint, AResealedDamagedPayloadIsUnreadableNotACrash) {
  // Whoever recomputes the checksum still meets libtorch's parser and the size checks.
  const auto env = make_env("pendulum");
  TempDir dir("reseal");
  auto o = finished_run(*env, dir);
  o.episodes = 3;
  const std::string ck = checkpoint_path(dir.str());
  const std::string payload = read_checkpoint_file(ck);
  write_checkpoint_file(ck, payload.substr(0, payload.size() - 100));
  expect_contains(train_error(*env, o), "checkpoint '" + ck + "'");
}

TEST(TrainCheckpoint, AnUnsealedFileIsRefused) {
  const auto env = make_env("pendulum");
  TempDir dir("unsealed");
  auto o = finished_run(*env, dir);
  o.episodes = 3;
  const std::string ck = checkpoint_path(dir.str());
  write_file_atomic(ck, read_checkpoint_file(ck));  // the bare torch archive, no header
  expect_contains(train_error(*env, o), "not a plcbc checkpoint");
}

TEST(TrainLock, ALockedRunDirectoryIsRefused) {
  const auto env = make_env("pendulum");
  TempDir dir("locked");
  auto o = options(Algo::Mpc, dir, 1, 1);
  const DirLock other(dir.str(), "train");  // as another process would hold it
  expect_contains(train_error(*env, o), "is in use by another plcbc train (pid ");
  EXPECT_FALSE(std::filesystem::exists(dir.file("config.yaml")));  // nothing was written
}

}  // namespace
}  // namespace plcbc::rl
