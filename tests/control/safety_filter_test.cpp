// The MPC safety filter against an independent oracle: CLP's LPs (mpqp/lp.h, no code shared with
// the online QP). For one input, the first inputs that keep the condensed constraints
// G U <= W + E x satisfiable form an interval [lo, hi] = [min u0, max u0] over that polytope, so
// the nearest admissible input is the proposal clamped into it, and x is outside the MPC's
// feasible set exactly when the LP is infeasible.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "common/errors.h"
#include "control/condense.h"
#include "control/problem_yaml.h"
#include "control/safety_filter.h"
#include "mpqp/lp.h"

namespace plcbc {
namespace {

struct Interval {
  bool feasible = false;
  double lo = 0, hi = 0;
};

/// [min u0, max u0] over {U : G U <= W + E x} by two LPs.
Interval admissible_first_inputs(const MpQp& qp, const Eigen::VectorXd& x) {
  const int nv = qp.n_vars();
  const double inf = std::numeric_limits<double>::infinity();
  const Eigen::VectorXd lb = Eigen::VectorXd::Constant(nv, -inf), ub = -lb;
  Eigen::VectorXd c = Eigen::VectorXd::Zero(nv);
  c[0] = 1.0;
  const Eigen::VectorXd rhs = qp.W + qp.E * x;
  const auto lo = lp::solve_lp(c, qp.G, rhs, lb, ub);
  const auto hi = lp::solve_lp(-c, qp.G, rhs, lb, ub);
  Interval out;
  if (lo.status != lp::LpStatus::Optimal || hi.status != lp::LpStatus::Optimal) return out;
  out.feasible = true;
  out.lo = lo.objective;
  out.hi = -hi.objective;
  return out;
}

TEST(SafetyFilter, AgreesWithTheLpIntervalOfAdmissibleFirstInputs) {
  const MpcProblem p = load_problem(std::string(PLCBC_SOURCE_DIR) + "/configs/double_integrator_n5.yaml");
  const SafetyFilter filter(p);
  const MpQp qp = condense(p);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> state(-6.0, 6.0), input(-1.5, 1.5);
  int accepted = 0, projected = 0, outside = 0;
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector2d x(state(rng), state(rng));
    const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, input(rng));
    const FilterResult r = filter.filter(x, u);
    const Interval I = admissible_first_inputs(qp, x);
    EXPECT_EQ(filter.in_feasible_set(x), I.feasible) << "x = " << x.transpose();
    if (!I.feasible) {
      EXPECT_EQ(r.outcome, FilterOutcome::Outside) << "x = " << x.transpose();
      EXPECT_DOUBLE_EQ(r.u0[0], std::clamp(u[0], -1.0, 1.0));  // fallback: the clipped proposal
      ++outside;
      continue;
    }
    const double nearest = std::clamp(u[0], I.lo, I.hi);
    EXPECT_NEAR(r.u0[0], nearest, 1e-6) << "x = " << x.transpose() << ", u = " << u[0];
    // The filter first clips the proposal into the input box [-1, 1], as the plant would.
    const double clipped = std::clamp(u[0], -1.0, 1.0);
    const bool inside = clipped >= I.lo - 1e-9 && clipped <= I.hi + 1e-9;
    if (r.outcome == FilterOutcome::Accepted) {
      EXPECT_TRUE(inside) << "accepted an input the LP says is not admissible";
      ++accepted;
    } else {
      EXPECT_EQ(r.outcome, FilterOutcome::Projected);
      // Only an input outside [lo, hi] may be replaced.
      EXPECT_FALSE(inside) << "projected an admissible input";
      ++projected;
    }
  }
  // The sample must exercise every outcome.
  EXPECT_GT(accepted, 20);
  EXPECT_GT(projected, 20);
  EXPECT_GT(outside, 20);
}

// FilterBounds::AndBox: the same oracle on the problem whose state bounds are cut down to the
// parameter box (here [-1, 1] x [-1, 1], inside the problem's own state bounds).
TEST(SafetyFilter, AndBoxKeepsThePredictedStatesInTheParameterBox) {
  MpcProblem p = load_problem(std::string(PLCBC_SOURCE_DIR) + "/configs/double_integrator_n5.yaml");
  p.theta_min = Eigen::Vector2d(-1, -1);
  p.theta_max = Eigen::Vector2d(1, 1);
  const SafetyFilter filter(p, FilterBounds::AndBox);
  MpcProblem boxed = p;
  boxed.x_min = p.x_min.cwiseMax(p.theta_min);
  boxed.x_max = p.x_max.cwiseMin(p.theta_max);
  ASSERT_LT(boxed.x_max.maxCoeff(), p.x_max.maxCoeff()) << "the box must cut the bounds";
  const MpQp qp = condense(boxed);
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> state(-1.5, 1.5), input(-1.5, 1.5);
  int feasible = 0, infeasible = 0;
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector2d x(state(rng), state(rng));
    const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, input(rng));
    const Interval I = admissible_first_inputs(qp, x);
    EXPECT_EQ(filter.in_feasible_set(x), I.feasible) << "x = " << x.transpose();
    const FilterResult r = filter.filter(x, u);
    if (!I.feasible) {
      EXPECT_EQ(r.outcome, FilterOutcome::Outside);
      ++infeasible;
      continue;
    }
    ++feasible;
    EXPECT_NEAR(r.u0[0], std::clamp(u[0], I.lo, I.hi), 1e-6) << "x = " << x.transpose();
  }
  EXPECT_GT(feasible, 20);
  EXPECT_GT(infeasible, 20);
}

// FilterOutside::LeastViolation against CLP. With every state row scaled by its bound's half
// range (5 for the double integrator's |x_j| <= 5), the least uniform relaxation is the LP
//   t* = min t  s.t.  G U - 5 t <= W + E x (state rows), G U <= W + E x (input rows), t >= 0,
// and the applied input must (a) keep that least violation: the same LP with u0 fixed to it
// reaches t* too, and (b) be the proposal clamped into the interval of first inputs admissible
// with the bounds relaxed by t*.
TEST(SafetyFilter, OutsideTheFeasibleSetLeastViolationKeepsTheLeastRelaxation) {
  const MpcProblem p = load_problem(std::string(PLCBC_SOURCE_DIR) + "/configs/double_integrator_n5.yaml");
  const SafetyFilter filter(p, FilterBounds::Constraints, FilterOutside::LeastViolation);
  const SafetyFilter pass(p);
  const MpQp qp = condense(p);
  const int nv = qp.n_vars(), nc = qp.n_constraints();
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::VectorXd scale(nc);
  for (int i = 0; i < nc; ++i) scale[i] = qp.row_origin[i].kind >= 2 ? 5.0 : 0.0;
  Eigen::MatrixXd A(nc, nv + 1);
  A << qp.G, -scale;
  Eigen::VectorXd lb = Eigen::VectorXd::Constant(nv + 1, -inf), ub = -lb;
  lb[nv] = 0.0;
  Eigen::VectorXd c = Eigen::VectorXd::Zero(nv + 1);
  c[nv] = 1.0;
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> state(-6.0, 6.0), input(-1.5, 1.5);
  int outside = 0, moved = 0;
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector2d x(state(rng), state(rng));
    const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, input(rng));
    const FilterResult r = filter.filter(x, u);
    const FilterResult r_pass = pass.filter(x, u);
    ASSERT_EQ(r.outcome, r_pass.outcome) << "x = " << x.transpose();
    if (r.outcome != FilterOutcome::Outside) {
      EXPECT_EQ(r.u0[0], r_pass.u0[0]);  // inside the feasible set the rule changes nothing
      continue;
    }
    ++outside;
    const Eigen::VectorXd rhs = qp.W + qp.E * x;
    const auto least = lp::solve_lp(c, A, rhs, lb, ub);
    ASSERT_EQ(least.status, lp::LpStatus::Optimal);
    const double t_star = least.objective;
    EXPECT_GT(t_star, 0.0);
    Eigen::VectorXd lb_fixed = lb, ub_fixed = ub;
    lb_fixed[0] = ub_fixed[0] = r.u0[0];
    const auto kept = lp::solve_lp(c, A, rhs, lb_fixed, ub_fixed);
    ASSERT_EQ(kept.status, lp::LpStatus::Optimal);
    EXPECT_NEAR(kept.objective, t_star, 1e-6) << "x = " << x.transpose();
    Eigen::VectorXd cu = Eigen::VectorXd::Zero(nv + 1);
    cu[0] = 1.0;
    Eigen::VectorXd lb_t = lb, ub_t = ub;
    lb_t[nv] = ub_t[nv] = t_star;
    const auto lo = lp::solve_lp(cu, A, rhs, lb_t, ub_t);
    const auto hi = lp::solve_lp(-cu, A, rhs, lb_t, ub_t);
    ASSERT_EQ(lo.status, lp::LpStatus::Optimal);
    ASSERT_EQ(hi.status, lp::LpStatus::Optimal);
    EXPECT_NEAR(r.u0[0], std::clamp(std::clamp(u[0], -1.0, 1.0), lo.objective, -hi.objective), 1e-5)
        << "x = " << x.transpose() << ", u = " << u[0];
    moved += std::fabs(r.u0[0] - r_pass.u0[0]) > 1e-6;
  }
  EXPECT_GT(outside, 20);
  EXPECT_GT(moved, 5);  // the rule acts: it does not just pass the proposal
}

TEST(SafetyFilter, RejectsWrongSizesAndNonFiniteValues) {
  const MpcProblem p = load_problem(std::string(PLCBC_SOURCE_DIR) + "/configs/double_integrator_n5.yaml");
  const SafetyFilter filter(p);
  EXPECT_THROW(filter.filter(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(1)), InputError);
  EXPECT_THROW(filter.filter(Eigen::Vector2d(0, NAN), Eigen::VectorXd::Zero(1)), InputError);
  EXPECT_THROW(filter.filter(Eigen::Vector2d(0, 0), Eigen::VectorXd::Constant(1, INFINITY)),
               InputError);
}

}  // namespace
}  // namespace plcbc
