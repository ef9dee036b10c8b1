// Jumps of a law across shared facets, on the hand-built separable laws (synthetic_laws.h): the
// exact MPC law is continuous (every jump 0), and a retuned region's jump follows by hand.
#include "pwa/facet_jumps.h"

#include <gtest/gtest.h>

#include "pwa/synthetic_laws.h"

namespace plcbc {
namespace {

TEST(FacetJumps, TheExactLawIsContinuousAcrossEverySharedFacet) {
  const FacetJumps j = facet_jumps(synthetic::separable_law(2));
  // A 3 x 3 grid of boxes: 6 horizontal and 6 vertical neighbours.
  EXPECT_EQ(j.pairs.size(), 12u);
  EXPECT_LE(j.max_jump, 1e-9);
  EXPECT_EQ(j.lp_failures, 0);
}

// The centre box [-2, 2]^2 (region 4) with u0 = -x0/2 + 0.5 x1 instead of -x0/2. Across x0 = 2
// (u0 = -1 beyond) the jump is |(-1 + 0.5 x1) - (-1)| <= 1 at x1 = +-2; across x0 = -2 (u0 = 1)
// the same; across x1 = +-2 (u0 = -x0/2 there) it is |0.5 x1| = 1. u1 is unchanged.
TEST(FacetJumps, ARetunedRegionJumpsByWhatItsLawAddsOnTheFacet) {
  PwaLaw law = synthetic::separable_law(2);
  law.regions[4].F(0, 1) = 0.5;
  const FacetJumps j = facet_jumps(law);
  ASSERT_EQ(j.pairs.size(), 12u);
  int touching = 0;
  for (const FacetJump& p : j.pairs) {
    const bool with_centre = p.region == 4 || p.neighbour == 4;
    EXPECT_NEAR(p.jump, with_centre ? 1.0 : 0.0, 1e-9) << p.region << "-" << p.neighbour;
    EXPECT_LT(p.region, p.neighbour);
    touching += with_centre;
  }
  EXPECT_EQ(touching, 4);
  EXPECT_NEAR(j.max_jump, 1.0, 1e-9);
}

}  // namespace
}  // namespace plcbc
