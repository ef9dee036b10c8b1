// The run queue with a stand-in for the plcbc binary (a shell script), so the queue's own rules
// are tested in milliseconds: --resume on every run, DONE runs skipped, and SIGINT / SIGTERM
// stopping the running children instead of leaving them behind.
#include "experiments/run_queue.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "common/atomic_file.h"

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

}  // namespace
}  // namespace plcbc::exp
