#pragma once
#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace plcbc::test {

/// Exit status and captured output of one run of the `plcbc` binary (PLCBC_BINARY).
struct CliRun {
  int status;
  std::string out;
};

/// A shell command with stdout captured: its exit status (-1 if it did not exit) and output.
inline CliRun run_command(const std::string& cmd) {
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, pipe)) out.append(buf, n);
  const int st = pclose(pipe);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

/// `plcbc ARGS` with stdout captured and stderr sent where `stderr_redirect` says.
inline CliRun run_cli_with(const std::string& args, const std::string& stderr_redirect) {
  return run_command(std::string(PLCBC_BINARY) + " " + args + " " + stderr_redirect);
}

/// Runs `plcbc ARGS`; stdout is captured, stderr too unless `with_stderr` is false (for
/// commands whose stdout is parsed as JSON).
inline CliRun run_cli(const std::string& args, bool with_stderr = true) {
  return run_cli_with(args, with_stderr ? "2>&1" : "2>/dev/null");
}

/// Runs `plcbc ARGS` with stdout captured and stderr written to the file `err`.
inline CliRun run_cli_stderr_to(const std::string& args, const std::string& err) {
  return run_cli_with(args, "2> " + err);
}

}  // namespace plcbc::test
