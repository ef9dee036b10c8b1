// The per-region report of a law whose u0 laws were replaced, on separable_law(1): three
// intervals [-4,-2] (u = 1), [-2,2] (u = -x/2), [2,4] (u = -1) with x+ = x + u, so every range
// below is worked out by hand.
#include "pwa/retuned_law_report.h"

#include <gtest/gtest.h>

#include "common/errors.h"
#include "pwa/synthetic_laws.h"

namespace plcbc {
namespace {

PwaLaw law_with_state_bounds() {
  PwaLaw law = synthetic::separable_law(1);
  law.problem.mpc()->x_min = Eigen::VectorXd::Constant(1, -10.0);
  law.problem.mpc()->x_max = Eigen::VectorXd::Constant(1, 0.5);
  return law;
}

TEST(RetunedLawReport, TheOriginalLawKeepsItsInputBoundsAndMovesNothing) {
  const PwaLaw law = law_with_state_bounds();
  const RetunedLawReport r = retuned_law_report(law, law);
  ASSERT_EQ(r.regions.size(), 3u);
  EXPECT_EQ(r.u_within, 3);
  EXPECT_EQ(r.max_dF, 0.0);
  EXPECT_EQ(r.max_dg, 0.0);
  // x+ ranges: [-3, -1], [-1, 1], [1, 3] against x <= 0.5: excess 0, 0.5, 2.5.
  EXPECT_NEAR(r.regions[0].x_excess, 0.0, 1e-12);
  EXPECT_NEAR(r.regions[1].x_excess, 0.5, 1e-12);
  EXPECT_NEAR(r.regions[2].x_excess, 2.5, 1e-12);
  EXPECT_TRUE(r.regions[0].x_within);
  EXPECT_FALSE(r.regions[1].x_within);
  EXPECT_EQ(r.x_within, 1);
  EXPECT_NEAR(r.regions[1].u_low(0), -1.0, 1e-12);  // -x/2 over [-2, 2]
  EXPECT_NEAR(r.regions[1].u_high(0), 1.0, 1e-12);
}

TEST(RetunedLawReport, AShiftedLawLeavesTheInputBoxByItsShift) {
  const PwaLaw law = law_with_state_bounds();
  PwaLaw tuned = law;
  tuned.regions[1].g(0) += 0.75;   // u in [-0.25, 1.75]: 0.75 beyond u_max = 1
  tuned.regions[0].F(0, 0) = 0.1;  // u = 1 + 0.1 x in [0.6, 0.8]: within
  const RetunedLawReport r = retuned_law_report(law, tuned);
  EXPECT_FALSE(r.regions[1].u_within);
  EXPECT_NEAR(r.regions[1].u_excess, 0.75, 1e-12);
  EXPECT_NEAR(r.regions[1].u_high(0), 1.75, 1e-12);
  EXPECT_TRUE(r.regions[0].u_within);
  EXPECT_NEAR(r.regions[0].u_high(0), 0.8, 1e-12);
  EXPECT_EQ(r.regions[1].dg, 0.75);
  EXPECT_EQ(r.regions[0].dF, 0.1);
  EXPECT_EQ(r.u_within, 2);
  const nlohmann::json j = to_json(r, true);
  EXPECT_EQ(j["u_within"], 2);
  EXPECT_EQ(j["per_region"].size(), 3u);
  EXPECT_EQ(j["per_region"][1]["u_within"], false);
}

TEST(RetunedLawReport, LawsOnOtherRegionsAreRefused) {
  const PwaLaw law = law_with_state_bounds();
  PwaLaw other = law;
  other.regions[2].k(0) = 3.0;
  EXPECT_THROW(retuned_law_report(law, other), InputError);
  other.regions.pop_back();
  EXPECT_THROW(retuned_law_report(law, other), InputError);
}

}  // namespace
}  // namespace plcbc
