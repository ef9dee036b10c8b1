// plcbc: the explicit-MPC commands run here; the learning commands (kLearnCommands) run in
// plcbc-learn, the program beside this one, which this process becomes (execv).
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>

#include "apps/command.h"
#include "apps/mpi_launch.h"

namespace {

bool is_learn_command(const char* name) {
  for (const plcbc::cli::LearnCommand& c : plcbc::cli::kLearnCommands)
    if (std::strcmp(name, c.name) == 0) return true;
  return false;
}

// Never returns on success; on failure says why and returns the exit status.
int become_learn_program(char** argv) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path learn = self.parent_path() / "plcbc-learn";
  if (ec || !std::filesystem::exists(learn)) {
    std::cerr << "error: 'plcbc " << argv[1]
              << "' needs libtorch, and this plcbc was built without it (no plcbc-learn beside "
              << (ec ? std::string("the plcbc program") : self.string())
              << "; configure with -DPLCBC_WITH_TORCH=ON)\n";
    return 2;
  }
  ::execv(learn.c_str(), argv);
  std::cerr << "error: cannot run " << learn.string() << ": " << std::strerror(errno) << "\n";
  return 1;
}

}  // namespace

// `rollout --policy run:DIR` loads a run's checkpoint (libtorch): plcbc-learn runs it. Only
// --policy's own value counts, so another option's `run:...` value (a file name) stays here.
bool is_run_rollout(int argc, char** argv) {
  if (std::strcmp(argv[1], "rollout") != 0) return false;
  for (int i = 2; i < argc; ++i) {
    const bool policy_value = std::strcmp(argv[i - 1], "--policy") == 0;
    if ((policy_value && std::strncmp(argv[i], "run:", 4) == 0) ||
        std::strncmp(argv[i], "--policy=run:", 13) == 0)
      return true;
  }
  return false;
}

int main(int argc, char** argv) {
  plcbc::cli::MpiLaunch mpi(argc, argv);  // under mpirun: the ranks of `solve` or `reproduce`
  if (mpi.refused()) return mpi.refused();
  if (argc >= 2 && (is_learn_command(argv[1]) || is_run_rollout(argc, argv)))
    return become_learn_program(argv);
  // Listed in --help beside the explicit-MPC commands; never parsed here.
  return mpi.finish(plcbc::cli::run(argc, argv, [](CLI::App& root) {
    for (const plcbc::cli::LearnCommand& c : plcbc::cli::kLearnCommands)
      root.add_subcommand(c.name, c.description)->allow_extras()->prefix_command();
  }));
}
