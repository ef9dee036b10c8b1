#pragma once
#include <string>

#include "control/mpc_problem.h"

namespace plcbc {

/// Writes a problem in the YAML problem-file format read by load_problem (matrices as lists
/// of rows, 17 significant digits, .inf / -.inf for missing bounds, terminal none | lqr |
/// matrix, parameter_box always written). load_problem(problem_to_yaml(p)) == p.
std::string problem_to_yaml(const MpcProblem& p, const std::string& comment = "");

}  // namespace plcbc
