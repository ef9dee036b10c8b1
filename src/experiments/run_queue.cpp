#include "experiments/run_queue.h"

#include <sys/wait.h>

#include <cerrno>
#include <filesystem>
#include <iostream>
#include <map>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "experiments/run_process.h"
#include "rl/progress.h"

namespace plcbc::exp {
namespace fs = std::filesystem;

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
                    const std::string& plcbc_binary, int jobs, const RunEnded& on_ended,
                    RankRunners* ranks) {
  QueueResult res;
  std::vector<const RunSpec*> todo;
  for (const RunSpec& r : runs) {
    if (fs::exists(fs::path(runs_dir) / r.dir_name() / "DONE")) {
      ++res.skipped;
    } else {
      todo.push_back(&r);
    }
  }
  const std::size_t total = todo.size();
  // A run has ended, here or on a rank: DONE if train exited 0 (written here, once), and told.
  auto ended = [&](const std::string& name, bool ok) {
    const fs::path dir = fs::path(runs_dir) / name;
    if (ok) {
      write_file_atomic((dir / "DONE").string(), "ok\n");
      ++res.finished;
    } else {
      res.failed.push_back(name);
    }
    const std::size_t count = static_cast<std::size_t>(res.finished) + res.failed.size();
    if (on_ended)
      on_ended(name, ok, count, total);
    else
      std::cout << "[" << count << "/" << total << "] " << name
                << (ok ? " done" : " FAILED (see " + (dir / "train.log").string() + ")")
                << std::endl;
  };
  std::map<pid_t, const RunSpec*> running;  // this process's children
  std::size_t next = 0;
  const StopSignals signals;
  int signal_on_a_rank = 0;
  for (;;) {
    const int signal = StopSignals::received() != 0 ? StopSignals::received() : signal_on_a_rank;
    if (signal != 0 && res.stopped_by_signal == 0) {
      // Stop the children (their last checkpoints stay: a rerun resumes them), then the ranks.
      res.stopped_by_signal = signal;
      for (const auto& kv : running) {
        stop_run(kv.first);
        res.stopped.push_back(kv.second->dir_name());
      }
      running.clear();
      if (ranks) ranks->stop();
    }
    if (res.stopped_by_signal == 0) {
      while (next < total && static_cast<int>(running.size()) < std::max(1, jobs)) {
        const RunSpec* r = todo[next++];
        running[start_run(*r, (fs::path(runs_dir) / r->dir_name()).string(), plcbc_binary)] = r;
      }
      for (int rank = ranks ? ranks->idle() : -1; next < total && rank > 0; rank = ranks->idle())
        ranks->start(rank, *todo[next++], runs_dir);
    }
    if (ranks && next == total && running.empty() && !ranks->busy()) ranks->stop();
    if (running.empty() && (!ranks || ranks->all_stopped()) &&
        (next == total || res.stopped_by_signal != 0))
      break;
    bool heard = false;
    if (ranks) {
      if (const auto rep = ranks->poll()) {
        heard = true;
        if (!rep->stopped) {
          ended(rep->run, rep->ok);
        } else {
          if (!rep->run.empty()) res.stopped.push_back(rep->run);
          if (rep->signal != 0 && signal_on_a_rank == 0 && res.stopped_by_signal == 0) {
            signal_on_a_rank = rep->signal;
            res.signalled_rank = rep->rank;
          }
        }
      }
    }
    int status = 0;
    // Polled so that a signal arriving just before the wait is not missed.
    const pid_t pid = running.empty() ? 0 : ::waitpid(-1, &status, WNOHANG);
    if (pid > 0) {
      heard = true;
      const auto it = running.find(pid);
      if (it == running.end()) continue;
      const std::string name = it->second->dir_name();
      running.erase(it);
      ended(name, exited_cleanly(status));
    } else if (pid < 0 && errno != EINTR) {
      break;
    }
    if (!heard) poll_pause();
  }
  return res;
}

}  // namespace plcbc::exp
