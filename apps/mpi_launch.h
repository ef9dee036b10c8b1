#pragma once
#include <memory>

#include "experiments/rank_queue.h"
#include "mpqp/rank_group.h"

namespace plcbc::cli {

/// The MPI side of one plcbc process: apps/mpi_launch_mpi.cpp in a build with MPI
/// (PLCBC_WITH_MPI), apps/mpi_launch_serial.cpp without. A process not started by mpirun
/// (common/mpi_environment.h) is left alone by both. Started by mpirun, `plcbc solve` and
/// `plcbc reproduce` run on the ranks in the MPI build; any other command, or any command in
/// the build without MPI, is refused with a message and exit status 2 (every rank would run the
/// whole command alone).
/// On the ranks other than 0, std::cout and std::cerr are silent (they would repeat rank 0's
/// messages); a failure of their own is printed to stderr directly, with the rank.
class MpiLaunch {
 public:
  MpiLaunch(int& argc, char**& argv);
  ~MpiLaunch();
  MpiLaunch(const MpiLaunch&) = delete;
  MpiLaunch& operator=(const MpiLaunch&) = delete;

  /// Non-zero: refused, the exit status to end with now (the reason has been printed).
  int refused() const { return refused_; }
  /// The exit status of the whole run, the largest of the ranks' (each rank ends with it).
  int finish(int status);

 private:
  int refused_ = 0;
  bool initialised_ = false;
};

/// The ranks of this run; null when the process was not started by mpirun (or the build has
/// no MPI).
const RankGroup* rank_group();

/// The ranks of this run as the messages of a shared run queue (`plcbc reproduce`); null when
/// the process was not started by mpirun (or the build has no MPI).
std::unique_ptr<exp::QueueLink> queue_link();

/// Ends every rank now with `status` (a failure on one rank in the middle of the solve, where
/// the others wait for it). Without ranks: std::exit.
[[noreturn]] void abort_ranks(int status);

}  // namespace plcbc::cli
