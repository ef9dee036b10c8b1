#pragma once
#include <sys/types.h>

#include <string>

#include "experiments/study.h"

namespace plcbc::exp {

/// Starts `plcbc_binary train ... --resume` for run `r` in `run_dir` (created if needed), its
/// stdout and stderr appended to run_dir/train.log, and returns its pid. The child runs as a
/// plain serial process: the launcher's variables (common/mpi_environment.h) are left out of its
/// environment, so a run started by a rank of an MPI job does not take itself for one. It gets
/// SIGTERM when the thread that started it ends (with the process, in any way). Throws InputError if the program cannot be
/// started.
pid_t start_run(const RunSpec& r, const std::string& run_dir, const std::string& plcbc_binary);

/// True if a child's wait status is a clean exit (status 0).
bool exited_cleanly(int wait_status);

/// Sends SIGTERM to `pid` and waits for it (its last checkpoint stays: a rerun resumes it).
void stop_run(pid_t pid);

/// The queues' step while nothing happens: children, signals and messages are looked at every
/// 50 ms (a run lasts seconds to minutes; the wait costs no CPU).
void poll_pause();

/// SIGINT and SIGTERM are noted (stop_signal()) while an object of this class lives; the
/// previous handlers come back afterwards. A queue polls the note to stop its children instead
/// of leaving them running.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  /// The SIGINT or SIGTERM received since construction, else 0.
  static int received();
};

}  // namespace plcbc::exp
