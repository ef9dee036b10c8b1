// The build without MPI: a process started by mpirun is refused (exit 2).
#include <cstdlib>
#include <iostream>

#include "apps/mpi_launch.h"
#include "common/mpi_environment.h"

namespace plcbc::cli {

MpiLaunch::MpiLaunch(int& /*argc*/, char**& /*argv*/) {
  if (!started_by_mpirun()) return;
  if (launcher_rank() == 0) {
    std::cerr << "error: this plcbc was built without MPI, so under mpirun every rank would run "
                 "the whole command alone; build with libopenmpi-dev installed (CMake option "
                 "PLCBC_WITH_MPI), or run plcbc without mpirun\n";
  }
  refused_ = 2;
}

MpiLaunch::~MpiLaunch() = default;

int MpiLaunch::finish(int status) { return status; }

const RankGroup* rank_group() { return nullptr; }

std::unique_ptr<exp::QueueLink> queue_link() { return nullptr; }

void abort_ranks(int status) { std::exit(status); }

}  // namespace plcbc::cli
