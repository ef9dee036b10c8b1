// The safety filter in explicit form against the online filter it is the law of
// (control/safety_filter.h), and against an independent oracle for the acceptance test: for one
// input, the first inputs that keep the condensed constraints satisfiable form an interval
// [min u0, max u0] over {U : G U <= W + E x} (two CLP LPs, no code shared with the QP or the
// mpQP engine), and the proposal is accepted exactly when it lies in it.
#include "pwa/explicit_filter.h"

#include <gtest/gtest.h>

#include <iostream>
#include <limits>
#include <random>

#include "common/errors.h"
#include "common/tolerances.h"
#include "control/problem_yaml.h"
#include "mpqp/lp.h"
#include "pwa/certify.h"
#include "pwa/kkt_certificate.h"

namespace plcbc {
namespace {

MpcProblem pendulum() {
  return load_problem(std::string(PLCBC_SOURCE_DIR) + "/configs/pendulum_n3.yaml");
}

const ExplicitFilterLaws& pendulum_laws() {
  static const ExplicitFilterLaws laws = solve_explicit_filter(SafetyFilter(pendulum()));
  return laws;
}

TEST(ExplicitFilter, PendulumLawsAreSolvedAndCertified) {
  for (const PwaLaw* law : {&pendulum_laws().accept, &pendulum_laws().projection}) {
    SCOPED_TRACE(law->problem.name());
    EXPECT_EQ(law->info.status, MpqpStatus::Solved);
    EXPECT_GT(law->regions.size(), 1u);
    const Certificate c = certify(*law);
    EXPECT_TRUE(c.passed());
    EXPECT_EQ(c.holes, 0u);
    EXPECT_EQ(c.overlaps, 0u);
    const KktCertificate k = certify_kkt(*law);
    EXPECT_TRUE(k.passed());
    EXPECT_EQ(k.regions, law->regions.size());
  }
}

// Proposals up to 1.5x beyond the input bounds exercise the clip; the states cover the box.
TEST(ExplicitFilter, EqualsTheOnlineFilterOnRandomStatesAndProposals) {
  const MpcProblem p = pendulum();
  const SafetyFilter online(p);
  const ExplicitFilter explicit_filter(pendulum_laws().accept, pendulum_laws().projection);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(p.theta_min[0], p.theta_max[0]),
      speed(p.theta_min[1], p.theta_max[1]), input(1.5 * p.u_min[0], 1.5 * p.u_max[0]);
  int counts[3] = {0, 0, 0};
  double worst = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector2d x(angle(rng), speed(rng));
    const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, input(rng));
    const FilterResult a = online.filter(x, u), b = explicit_filter.filter(x, u);
    ASSERT_EQ(static_cast<int>(a.outcome), static_cast<int>(b.outcome))
        << "x = " << x.transpose() << ", u = " << u[0];
    worst = std::max(worst, (a.u0 - b.u0).cwiseAbs().maxCoeff());
    ++counts[static_cast<int>(a.outcome)];
  }
  EXPECT_LE(worst, tol::kExplicitFilter);
  std::cout << "explicit vs online filter: max |du| " << worst << " (accepted " << counts[0]
            << ", projected " << counts[1] << ", outside " << counts[2] << ")\n";
  // Every outcome occurs, so each branch was compared.
  for (int c : counts) EXPECT_GT(c, 100);
}

TEST(ExplicitFilter, AcceptsExactlyTheLpIntervalOfAdmissibleFirstInputs) {
  const MpcProblem p = pendulum();
  const MpQp qp = condense(p);
  const ExplicitFilter explicit_filter(pendulum_laws().accept, pendulum_laws().projection);
  const int nv = qp.n_vars();
  const double inf = std::numeric_limits<double>::infinity();
  const Eigen::VectorXd lb = Eigen::VectorXd::Constant(nv, -inf), ub = -lb;
  Eigen::VectorXd c = Eigen::VectorXd::Zero(nv);
  c[0] = 1.0;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(p.theta_min[0], p.theta_max[0]),
      speed(p.theta_min[1], p.theta_max[1]), input(p.u_min[0], p.u_max[0]);
  int checked = 0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector2d x(angle(rng), speed(rng));
    const double u = input(rng);
    const Eigen::VectorXd rhs = qp.W + qp.E * x;
    const auto lo = lp::solve_lp(c, qp.G, rhs, lb, ub), hi = lp::solve_lp(-c, qp.G, rhs, lb, ub);
    const bool feasible = lo.status == lp::LpStatus::Optimal;
    // Away from the interval's ends (1e-6), where both answers are decided by a tolerance.
    if (feasible && (std::abs(u - lo.objective) < 1e-6 || std::abs(u + hi.objective) < 1e-6))
      continue;
    const bool inside = feasible && u >= lo.objective && u <= -hi.objective;
    const FilterResult r = explicit_filter.filter(x, Eigen::VectorXd::Constant(1, u));
    EXPECT_EQ(r.outcome == FilterOutcome::Accepted, inside) << "x = " << x.transpose();
    EXPECT_EQ(r.outcome == FilterOutcome::Outside, !feasible) << "x = " << x.transpose();
    if (r.outcome == FilterOutcome::Projected)  // the nearest end of the interval
      EXPECT_NEAR(r.u0[0], u < lo.objective ? lo.objective : -hi.objective, 1e-6);
    ++checked;
  }
  EXPECT_GT(checked, 1900);
}

TEST(ExplicitFilter, RefusesWhatHasNoExplicitForm) {
  EXPECT_THROW(solve_explicit_filter(
                   SafetyFilter(pendulum(), FilterBounds::Constraints, FilterOutside::LeastViolation)),
               InputError);
  MpcProblem unbounded = pendulum();
  unbounded.u_min[0] = -std::numeric_limits<double>::infinity();
  EXPECT_THROW(SafetyFilter(unbounded).projection_problem(), InputError);
  // Laws of other problems are not a filter.
  EXPECT_THROW(ExplicitFilter(pendulum_laws().projection, pendulum_laws().accept), InputError);
}

}  // namespace
}  // namespace plcbc
