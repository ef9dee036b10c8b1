#pragma once
#include <cstdlib>
#include <cstring>
#include <functional>

namespace plcbc {

/// True if the environment says this process was started by mpirun or mpiexec: OpenMPI sets
/// OMPI_COMM_WORLD_SIZE, PMIx launchers (OpenMPI 4 and 5, Slurm's srun --mpi=pmix) PMIX_RANK,
/// MPICH's Hydra PMI_RANK. `getenv` is std::getenv, or a stand-in in the tests.
inline bool started_by_mpirun(const std::function<const char*(const char*)>& getenv =
                                  [](const char* name) { return std::getenv(name); }) {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"}) {
    if (getenv(name) != nullptr) return true;
  }
  return false;
}

/// This process's rank as the launcher set it (0 if it set none): which one of the ranks
/// prints a message that all of them would.
inline int launcher_rank(const std::function<const char*(const char*)>& getenv =
                             [](const char* name) { return std::getenv(name); }) {
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"}) {
    if (const char* v = getenv(name)) return std::atoi(v);
  }
  return 0;
}

/// True if `entry` ("NAME=value", as in environ) is one of the variables a launcher sets for
/// its ranks: OMPI_*, PMIX_*, PMI_* (every name started_by_mpirun looks for is among them). A
/// process that a rank starts without them runs as a plain serial process.
inline bool is_launcher_variable(const char* entry) {
  for (const char* prefix : {"OMPI_", "PMIX_", "PMI_"}) {
    if (std::strncmp(entry, prefix, std::strlen(prefix)) == 0) return true;
  }
  return false;
}

}  // namespace plcbc
