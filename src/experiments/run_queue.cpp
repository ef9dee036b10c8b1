#include "experiments/run_queue.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <thread>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "rl/progress.h"

extern char** environ;

namespace plcbc::exp {
namespace fs = std::filesystem;
namespace {

volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void note_stop_signal(int sig) { g_stop_signal = sig; }

/// SIGINT and SIGTERM set g_stop_signal while the queue runs (the previous handlers come back
/// afterwards), so the queue can stop its children instead of leaving them running.
class StopSignals {
 public:
  StopSignals() {
    g_stop_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = note_stop_signal;
    sigemptyset(&sa.sa_mask);
    ::sigaction(SIGINT, &sa, &old_int_);
    ::sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    ::sigaction(SIGINT, &old_int_, nullptr);
    ::sigaction(SIGTERM, &old_term_, nullptr);
  }

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

pid_t spawn_run(const RunSpec& r, const fs::path& dir, const std::string& binary) {
  fs::create_directories(dir);
  std::vector<std::string> args = {binary,       "train",
                                   "--env",      r.env,
                                   "--algo",     r.algo,
                                   "--episodes", std::to_string(r.episodes),
                                   "--seed",     std::to_string(r.seed),
                                   "--out",      dir.string()};
  if (r.env == "quadcopter") {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", r.mass_error);
    args.insert(args.end(), {"--mass-error", buf});
  }
  if (!r.law_path.empty()) args.insert(args.end(), {"--law", r.law_path});
  if (!r.variant.empty()) args.insert(args.end(), {"--variant", r.variant});
  args.push_back("--resume");  // continues a started run (checked against its run.yaml), else fresh
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  const std::string log = (dir / "train.log").string();
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, binary.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw InputError("cannot start '" + binary + "' for run " + dir.string());
  return pid;
}

}  // namespace

std::size_t recorded_episodes(const std::string& run_dir) {
  const fs::path csv = fs::path(run_dir) / "progress.csv";
  return fs::exists(csv) ? rl::read_progress_csv(csv.string()).size() : 0;
}

std::vector<std::string> reconcile_budgets(const std::vector<RunSpec>& runs,
                                           const std::string& runs_dir) {
  std::string over;
  std::vector<std::string> short_done;
  for (const RunSpec& r : runs) {
    const fs::path dir = fs::path(runs_dir) / r.dir_name();
    const std::size_t have = recorded_episodes(dir.string());
    const std::size_t want = static_cast<std::size_t>(std::max(0, r.episodes));
    if (have > want) {
      over += "\n  " + (dir / "progress.csv").string() + ": " + std::to_string(have) +
              " episodes, the study's budget is " + std::to_string(want);
    } else if (have < want && fs::exists(dir / "DONE")) {
      short_done.push_back(r.dir_name());
    }
  }
  if (!over.empty())
    throw InputError("runs with more episodes than the study's budget (a summary would mix "
                     "budgets; move them out of " +
                     runs_dir + " or reproduce with their --episodes):" + over);
  for (const std::string& name : short_done) fs::remove(fs::path(runs_dir) / name / "DONE");
  return short_done;
}

std::string self_executable() { return fs::read_symlink("/proc/self/exe").string(); }

QueueResult run_all(const std::vector<RunSpec>& runs, const std::string& runs_dir,
                    const std::string& plcbc_binary, int jobs, const RunEnded& on_ended) {
  QueueResult res;
  std::vector<const RunSpec*> todo;
  for (const RunSpec& r : runs) {
    if (fs::exists(fs::path(runs_dir) / r.dir_name() / "DONE")) {
      ++res.skipped;
    } else {
      todo.push_back(&r);
    }
  }
  std::map<pid_t, const RunSpec*> running;
  std::size_t next = 0;
  const std::size_t total = todo.size();
  const StopSignals signals;
  while (next < total || !running.empty()) {
    if (g_stop_signal != 0) {
      // Stop the children (their last checkpoints stay: a rerun resumes them) and report.
      res.stopped_by_signal = g_stop_signal;
      for (const auto& kv : running) ::kill(kv.first, SIGTERM);
      for (const auto& kv : running) {
        int st = 0;
        while (::waitpid(kv.first, &st, 0) < 0 && errno == EINTR) {
        }
        res.stopped.push_back(kv.second->dir_name());
      }
      return res;
    }
    while (next < total && static_cast<int>(running.size()) < std::max(1, jobs)) {
      const RunSpec* r = todo[next++];
      running[spawn_run(*r, fs::path(runs_dir) / r->dir_name(), plcbc_binary)] = r;
    }
    int status = 0;
    // Polled so that a signal arriving just before the wait is not missed.
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid == 0 || (pid < 0 && errno == EINTR)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      continue;
    }
    if (pid < 0) break;
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const RunSpec* r = it->second;
    running.erase(it);
    const fs::path dir = fs::path(runs_dir) / r->dir_name();
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
      write_file_atomic((dir / "DONE").string(), "ok\n");
      ++res.finished;
    } else {
      res.failed.push_back(r->dir_name());
    }
    const bool ok = res.failed.empty() || res.failed.back() != r->dir_name();
    const std::size_t ended = static_cast<std::size_t>(res.finished) + res.failed.size();
    if (on_ended)
      on_ended(r->dir_name(), ok, ended, total);
    else
      std::cout << "[" << ended << "/" << total << "] " << r->dir_name()
                << (ok ? " done" : " FAILED (see " + (dir / "train.log").string() + ")")
                << std::endl;
  }
  return res;
}

}  // namespace plcbc::exp
