#pragma once
#include <functional>
#include <string>
#include <vector>

#include "experiments/rank_queue.h"
#include "experiments/study.h"

namespace plcbc::exp {

/// Runs `plcbc train` for every run not yet finished, `jobs` at a time, each as its own
/// process (run_process.h; one torch thread each: parallelism is across runs, as the guide
/// recommends).
/// A run directory holds progress.csv, the run's checkpoints, train.log and, once the run
/// exits cleanly, DONE. Every run is started with `--resume` (a started run continues, a new
/// one starts fresh) and a DONE run is skipped, so an interrupted `reproduce` resumes where it
/// stopped. Returns the runs that failed.
/// SIGINT or SIGTERM while the queue runs: every running child gets SIGTERM and is waited for,
/// no further run starts, and the result names the signal and the stopped runs.
struct QueueResult {
  int finished = 0, skipped = 0;
  std::vector<std::string> failed;   // run directory names
  int stopped_by_signal = 0;         // SIGINT / SIGTERM that stopped the queue, else 0
  int signalled_rank = 0;            // the rank that received it (0: this process)
  std::vector<std::string> stopped;  // runs that were running then
};

/// Told of each run that ends: its directory name, whether it succeeded, and how many of the
/// `total` runs started here have ended.
using RunEnded = std::function<void(const std::string& dir_name, bool ok, std::size_t ended,
                                    std::size_t total)>;

/// Runs every run of `runs` not yet DONE, `jobs` at a time. After each run ends, `on_ended`
/// hears of it; without one, a line "[ended/total] NAME done" (or FAILED) goes to stdout.
/// With `ranks` (rank 0 of an MPI job), each of the other ranks runs one run more at a time,
/// the next one handed to whichever is free first; their runs end here as this process's do
/// (DONE written here). A SIGINT or SIGTERM on any rank stops the children of every rank. The
/// ranks are stopped before this returns.
QueueResult run_all(const std::vector<RunSpec>& runs, const std::string& runs_dir,
                    const std::string& plcbc_binary, int jobs, const RunEnded& on_ended = {},
                    RankRunners* ranks = nullptr);

/// Makes the run directories agree with the study's episode budget before the queue runs, so
/// that no summary mixes budgets. A run whose progress.csv holds more episodes than its
/// RunSpec's (extended by `plcbc train --resume --episodes N`) is refused: InputError naming
/// every such run and both counts, nothing changed. Its first M episodes are not what an
/// M-episode run would give (its last evaluation, wall time and final episode are of the
/// longer run, and DPPO's last iteration is cut by the budget), so they are not summarised in
/// its place. A DONE run with fewer episodes (a study run with a smaller --episodes) loses its
/// DONE, so run_all resumes it to the budget. Returns the names of those runs.
std::vector<std::string> reconcile_budgets(const std::vector<RunSpec>& runs,
                                           const std::string& runs_dir);

/// Episodes recorded in DIR/progress.csv of the run directory `run_dir` (0 without one).
std::size_t recorded_episodes(const std::string& run_dir);

/// Path of the running executable (/proc/self/exe).
std::string self_executable();

}  // namespace plcbc::exp
