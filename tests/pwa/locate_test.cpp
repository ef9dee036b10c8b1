#include "pwa/locate.h"

#include <gtest/gtest.h>

#include <limits>

#include "common/errors.h"
#include "pwa/synthetic_laws.h"

namespace plcbc {
namespace {

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double d : v) x(i++) = d;
  return x;
}

TEST(Locate, OneDimensionalThreeRegions) {
  const PwaLaw law = synthetic::separable_law(1);  // 0: [-4,-2], 1: [-2,2], 2: [2,4]
  EXPECT_EQ(locate_sequential(law, vec({-3.0})), 0);
  EXPECT_EQ(locate_sequential(law, vec({0.5})), 1);
  EXPECT_EQ(locate_sequential(law, vec({3.9})), 2);
  EXPECT_NEAR(region_u0(law, 1, vec({0.5}))(0), -0.25, 1e-15);
  EXPECT_EQ(region_u0(law, 2, vec({3.0}))(0), -1.0);
}

TEST(Locate, SharedFacetGoesToLowestIndex) {
  const PwaLaw law = synthetic::separable_law(1);
  EXPECT_EQ(locate_sequential(law, vec({-2.0})), 0);
  EXPECT_EQ(locate_sequential(law, vec({2.0})), 1);
  // Within the containment tolerance still counts as inside; beyond it does not.
  EXPECT_EQ(locate_sequential(law, vec({-2.0 + 0.5e-9})), 0);
  EXPECT_EQ(locate_sequential(law, vec({-2.0 + 2e-9})), 1);
  // 2-D corners: (-2,-2) is shared by boxes 0, 1, 3, 4 and (2,2) by boxes 4, 5, 7, 8.
  const PwaLaw law2 = synthetic::separable_law(2);
  EXPECT_EQ(locate_sequential(law2, vec({-2.0, -2.0})), 0);
  EXPECT_EQ(locate_sequential(law2, vec({2.0, 2.0})), 4);
}

TEST(Locate, OutsideTheDomain) {
  const PwaLaw law = synthetic::separable_law(2);
  EXPECT_EQ(locate_sequential(law, vec({4.1, 0.0})), kOutside);
  EXPECT_EQ(locate_sequential(law, vec({0.0, -std::numeric_limits<double>::infinity()})), kOutside);
}

TEST(Locate, NanAndWrongSizeAreInputErrors) {
  const PwaLaw law = synthetic::separable_law(2);
  EXPECT_THROW(locate_sequential(law, vec({0.0, std::nan("")})), InputError);
  EXPECT_THROW(locate_sequential(law, vec({0.0})), InputError);
  EXPECT_THROW(least_violation_region(law, vec({std::nan(""), 0.0})), InputError);
}

TEST(Locate, LeastViolationRegion) {
  const PwaLaw law = synthetic::separable_law(1);
  EXPECT_EQ(least_violation_region(law, vec({5.0})), 2);  // 1 beyond region 2
  EXPECT_EQ(least_violation_region(law, vec({-4.5})), 0);
  EXPECT_EQ(least_violation_region(law, vec({0.0})), 1);  // inside: deepest region
  // Equal violations tie to the lowest index.
  PwaLaw twin = law;
  twin.regions.push_back(twin.regions[2]);
  EXPECT_EQ(least_violation_region(twin, vec({5.0})), 2);
  // A near-tie (a copy of the row stored 1e-15 lower) is still a tie: the lowest index wins,
  // not the last bits. A real gap is not a tie.
  twin.regions[2].k.array() -= 1e-15;
  EXPECT_EQ(least_violation_region(twin, vec({5.0})), 2);
  twin.regions[2].k.array() -= 1e-6;
  EXPECT_EQ(least_violation_region(twin, vec({5.0})), 3);
}

TEST(Locate, SafeActionClipsOnlyOutsideTheDomain) {
  PwaLaw law = synthetic::separable_law(1);
  law.problem.u_min = vec({-0.5});
  law.problem.u_max = vec({0.5});
  int region = -2;
  bool inside = false;
  // Inside region 2 (u0 = -1): the law's action, unclipped.
  EXPECT_EQ(law_safe_action(law, vec({3.0}), &region, &inside)(0), -1.0);
  EXPECT_EQ(region, 2);
  EXPECT_TRUE(inside);
  // Beyond region 2: its u0 clipped into [u_min, u_max].
  EXPECT_EQ(law_safe_action(law, vec({5.0}), &region, &inside)(0), -0.5);
  EXPECT_EQ(region, 2);
  EXPECT_FALSE(inside);
}

}  // namespace
}  // namespace plcbc
