// Random strictly convex general mpQPs (seeded). Up to 6 variables, 20 constraints and 3
// parameters the law has exactly the regions of the brute-force oracle (brute_force_oracle.h,
// no code shared with the solver; at 10 variables and 30 constraints its enumeration of the
// faces of the (z, theta) polytope takes minutes). At 10 variables, 30 constraints and 4
// parameters: every active set the online QP finds at 5000 samples is a region of the law, no
// holes or overlaps, and the KKT certificate proves every region optimal. All three explorers
// agree everywhere (cross_check.h). The facet check where a facet is shared by several regions
// across: a complete law is solved, a law with a region left out or shrunk is not.
#include <gtest/gtest.h>

#include <set>
#include <tuple>

#include "brute_force_oracle.h"
#include "control/mpqp_problem.h"
#include "cross_check.h"
#include "mpqp/cover_check.h"
#include "mpqp/scaled_mpqp.h"
#include "pwa/kkt_certificate.h"
#include "random_mpqp_problem.h"
#include "sampling_check.h"

namespace plcbc {
namespace {

using testing::random_problem;

std::set<std::vector<int>> law_sets(const MpqpSolution& sol) {
  std::set<std::vector<int>> s;
  for (const CriticalRegion& r : sol.regions) s.insert(r.active_set);
  return s;
}

using Case = std::tuple<int, int, int, unsigned>;  // variables, constraints, parameters, seed

class RandomGeneralMpqp : public ::testing::TestWithParam<Case> {};

TEST_P(RandomGeneralMpqp, LawHasExactlyTheOracleRegions) {
  const auto [nz, m, nt, seed] = GetParam();
  const MpQp qp = to_mpqp(random_problem(seed, nz, m, nt, 1.0));
  MpqpSettings s;
  s.threads = 1;
  const MpqpSolution sol = testing::solve_cross_checked(qp, s);
  ASSERT_EQ(sol.info.status, MpqpStatus::Solved);
  const testing::OracleResult oracle = testing::brute_force_regions(qp, qp.n_vars(), 1e-12);
  std::set<std::vector<int>> oracle_sets;
  for (const testing::OracleRegion& r : oracle.regions) oracle_sets.insert(r.active_set);
  EXPECT_GT(oracle_sets.size(), 1u);
  EXPECT_EQ(law_sets(sol), oracle_sets);
  const testing::SampleReport rep = testing::sample_check(qp, sol, 2000, 77 + seed);
  EXPECT_EQ(rep.holes, 0);
  EXPECT_EQ(rep.overlaps, 0);
  EXPECT_LT(rep.max_law_error, 1e-8);
}

INSTANTIATE_TEST_SUITE_P(Small, RandomGeneralMpqp,
                         ::testing::Values(Case{4, 12, 2, 1}, Case{4, 12, 2, 2}, Case{4, 12, 2, 3},
                                           Case{6, 20, 3, 1}, Case{6, 20, 3, 2}));

class LargeRandomGeneralMpqp : public ::testing::TestWithParam<unsigned> {};

TEST_P(LargeRandomGeneralMpqp, EverySampledActiveSetIsARegionAndEveryRegionIsProven) {
  const unsigned seed = GetParam();
  const MpqpProblem p = random_problem(seed, 10, 30, 4, 3.0);
  const MpQp qp = to_mpqp(p);
  MpqpSettings s;
  s.threads = 1;
  const MpqpSolution sol = testing::solve_cross_checked(qp, s);
  ASSERT_EQ(sol.info.status, MpqpStatus::Solved);
  ASSERT_GT(sol.regions.size(), 20u);
  const testing::SampleReport rep = testing::sample_check(qp, sol, 5000, 91 + seed);
  EXPECT_GT(rep.feasible, 4000);
  EXPECT_EQ(rep.holes, 0);
  EXPECT_EQ(rep.overlaps, 0);
  EXPECT_LT(rep.max_law_error, 1e-8);
  EXPECT_GT(rep.qp_active_sets.size(), 20u);
  for (const std::vector<int>& a : testing::missing_active_sets(sol, rep))
    ADD_FAILURE() << "the online QP's active set " << testing::describe(a)
                  << " is no region of the law";
  const KktCertificate k = certify_kkt(PwaLaw{ParametricProblem(p), sol.regions, sol.info});
  EXPECT_TRUE(k.passed()) << k.failed_regions << " regions fail";
}

INSTANTIATE_TEST_SUITE_P(TenByThirty, LargeRandomGeneralMpqp, ::testing::Values(1u, 2u, 3u, 4u));

TEST(RandomGeneralMpqpFacets, FacetsSharedByTwoNeighboursAreCrossed) {
  // random_problem(1, 10, 30, 4, 1.0): a facet of region {0 1 8 10 11 16 19 21} (row 26 becomes
  // tight) is shared by two regions across: {0 1 8 10 11 16 19 21 26} holds the facet's point q
  // and ends 5e-9 beyond it, {0 1 8 11 16 19 21 26} holds the step-out point p 1e-6 beyond. No
  // one region holds both, and the probe 1e-9 across q gets the region's own set from the QP;
  // the two regions together cover the segment from q to p. The 2,262 regions are exactly the
  // active sets of PPOPT's graph algorithm on this problem (bench/ppopt_compare.py, case
  // random:10:30:4:1.0:1; the brute-force oracle takes too long at this size).
  const MpqpProblem p = random_problem(1, 10, 30, 4, 1.0);
  const MpQp qp = to_mpqp(p);
  MpqpSettings s;
  s.threads = 1;
  const MpqpSolution sol = testing::solve_cross_checked(qp, s);
  EXPECT_EQ(sol.info.status, MpqpStatus::Solved);
  EXPECT_EQ(sol.info.facets_uncovered, 0u);
  EXPECT_EQ(sol.regions.size(), 2262u);
  const testing::SampleReport rep = testing::sample_check(qp, sol, 5000, 92);
  EXPECT_EQ(rep.holes, 0);
  EXPECT_EQ(rep.overlaps, 0);
  EXPECT_LT(rep.max_law_error, 1e-8);
  for (const std::vector<int>& a : testing::missing_active_sets(sol, rep))
    ADD_FAILURE() << "the online QP's active set " << testing::describe(a)
                  << " is no region of the law";
}

TEST(RandomGeneralMpqpFacets, FacetCheckSeesEveryRegionRemovedFromACompleteLaw) {
  // random_problem(2, 6, 20, 3, 1.0): 143 regions, exactly the oracle's (above), with facets
  // shared by two regions across. The facet rule of the combinatorial explorer (cover_check.h)
  // on the complete law: every facet crossed or on the border. With any one region left out,
  // or shrunk so that a gap of 1e-8 surrounds it, some facet must be uncovered: regions
  // meeting between q and p count only if they do meet.
  const MpQp qp = to_mpqp(random_problem(2, 6, 20, 3, 1.0));
  MpqpSettings s;
  s.threads = 1;
  s.algorithm = MpqpAlgorithm::Combinatorial;
  const MpqpSolution sol = solve_mpqp(qp, s);
  ASSERT_EQ(sol.info.status, MpqpStatus::Solved);
  ASSERT_EQ(sol.regions.size(), 143u);
  const ScaledMpqp sp = scale_mpqp(qp);
  std::vector<int> scaled_row(static_cast<std::size_t>(qp.G.rows()), -1);
  for (std::size_t r = 0; r < sp.original_rows.size(); ++r) {
    for (int orig : sp.original_rows[r])
      scaled_row[static_cast<std::size_t>(orig)] = static_cast<int>(r);
  }
  std::vector<ThetaRegion> all;
  for (const CriticalRegion& r : sol.regions) {
    std::vector<int> set;
    for (int orig : r.active_set) set.push_back(scaled_row[static_cast<std::size_t>(orig)]);
    std::sort(set.begin(), set.end());
    set.erase(std::unique(set.begin(), set.end()), set.end());
    BuildResult b = build_region(sp, set, lp::RedundancyTest::Ldp);
    ASSERT_EQ(b.status, BuildStatus::Ok) << testing::describe(r.active_set);
    all.push_back(std::move(b.region));
  }
  // Uncovered facets of the law `all` with region `changed` removed or shrunk by `shrink` on
  // every row (a gap that wide around it, its set still in the law).
  auto uncovered = [&](std::size_t changed, bool remove, double shrink) {
    std::vector<ThetaRegion> law;
    RegionIndex index;
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (i == changed && remove) continue;
      index.emplace(all[i].active, law.size());
      law.push_back(all[i]);
      if (i == changed) law.back().b.array() -= shrink;
    }
    std::size_t n = 0;
    for (std::size_t r = 0; r < law.size(); ++r) {
      for (const FacetReport& rep : check_facets(sp, law, index, r)) {
        n += rep.kind == FacetCover::Uncovered || rep.kind == FacetCover::QpFailed;
      }
    }
    return n;
  };
  EXPECT_EQ(uncovered(all.size(), false, 0.0), 0u);  // the complete law
  for (std::size_t i = 0; i < all.size(); ++i) {
    const std::string set = testing::describe(sol.regions[i].active_set);
    EXPECT_GT(uncovered(i, true, 0.0), 0u) << "without " << set;
    // 1e-8 in theta: 10 x the containment tolerance, far below the step across (1e-6).
    EXPECT_GT(uncovered(i, false, 1e-8), 0u) << "with a gap of 1e-8 around " << set;
  }
}

}  // namespace
}  // namespace plcbc
