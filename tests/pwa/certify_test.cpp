#include "pwa/certify.h"

#include <gtest/gtest.h>

#include "common/tolerances.h"
#include "control/condense.h"
#include "mpqp/mpqp_solver.h"
#include "pwa/synthetic_laws.h"

namespace plcbc {
namespace {

CertifySettings few(std::size_t samples = 3000) {
  CertifySettings s;
  s.samples = samples;
  s.seed = 5;
  return s;
}

TEST(Certify, ExactLawPasses) {
  const Certificate c = certify(synthetic::separable_law(2), few());
  EXPECT_TRUE(c.passed());
  EXPECT_EQ(c.samples, 3000u);
  EXPECT_EQ(c.holes, 0u);
  EXPECT_EQ(c.overlaps, 0u);
  EXPECT_EQ(c.infeasible, 0u);  // input bounds only: every state is feasible
  EXPECT_LE(c.max_error, 1e-12);
}

TEST(Certify, DetectsPlantedHole) {
  PwaLaw law = synthetic::separable_law(2);
  law.regions.erase(law.regions.begin() + 4);  // the unsaturated box [-2,2]^2 (1/4 of the box)
  const Certificate c = certify(law, few());
  EXPECT_FALSE(c.passed());
  EXPECT_GT(c.holes, 500u);
  ASSERT_FALSE(c.hole_examples.empty());
  EXPECT_LE(c.hole_examples[0].cwiseAbs().maxCoeff(), 2.0);
}

TEST(Certify, DetectsPlantedOverlap) {
  PwaLaw law = synthetic::separable_law(2);
  CriticalRegion grown = law.regions[0];  // [-4,-2]^2 grown to [-4,-1]^2
  grown.k(0) = -1.0;
  grown.k(2) = -1.0;
  law.regions.push_back(grown);
  const Certificate c = certify(law, few());
  EXPECT_FALSE(c.passed());
  EXPECT_GT(c.overlaps, 0u);
  EXPECT_EQ(c.holes, 0u);
  ASSERT_FALSE(c.overlap_examples.empty());
  EXPECT_LT(c.overlap_examples[0].maxCoeff(), -1.0);
}

TEST(Certify, DetectsPlantedLawError) {
  PwaLaw law = synthetic::separable_law(2);
  law.regions[4].g(1) += 1e-4;
  const Certificate c = certify(law, few());
  EXPECT_FALSE(c.passed());
  EXPECT_EQ(c.holes, 0u);
  EXPECT_NEAR(c.max_error, 1e-4, 1e-9);
  EXPECT_LE(c.worst_state.cwiseAbs().maxCoeff(), 2.0);
}

TEST(Certify, DeterministicForAnyThreadCount) {
  PwaLaw law = synthetic::separable_law(2);
  law.regions[1].g(0) += 3e-3;
  CertifySettings s = few(2000);
  s.threads = 1;
  const Certificate one = certify(law, s);
  s.threads = 2;
  const Certificate two = certify(law, s);
  EXPECT_EQ(one.max_error, two.max_error);
  EXPECT_EQ(one.worst_state, two.worst_state);
  s.seed = 6;
  EXPECT_NE(certify(law, s).worst_state, one.worst_state);
}

TEST(Certify, SolvedLawOfAConstrainedProblemPasses) {
  // A problem with state bounds: some samples are infeasible, the solver's law must pass.
  MpcProblem p = synthetic::separable_problem(2);
  p.A << 1.0, 0.5, 0.0, 1.0;
  p.B = Eigen::MatrixXd(2, 1);
  p.B << 0.125, 0.5;
  p.R = Eigen::MatrixXd::Identity(1, 1);
  p.u_min = Eigen::VectorXd::Constant(1, -1.0);
  p.u_max = Eigen::VectorXd::Constant(1, 1.0);
  p.x_min = Eigen::VectorXd::Constant(2, -4.0);
  p.x_max = Eigen::VectorXd::Constant(2, 4.0);
  p.horizon = 3;
  const MpqpSolution sol = solve_mpqp(condense(p));
  ASSERT_EQ(sol.info.status, MpqpStatus::Solved);
  const PwaLaw law{p, sol.regions, sol.info};
  const Certificate c = certify(law, few(2000));
  EXPECT_TRUE(c.passed()) << c.holes << " holes, " << c.overlaps << " overlaps, error "
                          << c.max_error;
  EXPECT_GT(c.infeasible, 0u);
}

}  // namespace
}  // namespace plcbc
