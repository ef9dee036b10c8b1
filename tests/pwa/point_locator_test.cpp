#include <gtest/gtest.h>

#include <random>

#include "common/errors.h"
#include "control/problem_yaml.h"
#include "pwa/active_set_locator.h"
#include "pwa/flat_locator.h"
#include "pwa/locate.h"
#include "pwa/synthetic_laws.h"

namespace plcbc {
namespace {

const Locator kAll[] = {Locator::Sequential, Locator::Flat, Locator::Bst, Locator::ActiveSet};

/// A real law of the mpQP solver (4 states), small enough to solve in a test.
const PwaLaw& mass_spring_law() {
  static const PwaLaw law =
      solve_complete_law(load_problem(std::string(PLCBC_SOURCE_DIR) + "/configs/mass_spring_2m_n4.yaml"),
                         "mass_spring_2m_n4");
  return law;
}

/// Every locator against the reference rules (locate_sequential, least_violation_region) on
/// uniform states in a box 25% wider than the parameter box (so many are outside), on grid
/// points (shared facets of the synthetic laws) and on points 0.5e-9 / 2e-9 off a region's
/// facet (inside / outside the containment tolerance). `inside`: the states some region
/// contains; `uniform_inside`: those of them drawn uniformly (not on the grid or a facet, where
/// the route leaves the tie rule to the scan by design); `by_qp`: how many of these the QP
/// route of the active-set locator answered itself.
void expect_same_answers(const PwaLaw& law, int samples, int& inside_count, int& by_qp,
                         int& uniform_inside) {
  std::vector<PointLocator> locators;
  for (Locator l : kAll)  // the BST's own tests cover it; its build on 2k regions in 4-D is slow
    if (l != Locator::Bst || law.regions.size() <= 500) locators.emplace_back(law, l);
  const FlatLocator flat(law);
  const ActiveSetLocator qp(law);
  const int n = law.nx();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.125, 1.125);
  std::uniform_int_distribution<int> grid(-8, 8), region(0, static_cast<int>(law.regions.size()) - 1);
  int outside = 0;
  by_qp = inside_count = uniform_inside = 0;
  for (int s = 0; s < samples; ++s) {
    Eigen::VectorXd x(n);
    for (int j = 0; j < n; ++j) {
      const double lo = law.problem.theta_min(j), hi = law.problem.theta_max(j);
      x(j) = s % 4 == 0 ? 0.5 * grid(rng) : lo + u(rng) * (hi - lo);  // every 4th on the grid
    }
    if (s % 4 == 1) {  // just inside / outside a facet of a random region
      const CriticalRegion& cr = law.regions[static_cast<std::size_t>(region(rng))];
      const Eigen::Index i = static_cast<Eigen::Index>(rng() % static_cast<std::uint64_t>(cr.H.rows()));
      const Eigen::VectorXd h = cr.H.row(i).transpose();
      x = cr.chebyshev_center + (cr.k(i) - h.dot(cr.chebyshev_center)) * h;  // on the facet's plane
      x += ((s / 4) % 2 ? 0.5e-9 : 2e-9) * h;
    }
    const int seq = locate_sequential(law, x);
    const int least = least_violation_region(law, x);
    for (const PointLocator& loc : locators) {
      ASSERT_EQ(loc.locate(x), seq) << to_string(loc.kind()) << " at " << x.transpose();
      ASSERT_EQ(loc.least_violation(x), least) << to_string(loc.kind()) << " at " << x.transpose();
      bool inside = false;
      ASSERT_EQ(loc.safe_region(x, &inside), seq != kOutside ? seq : least);
      EXPECT_EQ(inside, seq != kOutside);
    }
    const int q = qp.qp_locate(x.data(), flat);
    const bool uniform = s % 4 >= 2;
    if (q != ActiveSetLocator::kNoAnswer) {
      ASSERT_EQ(q, seq) << "QP route at " << x.transpose();
      by_qp += uniform;
    }
    uniform_inside += uniform && seq != kOutside;
    outside += seq == kOutside;
    inside_count += seq != kOutside;
  }
  EXPECT_GT(outside, samples / 20) << "the sample should reach outside the domain";
  // The regions the QP route cannot find (slivers): at their centres and on a facet, every
  // locator and the route itself must still answer exactly.
  for (int r : qp.suspects()) {
    const CriticalRegion& cr = law.regions[static_cast<std::size_t>(r)];
    const Eigen::VectorXd h = cr.H.row(0).transpose();
    for (const Eigen::VectorXd& x :
         {Eigen::VectorXd(cr.chebyshev_center),
          Eigen::VectorXd(cr.chebyshev_center + (cr.k(0) - h.dot(cr.chebyshev_center)) * h)}) {
      const int seq = locate_sequential(law, x);
      for (const PointLocator& loc : locators) ASSERT_EQ(loc.locate(x), seq) << "suspect " << r;
      const int q = qp.qp_locate(x.data(), flat);
      if (q != ActiveSetLocator::kNoAnswer) ASSERT_EQ(q, seq) << "QP route, suspect " << r;
    }
  }
}

/// The held-out mass-spring law with four slivers (Chebyshev radius ~1e-6, tests/mpqp), where
/// the QP route once returned a higher index than the tie rule on 5 of 1,500 facet points.
const PwaLaw& sliver_law() {
  static const PwaLaw law = solve_complete_law(
      load_problem(std::string(PLCBC_SOURCE_DIR) + "/tests/mpqp/fixtures/mass_spring_2m1u_n5.yaml"),
      "mass_spring_2m1u_n5");
  return law;
}

TEST(PointLocator, SameAnswersOnTheSeparableGrid) {
  int inside = 0, by_qp = 0, uniform = 0;
  expect_same_answers(synthetic::separable_law(2), 3000, inside, by_qp, uniform);
  expect_same_answers(synthetic::separable_law(3), 3000, inside, by_qp, uniform);
}

TEST(PointLocator, SameAnswersOnAShuffledTriangulation) {
  // Arbitrary laws whose active sets mean nothing: the active-set locator falls back to the scan.
  int inside = 0, by_qp = 0, uniform = 0;
  expect_same_answers(synthetic::kuhn_law(3, 4), 2000, inside, by_qp, uniform);
}

TEST(PointLocator, SameAnswersOnASolvedLaw) {
  const PwaLaw& law = mass_spring_law();
  ASSERT_GT(law.regions.size(), 50u);
  int inside = 0, by_qp = 0, uniform = 0;
  expect_same_answers(law, 2000, inside, by_qp, uniform);
  EXPECT_GT(inside, 300);
  // The complete mass-spring law has thin regions whose active set the QP does not confirm at
  // their Chebyshev centre. They are suspects, checked by their rows on every query, and the QP
  // route stays on for the rest (it used to be switched off for the whole law).
  const ActiveSetLocator qp(law);
  EXPECT_TRUE(qp.route_usable()) << qp.suspects().size() << " suspects";
  EXPECT_GE(by_qp, uniform * 9 / 10) << uniform << " uniform states inside";
}

TEST(PointLocator, QpRouteStaysExactOnALawWithSlivers) {
  const PwaLaw& law = sliver_law();
  const ActiveSetLocator qp(law);
  EXPECT_TRUE(qp.route_usable()) << qp.suspects().size() << " suspects of " << law.regions.size();
  int inside = 0, by_qp = 0, uniform = 0;
  expect_same_answers(law, 4000, inside, by_qp, uniform);
  EXPECT_GT(inside, 50);
  EXPECT_GE(by_qp, uniform * 9 / 10) << uniform << " uniform states inside";
}

TEST(PointLocator, QpRouteAnswersAlmostEveryInsideStateOnTheDoubleIntegrator) {
  const PwaLaw law = solve_complete_law(
      load_problem(std::string(PLCBC_SOURCE_DIR) + "/configs/double_integrator_n10.yaml"),
      "double_integrator_n10");
  int inside = 0, by_qp = 0, uniform = 0;
  expect_same_answers(law, 2000, inside, by_qp, uniform);
  // The QP route answers every inside state except degenerate ones (then the scan does).
  EXPECT_GT(inside, 300);
  EXPECT_GE(by_qp, uniform * 9 / 10) << uniform << " uniform states inside";
}

TEST(PointLocator, NearTiesOutsideGoToTheLowestIndex) {
  PwaLaw law = synthetic::separable_law(1);
  law.regions.push_back(law.regions[2]);
  law.regions[2].k.array() -= 1e-15;
  for (Locator l : kAll)
    EXPECT_EQ(PointLocator(law, l).least_violation(Eigen::VectorXd::Constant(1, 5.0)), 2)
        << to_string(l);
}

TEST(PointLocator, WrongSizeAndNanAreInputErrors) {
  const PwaLaw law = synthetic::separable_law(2);
  for (Locator l : kAll) {
    const PointLocator loc(law, l);
    EXPECT_THROW(loc.safe_region(Eigen::VectorXd::Zero(3)), InputError);
    EXPECT_THROW(loc.locate(Eigen::Vector2d(0.0, std::nan(""))), InputError);
    EXPECT_THROW(loc.least_violation(Eigen::Vector2d(std::nan(""), 0.0)), InputError);
  }
}

TEST(PointLocator, DefaultFitsTheLaw) {
  EXPECT_EQ(default_locator(synthetic::separable_law(2)), Locator::Bst);
  // Above the size limits the active-set locator (never a BST build).
  PwaLaw big = synthetic::separable_law(2);
  big.regions.resize(kBstMaxRegionsPlanar + 1, big.regions[0]);
  EXPECT_EQ(default_locator(big), Locator::ActiveSet);
  EXPECT_EQ(default_locator(mass_spring_law()), Locator::ActiveSet);  // 2k regions in 4-D
  EXPECT_EQ(locator_from_name("auto", big, "--locator"), Locator::ActiveSet);
  EXPECT_EQ(locator_from_name("flat", big, "--locator"), Locator::Flat);
  EXPECT_THROW(locator_from_name("kd-tree", big, "--locator"), InputError);
}

TEST(SafeAction, ClipModes) {
  PwaLaw law = synthetic::separable_law(1);  // region 1: u0 = -x/2 on [-2, 2]
  law.problem.u_min = Eigen::VectorXd::Constant(1, -0.5);
  law.problem.u_max = Eigen::VectorXd::Constant(1, 0.5);
  const PointLocator loc(law, Locator::Flat);
  int r = -2;
  bool inside = false;
  // Inside region 1 at x = -1.8: u0 = 0.9 > u_max; OutsideOnly keeps the law's value.
  const Eigen::VectorXd x = Eigen::VectorXd::Constant(1, -1.8);
  EXPECT_DOUBLE_EQ(safe_action(law, loc, x, Clip::OutsideOnly, &r, &inside)(0), 0.9);
  EXPECT_EQ(r, 1);
  EXPECT_TRUE(inside);
  EXPECT_DOUBLE_EQ(safe_action(law, loc, x, Clip::Always)(0), 0.5);
  // Outside (x = 5, least violation region 2 with u0 = -1): clipped in both modes.
  const Eigen::VectorXd out = Eigen::VectorXd::Constant(1, 5.0);
  EXPECT_DOUBLE_EQ(safe_action(law, loc, out, Clip::OutsideOnly, &r, &inside)(0), -0.5);
  EXPECT_EQ(r, 2);
  EXPECT_FALSE(inside);
  EXPECT_DOUBLE_EQ(safe_action(law, loc, out, Clip::Always)(0), -0.5);
}

}  // namespace
}  // namespace plcbc
