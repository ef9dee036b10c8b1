// The start of plcbc in a build without MPI (apps/mpi_launch_serial.cpp), alone: exit 2 and a
// message under mpirun, 0 otherwise. Built only with PLCBC_WITH_MPI, where plcbc itself is the
// MPI side, so that the refusal is tested there too.
#include "apps/mpi_launch.h"

int main(int argc, char** argv) {
  plcbc::cli::MpiLaunch mpi(argc, argv);
  if (mpi.refused()) return mpi.refused();
  return mpi.finish(0);
}
