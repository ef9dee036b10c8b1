// Runs that must not be mixed, lost or trusted blindly, through the binary: one
// process per run directory, a tampered checkpoint is exit 2 naming the file, --resume checks
// what it resumes, reproduce stops its children on SIGINT and resumes when rerun.
#ifdef PLCBC_WITH_TORCH
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>

#include "cli_run.h"
#include "run_locks.h"
#include "common/errors.h"
#include "common/run_lock.h"

namespace plcbc {
namespace {

namespace fs = std::filesystem;
using test::CliRun;
using test::run_cli;
using test::runs_locked;

struct Scratch {
  fs::path path;
  explicit Scratch(const std::string& tag) {
    std::random_device rd;
    path = fs::temp_directory_path() / ("plcbc_cli_" + tag + "_" + std::to_string(rd()));
    fs::create_directories(path);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string str() const { return path.string(); }
};

void expect_failure(const CliRun& r, int status, const std::string& fragment) {
  EXPECT_EQ(r.status, status) << r.out;
  EXPECT_NE(r.out.find(fragment), std::string::npos) << r.out;
}

/// The run: `train --env pendulum --algo plcbc --episodes 3`, into `dir`.
CliRun train_plcbc(const std::string& dir, const std::string& extra = "") {
  return run_cli("train --env pendulum --algo plcbc --episodes 3 --quiet --out " + dir + " " +
                 extra);
}

TEST(TrainHardeningCli, ABadFlagOrValueExitsTwo) {
  Scratch d("flags");
  expect_failure(
      run_cli("train --env pendulum --algo plcbc --episodes 3 --out " + d.str() + " --bogus"), 2,
      "--bogus");
  expect_failure(run_cli("train --env pendulum --algo plcbc --episodes three --out " + d.str()), 2,
                 "--episodes");
  expect_failure(run_cli("verify-clone a.pt b.json --samples 0"), 2, "--samples");
  expect_failure(run_cli("reproduce pendulum --seeds x --out " + d.str()), 2, "--seeds");
}

TEST(TrainHardeningCli, ASecondProcessOnARunDirectoryIsRefusedNamingTheHolder) {
  Scratch d("lock");
  const DirLock held(d.str(), "train");  // this test process plays the first run
  const CliRun r = train_plcbc(d.str());
  expect_failure(r, 2, "in use by another plcbc train (pid " + std::to_string(::getpid()));
  EXPECT_FALSE(fs::exists(d.path / "progress.csv"));
}

TEST(TrainHardeningCli, ATamperedCheckpointIsExitTwoNamingTheFile) {
  Scratch d("tamper");
  ASSERT_EQ(train_plcbc(d.str()).status, 0);
  const std::string ck = (d.path / "checkpoint.pt").string();
  std::string bytes;
  {
    std::ifstream in(ck, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    bytes = ss.str();
  }
  bytes[bytes.size() - 200] = static_cast<char>(bytes[bytes.size() - 200] ^ 1);
  { std::ofstream(ck, std::ios::binary | std::ios::trunc) << bytes; }
  const CliRun r =
      run_cli("train --env pendulum --algo plcbc --episodes 4 --quiet --resume --out " + d.str());
  expect_failure(r, 2, ck);
  EXPECT_NE(r.out.find("checksum mismatch"), std::string::npos) << r.out;
}

TEST(TrainHardeningCli, ResumeChecksSeedAndEpisodes) {
  Scratch d("resume");
  ASSERT_EQ(train_plcbc(d.str(), "--seed 1").status, 0);
  expect_failure(train_plcbc(d.str(), "--seed 2 --resume"), 2, "field 'seed' is 1");
  expect_failure(
      run_cli("train --env pendulum --algo plcbc --episodes 2 --seed 1 --resume --out " + d.str()),
      2, "fewer than the 3 episodes");
  expect_failure(train_plcbc(d.str(), "--seed 1"), 2, "already holds a run");
  EXPECT_EQ(train_plcbc(d.str(), "--seed 1 --resume").status, 0);
}

TEST(TrainHardeningCli, ReproduceLocksItsDirectory) {
  Scratch d("repro_lock");
  const DirLock held(d.str(), "reproduce");
  expect_failure(run_cli("reproduce pendulum --seeds 1 --episodes 1 --out " + d.str()), 2,
                 "in use by another plcbc reproduce");
}

TEST(TrainHardeningCli, SigintStopsReproduceAndItsChildrenAndAStoppedRunResumes) {
  Scratch d("sigint");
  const std::string out = d.str();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);  // its own group: the signal below reaches reproduce alone
    const std::string log = out + "/reproduce.log";
    std::freopen(log.c_str(), "w", stdout);
    std::freopen(log.c_str(), "a", stderr);
    ::execl(PLCBC_BINARY, PLCBC_BINARY, "reproduce", "pendulum", "--seeds", "1", "--episodes", "40",
            "--jobs", "2", "--out", out.c_str(), static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  const fs::path runs = d.path / "runs";
  const auto t0 = std::chrono::steady_clock::now();
  // --jobs 2: the first two runs (ddpg, td3) start together; wait until both hold their locks.
  // 40 episodes keep them running for seconds after they lock, so they overlap under load.
  while (runs_locked(runs) < 2 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(90))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  if (runs_locked(runs) != 2) {
    std::ifstream log(out + "/reproduce.log");
    const std::string said((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    FAIL() << "the train children did not start; reproduce said:\n" << said;
  }
  ::kill(pid, SIGINT);
  int st = 0;
  ::waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 128 + SIGINT);
  EXPECT_EQ(runs_locked(runs), 0) << "a train child outlived reproduce";
  std::stringstream log;
  log << std::ifstream(out + "/reproduce.log").rdbuf();
  EXPECT_NE(log.str().find("stopped by SIGINT"), std::string::npos) << log.str();

  // A stopped run resumes: its lock file recorded the train command reproduce gave it (with
  // --resume); run again (one of the two stopped runs), it completes from where it stopped.
  std::string command;
  for (const auto& e : fs::directory_iterator(runs)) {
    std::ifstream in(DirLock::lock_file(e.path().string()));
    std::string line;
    if (std::getline(in, line) && line.find(" train ") != std::string::npos) command = line;
  }
  const auto at = command.find(" train ");
  ASSERT_NE(at, std::string::npos) << "no stopped run: " << command;
  const CliRun again = run_cli(command.substr(at + 1) + " --quiet");
  EXPECT_EQ(again.status, 0) << again.out;
}

}  // namespace
}  // namespace plcbc
#endif
