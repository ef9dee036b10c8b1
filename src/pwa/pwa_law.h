#pragma once
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "control/parametric_problem.h"
#include "mpqp/critical_region.h"
#include "mpqp/mpqp_solver.h"

namespace plcbc {

/// The explicit law: a piecewise-affine map on polyhedral critical regions, plus the problem it
/// came from (an MPC problem or a general mpQP, so it can be re-solved and certified) and the
/// solver's record.
struct PwaLaw {
  ParametricProblem problem;
  std::vector<CriticalRegion> regions;
  MpqpInfo info;

  int nx() const { return problem.n_parameters(); }  // the parameter's size
  int nu() const { return problem.n_outputs(); }     // the outputs' size (MPC: u0)
};

/// A Solved law whose smallest region is finer than tol::kFineRegionRadius in the solver's
/// normalised parameters (a parameter box far wider than the law's detail) is certified by
/// certify_kkt; if a region fails, the status becomes Incomplete and
/// info.kkt_failed_regions counts them. Any other law is left as it is.
void confirm_fine_law(PwaLaw& law, int threads = 0);

/// problem.mpqp() solved by solve_mpqp and passed through confirm_fine_law, as a law, whatever
/// the solver's status (a time or region limit gives a partial law: check law.info.status).
PwaLaw solve_law(const ParametricProblem& problem, const MpqpSettings& settings = {});
/// solve_law, or InputError "explicit MPC of <what> did not finish: <status>".
PwaLaw solve_complete_law(const ParametricProblem& problem, const std::string& what,
                          const MpqpSettings& settings = {});

/// The law's outputs in region r: F_r(0:m, :) x + g_r(0:m) (MPC: the first input u0 of the
/// optimal sequence; general mpQP: the first `output` entries of z*).
Eigen::VectorXd region_u0(const PwaLaw& law, int r, const Eigen::VectorXd& x);

}  // namespace plcbc
