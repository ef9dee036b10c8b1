// The run queue with a stand-in for the plcbc binary (a shell script), so the queue's own rules
// are tested in milliseconds: --resume on every run, DONE runs skipped, and SIGINT / SIGTERM
// stopping the running children instead of leaving them behind.
#include "experiments/run_queue.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <map>
#include <random>
#include <sstream>
#include <thread>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "experiments/report.h"
#include "rl/progress.h"

namespace plcbc::exp {
namespace {

namespace fs = std::filesystem;

struct Scratch {
  fs::path path;
  Scratch() {
    std::random_device rd;
    path = fs::temp_directory_path() / ("plcbc_queue_" + std::to_string(rd()));
    fs::create_directories(path);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

/// A fake `plcbc`: appends its arguments and pid to ARGS_FILE, then runs `body`.
std::string fake_binary(const fs::path& dir, const std::string& body) {
  const std::string p = (dir / "fake_plcbc.sh").string();
  write_file_atomic(p,
                    "#!/bin/sh\necho \"$$ $*\" >> " + (dir / "args").string() + "\n" + body + "\n");
  ::chmod(p.c_str(), 0755);
  return p;
}

std::vector<RunSpec> three_runs() {
  return {{"pendulum", "ddpg", 0.0, 0, 2, ""},
          {"pendulum", "mpc", 0.0, 0, 2, ""},
          {"pendulum", "plcbc", 0.0, 1, 2, "/x/law.json"}};
}

std::vector<std::string> lines(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(RunQueue, EveryRunGetsResumeAndDoneRunsAreSkipped) {
  Scratch d;
  const auto runs = three_runs();
  const fs::path runs_dir = d.path / "runs";
  fs::create_directories(runs_dir / runs[1].dir_name());
  write_file_atomic((runs_dir / runs[1].dir_name() / "DONE").string(), "ok\n");
  const QueueResult q = run_all(runs, runs_dir.string(), fake_binary(d.path, "exit 0"), 2);
  EXPECT_EQ(q.finished, 2);
  EXPECT_EQ(q.skipped, 1);
  EXPECT_TRUE(q.failed.empty());
  EXPECT_EQ(q.stopped_by_signal, 0);
  const auto args = lines(d.path / "args");
  ASSERT_EQ(args.size(), 2u);
  for (const auto& a : args) EXPECT_NE(a.find(" --resume"), std::string::npos) << a;
  EXPECT_TRUE(fs::exists(runs_dir / runs[0].dir_name() / "DONE"));
  EXPECT_TRUE(fs::exists(runs_dir / runs[2].dir_name() / "DONE"));
}

TEST(RunQueue, ARunStartsWithoutTheLaunchersVariables) {
  // As on a rank of `mpirun plcbc reproduce`: a train child holding OMPI_COMM_WORLD_SIZE or
  // PMIX_RANK would take itself for a rank (and refuse to train); the user's variables stay.
  Scratch d;
  ::setenv("OMPI_COMM_WORLD_SIZE", "2", 1);
  ::setenv("PMIX_RANK", "1", 1);
  ::setenv("PLCBC_QUEUE_TEST_KEPT", "yes", 1);
  const std::vector<RunSpec> one = {three_runs()[0]};
  const QueueResult q = run_all(one, (d.path / "runs").string(),
                                fake_binary(d.path, "env > " + (d.path / "env").string()), 1);
  ::unsetenv("OMPI_COMM_WORLD_SIZE");
  ::unsetenv("PMIX_RANK");
  ::unsetenv("PLCBC_QUEUE_TEST_KEPT");
  ASSERT_EQ(q.finished, 1);
  const auto env = lines(d.path / "env");
  EXPECT_NE(std::find(env.begin(), env.end(), "PLCBC_QUEUE_TEST_KEPT=yes"), env.end());
  for (const auto& v : env) {
    EXPECT_NE(v.rfind("OMPI_", 0), 0u) << v;
    EXPECT_NE(v.rfind("PMIX_", 0), 0u) << v;
  }
}

TEST(RunQueue, AQueueKilledWithSigkillTakesItsChildrenWithIt) {
  // SIGKILL leaves the queue no time to stop its children: they end with it by themselves
  // (their parent-death signal), rather than running on while holding their runs.
  Scratch d;
  const std::string binary = fake_binary(d.path, "exec sleep 60");
  const pid_t queue = ::fork();
  if (queue == 0) {
    run_all(three_runs(), (d.path / "runs").string(), binary, 2);
    std::_Exit(0);
  }
  for (int i = 0; i < 500 && lines(d.path / "args").size() < 2; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const auto args = lines(d.path / "args");
  ASSERT_EQ(args.size(), 2u);
  ::kill(queue, SIGKILL);
  ::waitpid(queue, nullptr, 0);
  for (const auto& a : args) {
    const pid_t child = static_cast<pid_t>(std::stol(a.substr(0, a.find(' '))));
    bool ended = false;  // ended and reaped, or a zombie waiting to be
    for (int i = 0; i < 200 && !ended; ++i) {
      std::ifstream stat("/proc/" + std::to_string(child) + "/stat");
      std::string line;
      ended = !std::getline(stat, line) || line[line.rfind(')') + 2] == 'Z';
      if (!ended) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    EXPECT_TRUE(ended) << "child " << child << " outlived the killed queue";
  }
}

class RunQueueStop : public ::testing::TestWithParam<int> {};

TEST_P(RunQueueStop, ASignalStopsTheRunningChildrenAndStartsNoMore) {
  Scratch d;
  const auto runs = three_runs();
  const int sig = GetParam();
  // Children that would run for a minute; the signal arrives once both have started.
  const std::string binary = fake_binary(d.path, "exec sleep 60");
  struct sigaction before {};
  ::sigaction(sig, nullptr, &before);
  std::thread sender([&] {
    for (int i = 0; i < 500 && lines(d.path / "args").size() < 2; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ::kill(::getpid(), sig);
  });
  const auto t0 = std::chrono::steady_clock::now();
  const QueueResult q = run_all(runs, (d.path / "runs").string(), binary, 2);
  sender.join();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 30.0);
  EXPECT_EQ(q.stopped_by_signal, sig);
  EXPECT_EQ(q.stopped.size(), 2u);
  EXPECT_EQ(q.finished, 0);
  const auto args = lines(d.path / "args");
  ASSERT_EQ(args.size(), 2u);  // the third run never started
  for (const auto& a : args) {
    const pid_t child = static_cast<pid_t>(std::stol(a.substr(0, a.find(' '))));
    EXPECT_NE(::kill(child, 0), 0) << "child " << child << " still runs";
  }
  for (const auto& r : runs) EXPECT_FALSE(fs::exists(d.path / "runs" / r.dir_name() / "DONE"));
  // The previous handler is back once the queue is done.
  struct sigaction now {};
  ::sigaction(sig, nullptr, &now);
  EXPECT_EQ(now.sa_handler, before.sa_handler);
}

INSTANTIATE_TEST_SUITE_P(Signals, RunQueueStop, ::testing::Values(SIGINT, SIGTERM));

/// DIR/progress.csv of `run` with `n` episodes (returns -1 each, an evaluation before episode 0).
void write_rows(const fs::path& runs_dir, const RunSpec& run, int n, bool done) {
  std::vector<rl::ProgressRow> rows(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    rows[static_cast<std::size_t>(i)].episode = i;
    rows[static_cast<std::size_t>(i)].ret = -1.0;
    rows[static_cast<std::size_t>(i)].steps = 10;
  }
  if (n > 0) rows[0].eval_return = -1.0;
  fs::create_directories(runs_dir / run.dir_name());
  write_file_atomic((runs_dir / run.dir_name() / "progress.csv").string(), rl::progress_csv(rows));
  if (done) write_file_atomic((runs_dir / run.dir_name() / "DONE").string(), "ok\n");
}

TEST(RunBudget, ARunExtendedBeyondTheStudysBudgetIsRefusedNamingItAndBothCounts) {
  // three_runs(): budget M = 2. Run 0 was extended by `train --resume --episodes 5`.
  Scratch d;
  const auto runs = three_runs();
  const fs::path runs_dir = d.path / "runs";
  write_rows(runs_dir, runs[0], 5, true);
  write_rows(runs_dir, runs[1], 2, true);
  try {
    reconcile_budgets(runs, runs_dir.string());
    FAIL() << "a run of 5 episodes in a study of 2 was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(runs[0].dir_name() + "/progress.csv: 5 episodes, the study's budget is 2"),
              std::string::npos)
        << what;
    EXPECT_EQ(what.find(runs[1].dir_name()), std::string::npos) << what;
  }
  EXPECT_TRUE(fs::exists(runs_dir / runs[0].dir_name() / "DONE"));  // nothing changed
  EXPECT_TRUE(fs::exists(runs_dir / runs[1].dir_name() / "DONE"));
}

TEST(RunBudget, ADoneRunWithFewerEpisodesIsResumedToTheBudget) {
  // Run 1 is DONE after 1 episode (a study run with --episodes 1); the study's M is 2.
  Scratch d;
  const auto runs = three_runs();
  const fs::path runs_dir = d.path / "runs";
  write_rows(runs_dir, runs[0], 2, true);
  write_rows(runs_dir, runs[1], 1, true);
  const auto resumed = reconcile_budgets(runs, runs_dir.string());
  ASSERT_EQ(resumed, std::vector<std::string>{runs[1].dir_name()});
  EXPECT_TRUE(fs::exists(runs_dir / runs[0].dir_name() / "DONE"));
  EXPECT_FALSE(fs::exists(runs_dir / runs[1].dir_name() / "DONE"));
  const QueueResult q = run_all(runs, runs_dir.string(), fake_binary(d.path, "exit 0"), 1);
  EXPECT_EQ(q.skipped, 1);
  EXPECT_EQ(q.finished, 2);  // run 1 again (with --resume --episodes 2) and run 2
  const auto args = lines(d.path / "args");
  ASSERT_EQ(args.size(), 2u);
  EXPECT_NE(args[0].find("--episodes 2 --seed 0 --out " + (runs_dir / runs[1].dir_name()).string()),
            std::string::npos)
      << args[0];
}

TEST(RunBudget, TheSummaryHoldsOnlyRunsThatDidTheBudget) {
  // Pendulum study, one seed, M = 4: ddpg done with 4 episodes (in), td3 still running at 2 (no
  // DONE), mpc done with 3 (out); the report names the two left out with their counts.
  Scratch d;
  StudySpec spec = make_studies("pendulum", 1, 4)[0];
  const fs::path runs_dir = d.path / "runs";
  auto run = [&](const std::string& algo) {
    for (const auto& r : spec.runs)
      if (r.algo == algo && r.variant.empty()) return r;
    throw std::runtime_error("no run " + algo);
  };
  write_rows(runs_dir, run("ddpg"), 4, true);
  write_rows(runs_dir, run("td3"), 2, false);
  write_rows(runs_dir, run("mpc"), 3, true);
  const StudyResult res = analyse_study(spec, d.path.string(), runs_dir.string(), "/nonexistent");
  std::map<std::string, int> seeds;
  for (const auto& st : res.stats) seeds[st.series] = st.seeds;
  EXPECT_EQ(seeds["ddpg"], 1);
  EXPECT_EQ(seeds["td3"], 0);
  EXPECT_EQ(seeds["mpc"], 0);
  const std::vector<std::string> partial = {"pendulum__td3__s0 (2 of 4 episodes, not finished)",
                                            "pendulum__mpc__s0 (3 of 4 episodes)"};
  for (const auto& p : partial)
    EXPECT_NE(std::find(res.partial_runs.begin(), res.partial_runs.end(), p),
              res.partial_runs.end())
        << p;
  write_report({res}, d.path.string(), "plcbc reproduce pendulum --episodes 4");
  std::ifstream in(d.path / "REPORT.md");
  const std::string md((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(md.find("**Partial runs, not in the summary** (every series is summarised over runs "
                    "of 4 episodes only): `pendulum__td3__s0 (2 of 4 episodes, not finished)`"),
            std::string::npos)
      << md;
}

}  // namespace
}  // namespace plcbc::exp
