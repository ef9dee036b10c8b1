// The input scale of a problem and the law-error bound it sets (tol::law_error_tolerance).
#include <gtest/gtest.h>

#include <limits>

#include "common/tolerances.h"
#include "control/mpc_problem.h"

namespace plcbc {
namespace {

TEST(InputScale, LargestFiniteInputBound) {
  MpcProblem p;
  const double inf = std::numeric_limits<double>::infinity();
  p.u_min = Eigen::Vector2d(-0.5, -inf);
  p.u_max = Eigen::Vector2d(0.25, inf);
  EXPECT_DOUBLE_EQ(input_scale(p), 0.5);
  p.u_max[1] = 2000.0;
  EXPECT_DOUBLE_EQ(input_scale(p), 2000.0);
  p.u_min.setConstant(-inf);
  p.u_max.setConstant(inf);
  EXPECT_DOUBLE_EQ(input_scale(p), 0.0);
}

TEST(InputScale, LawErrorBoundIsRelativeAboveUnitInputs) {
  // kLawError for inputs up to 1 (round-off of O(1) numbers is far below it), proportional
  // above: a law for inputs bounded by 2000 is judged at 2000 * kLawError.
  EXPECT_DOUBLE_EQ(tol::law_error_tolerance(0.0), tol::kLawError);
  EXPECT_DOUBLE_EQ(tol::law_error_tolerance(0.5), tol::kLawError);
  EXPECT_DOUBLE_EQ(tol::law_error_tolerance(2000.0), 2000.0 * tol::kLawError);
}

}  // namespace
}  // namespace plcbc
