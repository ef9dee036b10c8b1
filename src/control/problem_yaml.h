#pragma once
#include <string>

#include "control/mpc_problem.h"

namespace plcbc {

/// Reads an MPC problem file (format in README, "The problem file"). Fills P for
/// `terminal: lqr` by solving the DARE, defaults the parameter box to the x bounds, and
/// validates. Throws InputError naming the file and field on any problem.
MpcProblem load_problem(const std::string& path);
/// Same, from YAML text; `origin` names the source in messages.
MpcProblem parse_problem(const std::string& yaml_text, const std::string& origin = "<string>");

}  // namespace plcbc
