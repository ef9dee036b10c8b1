// `mpirun --oversubscribe -np K plcbc reproduce` (built with PLCBC_WITH_MPI) against the process
// pool (`plcbc reproduce --jobs 2`) on one tiny study: the same run directories and REPORT.md,
// a failed run named whichever rank ran it, SIGINT stopping the children of every rank, a
// rerun skipping the DONE runs, and --jobs refused under mpirun.
#ifdef PLCBC_WITH_TORCH
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <thread>

#include "../cli/cli_run.h"
#include "../cli/run_locks.h"
#include "mpirun.h"
#include "rl/progress.h"

namespace plcbc {
namespace {

namespace fs = std::filesystem;
using test::CliRun;
using test::mpirun;
using test::run_command;
using test::runs_locked;

// The pendulum study at one seed and 2 episodes: its six learners' runs, seconds in all.
const std::string kStudy = " reproduce pendulum --seeds 1 --episodes 2";
constexpr int kStudyRuns = 6;

struct Scratch {
  fs::path path;
  Scratch() {
    std::random_device rd;
    path = fs::temp_directory_path() / ("plcbc_mpi_reproduce_" + std::to_string(rd()));
    fs::create_directories(path);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string at(const std::string& name) const { return (path / name).string(); }
};

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

CliRun reproduce(const std::string& launcher, const std::string& out,
                 const std::string& extra = "") {
  return run_command(launcher + PLCBC_BINARY + kStudy + " --out " + out + extra + " 2>&1");
}

CliRun pool(const std::string& out) { return reproduce("", out, " --jobs 2"); }

// DIR/REPORT.md with DIR written as "DIR" and the tables' last column, the runs' wall time (the
// one figure that the seeds do not fix), left out.
std::string report_without_wall_time(const fs::path& dir) {
  std::istringstream in(read(dir / "REPORT.md"));
  std::string out;
  for (std::string line; std::getline(in, line);) {
    for (auto at = line.find(dir.string()); at != std::string::npos; at = line.find(dir.string()))
      line.replace(at, dir.string().size(), "DIR");
    if (line.rfind("|", 0) == 0) line.erase(line.rfind('|', line.size() - 2) + 1);
    out += line + "\n";
  }
  return out;
}

// Each run directory's progress.csv, wall-clock column zeroed, by run; "(no DONE)" if the run
// did not finish.
std::map<std::string, std::string> runs_of(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir / "runs")) {
    std::string& progress = out[e.path().filename().string()];
    if (!fs::exists(e.path() / "DONE")) {
      progress = "(no DONE)";
      continue;
    }
    auto rows = rl::read_progress_csv((e.path() / "progress.csv").string());
    for (auto& r : rows) r.seconds = 0.0;
    progress = rl::progress_csv(rows);
  }
  return out;
}

class MpiReproduce : public ::testing::TestWithParam<int> {};

TEST_P(MpiReproduce, TheRanksGiveThePoolsRunDirectoriesAndReport) {
  const int ranks = GetParam();
  Scratch d;
  const CliRun reference = pool(d.at("pool"));
  ASSERT_EQ(reference.status, 0) << reference.out;
  const CliRun r = reproduce(mpirun(ranks), d.at("mpi"));
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find(std::to_string(kStudyRuns) + " runs, " + std::to_string(ranks) +
                       " at a time (one on each rank)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find(std::to_string(kStudyRuns) + " runs finished, 0 already done, 0 failed"),
            std::string::npos)
      << r.out;
  // Printed once, by rank 0.
  const std::string said = "report: " + d.at("mpi") + "/REPORT.md";
  EXPECT_EQ(r.out.find(said), r.out.rfind(said)) << r.out;
  const auto expected = runs_of(d.path / "pool"), got = runs_of(d.path / "mpi");
  EXPECT_EQ(expected.size(), static_cast<std::size_t>(kStudyRuns));
  EXPECT_EQ(got, expected);
  EXPECT_EQ(report_without_wall_time(d.path / "mpi"), report_without_wall_time(d.path / "pool"));
}

INSTANTIATE_TEST_SUITE_P(Ranks, MpiReproduce, ::testing::Values(2, 3));

TEST(MpiReproduceFaults, AFailedRunIsNamedWhicheverRankRanIt) {
  Scratch d;
  // A run directory that train --resume refuses (a run.yaml without its config): the first
  // run, which rank 0 starts itself, and the second, which it hands to rank 1.
  for (const char* run : {"pendulum__ddpg__s0", "pendulum__td3__s0"}) {
    fs::create_directories(d.path / "runs" / run);
    std::ofstream(d.path / "runs" / run / "run.yaml") << "env: [\n";
  }
  const CliRun r = reproduce(mpirun(2), d.path.string());
  EXPECT_EQ(r.status, 1) << r.out;
  for (const char* run : {"pendulum__ddpg__s0", "pendulum__td3__s0"}) {
    EXPECT_NE(r.out.find(std::string("failed run: ") + run), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(d.path / "runs" / run / "DONE")) << run;
  }
  EXPECT_NE(r.out.find(std::to_string(kStudyRuns - 2) + " runs finished, 0 already done, 2 failed"),
            std::string::npos)
      << r.out;
  EXPECT_TRUE(fs::exists(d.path / "runs" / "pendulum__mpc__s0" / "DONE"));
}

TEST(MpiReproduceFaults, SigintStopsEveryRanksChildrenAndTheRerunSkipsTheDoneRuns) {
  Scratch d;
  const std::string out = d.at("study"), log = d.at("interrupted.log");
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);  // its own group: the signal below reaches mpirun alone
    const std::string cmd = "exec " + mpirun(2) + PLCBC_BINARY + kStudy + " --out " + out +
                            " > " + log + " 2>&1";
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  // Interrupted once a run is DONE and another one runs.
  const fs::path runs = fs::path(out) / "runs";
  auto done = [&] {
    int n = 0;
    if (fs::exists(runs))
      for (const auto& e : fs::directory_iterator(runs)) n += fs::exists(e.path() / "DONE");
    return n;
  };
  const auto t0 = std::chrono::steady_clock::now();
  while ((done() < 1 || runs_locked(runs) < 1) &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(90))
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_GE(done(), 1) << read(log);
  ::kill(pid, SIGINT);
  int st = 0;
  ::waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_NE(WEXITSTATUS(st), 0) << read(log);
  EXPECT_EQ(runs_locked(runs), 0) << "a train child outlived its rank";
  // mpirun passes SIGINT on to the ranks as SIGTERM (its manual); rank 0 says so, once.
  const std::string said = "reproduce: stopped by SIGTERM";
  EXPECT_NE(read(log).find(said), std::string::npos) << read(log);
  EXPECT_EQ(read(log).find(said), read(log).rfind(said)) << read(log);
  EXPECT_FALSE(fs::exists(fs::path(out) / "REPORT.md"));  // written once every run has ended
  const int done_before = done();
  std::map<std::string, std::string> finished_before;
  for (const auto& [run, progress] : runs_of(out))
    if (progress != "(no DONE)") finished_before[run] = progress;

  const CliRun again = reproduce(mpirun(2), out);
  ASSERT_EQ(again.status, 0) << again.out;
  EXPECT_NE(again.out.find(std::to_string(kStudyRuns - done_before) + " runs finished, " +
                           std::to_string(done_before) + " already done, 0 failed"),
            std::string::npos)
      << again.out;
  const auto after = runs_of(out);
  EXPECT_EQ(after.size(), static_cast<std::size_t>(kStudyRuns));
  for (const auto& [run, progress] : after) {
    EXPECT_NE(progress, "(no DONE)") << run;
    if (finished_before.count(run)) EXPECT_EQ(progress, finished_before[run]) << run;
  }
  EXPECT_TRUE(fs::exists(fs::path(out) / "REPORT.md"));
}

TEST(MpiReproduceFaults, JobsAboveOneIsRefusedUnderMpirunSaidOnce) {
  Scratch d;
  const CliRun r = reproduce(mpirun(2), d.at("study"), " --jobs 2");
  EXPECT_EQ(r.status, 2) << r.out;
  const std::string said = "--jobs 2: under mpirun every rank runs one run at a time";
  ASSERT_NE(r.out.find(said), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find(said), r.out.rfind(said)) << r.out;
  EXPECT_FALSE(fs::exists(d.path / "study" / "runs"));
}

}  // namespace
}  // namespace plcbc
#endif
