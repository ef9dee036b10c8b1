#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace plcbc::cli {

/// Each subcommand lives in its own apps/cmd_*.cpp and registers itself with a static
/// `Registrar`; main() adds them all to the root app. A callback reports its exit status
/// through set_exit_status (CLI11 callbacks return void).
using Setup = std::function<void(CLI::App& root)>;

std::vector<Setup>& registry();
void set_exit_status(int code);
int exit_status();

struct Registrar {
  explicit Registrar(Setup s) { registry().push_back(std::move(s)); }
};

}  // namespace plcbc::cli
