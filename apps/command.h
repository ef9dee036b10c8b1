#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace plcbc::cli {

/// Each subcommand lives in its own apps/cmd_*.cpp (apps/learn/cmd_*.cpp when it needs
/// libtorch) and registers itself with a static `Registrar`; run() adds them all to the root app.
/// A callback reports its exit status through set_exit_status (CLI11 callbacks return void).
using Setup = std::function<void(CLI::App& root)>;

std::vector<Setup>& registry();
void set_exit_status(int code);
int exit_status();

struct Registrar {
  explicit Registrar(Setup s) { registry().push_back(std::move(s)); }
};

/// The subcommands that need libtorch. They live in the `plcbc-learn` program beside `plcbc`,
/// so that the explicit-MPC commands start without loading libtorch; `plcbc NAME ...` replaces
/// itself with `plcbc-learn NAME ...` (same process, arguments and signals). Both programs
/// describe them with these words.
struct LearnCommand {
  const char* name;
  const char* description;
};
inline constexpr LearnCommand kLearnCommands[] = {
    {"clone", "Build the exact PLCBC network of a law (no training)"},
    {"verify-clone", "Check a cloned network against its law at sampled states (exit 1 if not)"},
    {"train", "Train a policy with RL and log DIR/progress.csv"},
    {"bench", "Speed measurements (bench rl: RL updates per second)"},
    {"deploy", "Write a finished PLCBC run's evaluation policy as a C99 header"},
};
/// The description of learning command `name` (which must be in kLearnCommands).
const char* learn_description(const std::string& name);

/// Parses argv into the registered subcommands and runs the chosen one; returns the exit
/// status: 0 (or the command's), 2 for a usage or input error, 1 for any other failure.
/// `extra` adds further subcommands before parsing.
int run(int argc, char** argv, const Setup& extra = {});

}  // namespace plcbc::cli
