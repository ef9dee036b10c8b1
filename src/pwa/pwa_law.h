#pragma once
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "control/mpc_problem.h"
#include "mpqp/critical_region.h"
#include "mpqp/mpqp_solver.h"

namespace plcbc {

/// The explicit MPC law: a piecewise-affine map on polyhedral critical regions, plus the
/// problem it came from (so it can be re-condensed and certified) and the solver's record.
struct PwaLaw {
  MpcProblem problem;
  std::vector<CriticalRegion> regions;
  MpqpInfo info;

  int nx() const { return problem.nx(); }
  int nu() const { return problem.nu(); }
};

/// condense(problem) solved by solve_mpqp, as a law, whatever the solver's status (a time or
/// region limit gives a partial law: check law.info.status).
PwaLaw solve_law(const MpcProblem& problem, const MpqpSettings& settings = {});
/// solve_law, or InputError "explicit MPC of <what> did not finish: <status>".
PwaLaw solve_complete_law(const MpcProblem& problem, const std::string& what,
                          const MpqpSettings& settings = {});

/// u0 = F_r(0:m, :) x + g_r(0:m) of region r (the first input of the optimal sequence).
Eigen::VectorXd region_u0(const PwaLaw& law, int r, const Eigen::VectorXd& x);

}  // namespace plcbc
