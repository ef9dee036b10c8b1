#pragma once
// Running an external program (the C compiler of `rollout --policy header:`, SUMO's netconvert)
// without a shell, and quoting what it wrote into an error message.
#include <string>
#include <vector>

namespace plcbc {

/// Runs argv (argv[0] looked up in PATH) with stdout and stderr into the file `log`; its exit
/// status, or -1 when it cannot be started or did not exit normally.
int run_program(const std::vector<std::string>& args, const std::string& log);

/// The first n lines of text, each on its own line indented by two spaces (for a message).
std::string first_lines(const std::string& text, int n);

}  // namespace plcbc
