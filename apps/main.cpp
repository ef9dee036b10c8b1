#include <iostream>

#include "apps/command.h"
#include "common/errors.h"

namespace plcbc::cli {

std::vector<Setup>& registry() {
  static std::vector<Setup> r;
  return r;
}
static int g_exit_status = 0;
void set_exit_status(int code) { g_exit_status = code; }
int exit_status() { return g_exit_status; }

}  // namespace plcbc::cli

int main(int argc, char** argv) {
  CLI::App app{"plcbc: explicit MPC, its exact neural clone, and RL fine-tuning"};
  app.require_subcommand(1);
  for (const auto& setup : plcbc::cli::registry()) setup(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help prints and exits 0; every other parse error (unknown flag, bad value, missing
    // argument) is a usage error: CLI11's message, then the documented exit status 2.
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const plcbc::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return plcbc::cli::exit_status();
}
