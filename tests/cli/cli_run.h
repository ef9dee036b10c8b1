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

/// Runs `plcbc ARGS`; stdout is captured, stderr too unless `with_stderr` is false (for
/// commands whose stdout is parsed as JSON).
inline CliRun run_cli(const std::string& args, bool with_stderr = true) {
  const std::string cmd =
      std::string(PLCBC_BINARY) + " " + args + (with_stderr ? " 2>&1" : " 2>/dev/null");
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, pipe)) out.append(buf, n);
  const int st = pclose(pipe);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

}  // namespace plcbc::test
