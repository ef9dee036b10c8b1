#include "pwa/flat_locator.h"

#include <gtest/gtest.h>

#include <random>

#include "common/errors.h"
#include "pwa/locate.h"
#include "pwa/synthetic_laws.h"

namespace plcbc {
namespace {

/// Compares the flat scan with locate_sequential and least_violation_region on uniform states in
/// a box 25% wider than the parameter box (so many are outside) and on grid points (facets).
void expect_same_answers(const PwaLaw& law, int samples) {
  const FlatLocator flat(law);
  const int n = law.nx();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.125, 1.125);
  std::uniform_int_distribution<int> grid(-8, 8);
  int outside = 0;
  for (int s = 0; s < samples; ++s) {
    Eigen::VectorXd x(n);
    for (int j = 0; j < n; ++j) {
      const double lo = law.problem.theta_min(j), hi = law.problem.theta_max(j);
      x(j) = s % 4 == 0 ? 0.5 * grid(rng) : lo + u(rng) * (hi - lo);  // every 4th on the grid
    }
    const int seq = locate_sequential(law, x);
    ASSERT_EQ(flat.locate(x.data()), seq) << x.transpose();
    ASSERT_EQ(flat.least_violation(x.data()), least_violation_region(law, x)) << x.transpose();
    bool inside = false;
    ASSERT_EQ(flat.safe_region(x, &inside), seq != kOutside ? seq : least_violation_region(law, x));
    EXPECT_EQ(inside, seq != kOutside);
    outside += seq == kOutside;
  }
  EXPECT_GT(outside, samples / 10) << "the sample should reach outside the domain";
}

TEST(FlatLocator, SameAnswersAsSequentialOnTheSeparableGrid) {
  expect_same_answers(synthetic::separable_law(2), 4000);
  expect_same_answers(synthetic::separable_law(3), 4000);
}

TEST(FlatLocator, SameAnswersAsSequentialOnAShuffledTriangulation) {
  expect_same_answers(synthetic::kuhn_law(3, 4), 3000);
}

TEST(FlatLocator, NearTiesOutsideGoToTheLowestIndex) {
  PwaLaw law = synthetic::separable_law(1);
  law.regions.push_back(law.regions[2]);
  law.regions[2].k.array() -= 1e-15;
  EXPECT_EQ(FlatLocator(law).least_violation(Eigen::VectorXd::Constant(1, 5.0).eval().data()), 2);
}

TEST(FlatLocator, WrongSizeAndNanAreInputErrors) {
  const FlatLocator flat(synthetic::separable_law(2));
  EXPECT_THROW(flat.safe_region(Eigen::VectorXd::Zero(3)), InputError);
  EXPECT_THROW(flat.safe_region(Eigen::Vector2d(0.0, std::nan(""))), InputError);
}

}  // namespace
}  // namespace plcbc
