#pragma once
#include <string>
#include <vector>

#include "experiments/study.h"

namespace plcbc::exp {

/// Runs `plcbc train` for every run not yet finished, `jobs` at a time, each as its own
/// process (one torch thread each: parallelism is across runs, as the guide recommends).
/// A run directory holds progress.csv, the run's checkpoints, train.log and, once the run
/// exits cleanly, DONE. An interrupted run is continued with `--resume`; a DONE run is skipped,
/// so an interrupted `reproduce` resumes where it stopped. Returns the runs that failed.
struct QueueResult {
  int finished = 0, skipped = 0;
  std::vector<std::string> failed;  // run directory names
};

QueueResult run_all(const std::vector<RunSpec>& runs, const std::string& runs_dir,
                    const std::string& plcbc_binary, int jobs);

/// Path of the running executable (/proc/self/exe).
std::string self_executable();

}  // namespace plcbc::exp
