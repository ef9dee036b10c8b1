#pragma once
#include <cstdlib>
#include <string>

namespace plcbc::test {

/// The start of a command line that runs the rest on `ranks` ranks of this 2-core machine.
inline std::string mpirun(int ranks) {
  // CI runs as root, which OpenMPI refuses unless told (the user's own setting wins).
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 0);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 0);
  return std::string(PLCBC_MPIEXEC) + " --oversubscribe -np " + std::to_string(ranks) + " ";
}

}  // namespace plcbc::test
