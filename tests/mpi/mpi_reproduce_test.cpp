// `mpirun --oversubscribe -np K plcbc reproduce` (built with PLCBC_WITH_MPI) against the process
// pool (`plcbc reproduce --jobs 2`) on one tiny study: the same run directories and REPORT.md,
// a failed run named whichever rank ran it, SIGINT stopping the children of every rank, a
// rerun skipping the DONE runs, and --jobs refused under mpirun.
#ifdef PLCBC_WITH_TORCH
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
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

// The text of /proc/PID/NAME ("" if it cannot be read).
std::string proc(pid_t pid, const char* name) {
  return read(fs::path("/proc") / std::to_string(pid) / name);
}

// A process whose command line holds `word` and whose environment holds `var`, else 0.
pid_t find_process(const std::string& word, const std::string& var) {
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(name));
    std::string env = proc(pid, "environ");
    std::replace(env.begin(), env.end(), '\0', '\n');
    if (proc(pid, "cmdline").find(word) != std::string::npos &&
        ("\n" + env).find("\n" + var + "\n") != std::string::npos)
      return pid;
  }
  return 0;
}

// A child of `parent`, else 0 (the parent pid is the 4th field of /proc/PID/stat).
pid_t child_of(pid_t parent) {
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string stat = proc(static_cast<pid_t>(std::stol(name)), "stat");
    const auto paren = stat.rfind(')');
    if (paren == std::string::npos) continue;
    std::istringstream fields(stat.substr(paren + 1));
    std::string state;
    long ppid = 0;
    if (fields >> state >> ppid && ppid == parent) return static_cast<pid_t>(std::stol(name));
  }
  return 0;
}

// The tiny study on 2 ranks, started in the background and interrupted once a run is DONE:
// nothing of it may be left running or half-written, and the same command must then finish it.
class InterruptedStudy : public ::testing::Test {
 protected:
  void SetUp() override { start(kStudy); }
  void start(const std::string& study) {
    out_ = d_.at("study");
    log_ = d_.at("interrupted.log");
    mpirun_ = ::fork();
    if (mpirun_ == 0) {
      ::setpgid(0, 0);  // its own group: a signal to it reaches mpirun alone
      const std::string cmd = "exec " + mpirun(2) + PLCBC_BINARY + study + " --out " + out_ +
                              " > " + log_ + " 2>&1";
      ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
      std::_Exit(127);
    }
  }
  int done() const {
    int n = 0;
    if (fs::exists(runs()))
      for (const auto& e : fs::directory_iterator(runs())) n += fs::exists(e.path() / "DONE");
    return n;
  }
  fs::path runs() const { return fs::path(out_) / "runs"; }
  // Waits (up to 90 s) until a run is DONE and `ready` holds.
  template <class Ready>
  bool wait_for(Ready ready) const {
    const auto t0 = std::chrono::steady_clock::now();
    while (!(done() >= 1 && ready())) {
      if (std::chrono::steady_clock::now() - t0 > std::chrono::seconds(90)) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return true;
  }
  // mpirun's exit status once it has ended.
  int mpirun_status() const {
    int st = 0;
    ::waitpid(mpirun_, &st, 0);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  }
  std::string log() const { return read(log_); }
  // Nothing runs, REPORT.md (written once every run has ended) is not there; the DONE runs are
  // kept for the rerun to check.
  void expect_nothing_left_running_or_half_written() {
    EXPECT_EQ(runs_locked(runs()), 0) << "a train process outlived the job";
    EXPECT_FALSE(fs::exists(fs::path(out_) / "REPORT.md"));
    done_before_ = done();
    for (const auto& [run, progress] : runs_of(out_))
      if (progress != "(no DONE)") finished_before_[run] = progress;
  }
  // The same command finishes the study: the runs DONE before are skipped, untouched.
  void expect_the_rerun_finishes_it() {
    const CliRun again = reproduce(mpirun(2), out_);
    ASSERT_EQ(again.status, 0) << again.out;
    EXPECT_NE(again.out.find(std::to_string(kStudyRuns - done_before_) + " runs finished, " +
                             std::to_string(done_before_) + " already done, 0 failed"),
              std::string::npos)
        << again.out;
    const auto after = runs_of(out_);
    EXPECT_EQ(after.size(), static_cast<std::size_t>(kStudyRuns));
    for (const auto& [run, progress] : after) {
      EXPECT_NE(progress, "(no DONE)") << run;
      if (finished_before_.count(run)) EXPECT_EQ(progress, finished_before_[run]) << run;
    }
    EXPECT_TRUE(fs::exists(fs::path(out_) / "REPORT.md"));
  }

  Scratch d_;
  std::string out_, log_;
  pid_t mpirun_ = 0;
  int done_before_ = 0;
  std::map<std::string, std::string> finished_before_;
};

TEST_F(InterruptedStudy, SigintStopsEveryRanksTrainProcessAndTheRerunSkipsTheDoneRuns) {
  ASSERT_TRUE(wait_for([&] { return runs_locked(runs()) >= 1; })) << log();
  ::kill(mpirun_, SIGINT);
  EXPECT_NE(mpirun_status(), 0) << log();
  // mpirun passes SIGINT on to the ranks as SIGTERM (its manual); rank 0 says so, once.
  const std::string said = "reproduce: stopped by SIGTERM";
  EXPECT_NE(log().find(said), std::string::npos) << log();
  EXPECT_EQ(log().find(said), log().rfind(said)) << log();
  expect_nothing_left_running_or_half_written();
  expect_the_rerun_finishes_it();
}

TEST_F(InterruptedStudy, SigtermToOneRankStopsEveryRankAndNamesIt) {
  pid_t rank1 = 0;
  ASSERT_TRUE(wait_for([&] {
    if (rank1 == 0) rank1 = find_process(out_, "OMPI_COMM_WORLD_RANK=1");
    return rank1 != 0 && runs_locked(runs()) >= 1;
  })) << log();
  ::kill(rank1, SIGTERM);
  EXPECT_EQ(mpirun_status(), 128 + SIGTERM) << log();  // rank 0's status, the ranks' largest
  const std::string said = "reproduce: stopped by SIGTERM on rank 1";
  EXPECT_NE(log().find(said), std::string::npos) << log();
  EXPECT_EQ(log().find(said), log().rfind(said)) << log();
  expect_nothing_left_running_or_half_written();
  expect_the_rerun_finishes_it();
}

// Runs of 2,000 episodes (minutes each): a train process that outlived its rank would still
// run when it is looked for.
class KilledRank : public InterruptedStudy {
 protected:
  void SetUp() override { start(" reproduce pendulum --seeds 1 --episodes 2000"); }
};

TEST_F(KilledRank, IsNamedByMpirunAndItsTrainProcessEndsWithIt) {
  // Rank 1 once its train process trains (holds its run's lock).
  pid_t rank1 = 0, train = 0;
  const auto t0 = std::chrono::steady_clock::now();
  while (train == 0 || runs_locked(runs()) < 2) {
    ASSERT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(90)) << log();
    if (rank1 == 0) rank1 = find_process(out_, "OMPI_COMM_WORLD_RANK=1");
    if (rank1 != 0 && train == 0) train = child_of(rank1);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(rank1, SIGKILL);
  EXPECT_NE(mpirun_status(), 0) << log();
  EXPECT_NE(log().find("process rank 1"), std::string::npos) << log();
  EXPECT_NE(log().find("exited on signal 9"), std::string::npos) << log();
  bool ended = false;
  for (int i = 0; i < 200 && !ended; ++i) {
    ended = !test::running(train);
    if (!ended) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(ended) << "rank 1's train process " << train << " outlived it";
  EXPECT_EQ(runs_locked(runs()), 0) << "a train process outlived the job";
  EXPECT_FALSE(fs::exists(fs::path(out_) / "REPORT.md"));
  EXPECT_EQ(done(), 0);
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
