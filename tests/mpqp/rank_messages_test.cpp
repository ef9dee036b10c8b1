#include "mpqp/rank_messages.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "control/condense.h"
#include "control/problem_yaml.h"
#include "mpqp/mpqp_solver.h"
#include "mpqp/sets_hash.h"

namespace {

plcbc::MpQp double_integrator() {
  return plcbc::condense(
      plcbc::load_problem(std::string(PLCBC_SOURCE_DIR) + "/configs/double_integrator_n5.yaml"));
}

TEST(RankMessages, TheProblemComesBackBitForBit) {
  const plcbc::MpQp qp = double_integrator();
  const plcbc::MpQp back = plcbc::read_mpqp(plcbc::write_mpqp(qp));
  EXPECT_EQ(back.H, qp.H);
  EXPECT_EQ(back.F, qp.F);
  EXPECT_EQ(back.f, qp.f);
  EXPECT_EQ(back.Y, qp.Y);
  EXPECT_EQ(back.G, qp.G);
  EXPECT_EQ(back.W, qp.W);
  EXPECT_EQ(back.E, qp.E);
  EXPECT_EQ(back.theta_min, qp.theta_min);
  EXPECT_EQ(back.theta_max, qp.theta_max);
  EXPECT_EQ(back.nx, qp.nx);
  EXPECT_EQ(back.nu, qp.nu);
  EXPECT_EQ(back.horizon, qp.horizon);
  ASSERT_EQ(back.row_origin.size(), qp.row_origin.size());
  for (std::size_t i = 0; i < qp.row_origin.size(); ++i) {
    EXPECT_EQ(back.row_origin[i].kind, qp.row_origin[i].kind);
    EXPECT_EQ(back.row_origin[i].step, qp.row_origin[i].step);
    EXPECT_EQ(back.row_origin[i].component, qp.row_origin[i].component);
  }
}

TEST(RankMessages, TheRegionsComeBackBitForBitAndInOrder) {
  const plcbc::MpqpSolution sol = plcbc::solve_mpqp(double_integrator());
  ASSERT_EQ(sol.regions.size(), 21u);
  std::string bytes;
  for (const plcbc::CriticalRegion& r : sol.regions) plcbc::append_region(bytes, r);
  std::vector<plcbc::CriticalRegion> back;
  plcbc::read_regions(bytes, back);
  ASSERT_EQ(back.size(), sol.regions.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back[i].H, sol.regions[i].H);
    EXPECT_EQ(back[i].k, sol.regions[i].k);
    EXPECT_EQ(back[i].F, sol.regions[i].F);
    EXPECT_EQ(back[i].g, sol.regions[i].g);
    EXPECT_EQ(back[i].active_set, sol.regions[i].active_set);
    EXPECT_EQ(back[i].chebyshev_center, sol.regions[i].chebyshev_center);
    EXPECT_EQ(back[i].chebyshev_radius, sol.regions[i].chebyshev_radius);
  }
  EXPECT_EQ(plcbc::sets_hash(back), sol.info.sets_hash);
}

TEST(RankMessages, ATruncatedMessageThrowsInsteadOfReadingPastItsEnd) {
  std::string problem = plcbc::write_mpqp(double_integrator());
  problem.pop_back();
  EXPECT_THROW(plcbc::read_mpqp(problem), std::runtime_error);
  EXPECT_THROW(plcbc::read_mpqp(problem + "xx"), std::runtime_error);  // trailing bytes
  const plcbc::MpqpSolution sol = plcbc::solve_mpqp(double_integrator());
  std::string regions;
  plcbc::append_region(regions, sol.regions.front());
  regions.resize(regions.size() - 3);
  std::vector<plcbc::CriticalRegion> out;
  EXPECT_THROW(plcbc::read_regions(regions, out), std::runtime_error);
}

TEST(SetsHash, DependsOnTheSetsAndTheirOrder) {
  std::vector<plcbc::CriticalRegion> a(2);
  a[0].active_set = {1};
  a[1].active_set = {2};
  std::vector<plcbc::CriticalRegion> b = a;
  EXPECT_EQ(plcbc::sets_hash(a), plcbc::sets_hash(b));
  std::swap(b[0], b[1]);
  EXPECT_NE(plcbc::sets_hash(a), plcbc::sets_hash(b));
  b[0].active_set = {1, 2};  // {1,2},{1} differs from {1},{2}: a separator per region
  b[1].active_set = {};
  EXPECT_NE(plcbc::sets_hash(a), plcbc::sets_hash(b));
}

}  // namespace
