#pragma once
// Solves an mpQP with every explorer (MpqpAlgorithm::Reference, ::FacetLdp, ::Combinatorial)
// and checks that each agrees with the reference: same status, same active sets, same law F, g
// on each. Reference and Combinatorial share only the scaling, the affine KKT maps and the
// output step (build_region); they find the sets in independent ways (facet crossing with LPs
// and QPs vs one-row moves tested by a least-distance problem), so agreement is evidence for
// both. FacetLdp is the reference's exploration with its LP facet test replaced by an LDP.
// Used by every test of this folder in place of solve_mpqp.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "mpqp/mpqp_solver.h"

namespace plcbc::testing {

/// F, g of the same active set computed by the two explorers agree to this (absolute, plus
/// relative to the entry): both come from the same KKT formula evaluated in floating point.
inline constexpr double kCrossCheckLaw = 1e-9;

inline std::string describe(const std::vector<int>& a) {
  std::string s = "{";
  for (int i : a) s += std::to_string(i) + " ";
  return s + "}";
}

/// The two solutions agree (status, sets, law).
inline void expect_same_solution(const MpqpSolution& ref, const MpqpSolution& com) {
  SCOPED_TRACE(std::string("reference vs ") + to_string(com.info.algorithm));
  EXPECT_EQ(to_string(ref.info.status), std::string(to_string(com.info.status)));
  std::vector<std::vector<int>> a, b;
  for (const CriticalRegion& r : ref.regions) a.push_back(r.active_set);
  for (const CriticalRegion& r : com.regions) b.push_back(r.active_set);
  std::vector<std::vector<int>> only_ref, only_com;
  std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(only_ref));
  std::set_difference(b.begin(), b.end(), a.begin(), a.end(), std::back_inserter(only_com));
  for (const auto& s : only_ref) ADD_FAILURE() << "only the reference has region " << describe(s);
  for (const auto& s : only_com) ADD_FAILURE() << "only the other has region " << describe(s);
  if (!only_ref.empty() || !only_com.empty()) return;
  for (std::size_t i = 0; i < ref.regions.size(); ++i) {
    const CriticalRegion &p = ref.regions[i], &q = com.regions[i];
    const double scale = 1.0 + std::max(p.F.cwiseAbs().maxCoeff(), p.g.cwiseAbs().maxCoeff());
    EXPECT_LE((p.F - q.F).cwiseAbs().maxCoeff(), kCrossCheckLaw * scale) << describe(p.active_set);
    EXPECT_LE((p.g - q.g).cwiseAbs().maxCoeff(), kCrossCheckLaw * scale) << describe(p.active_set);
  }
}

/// Solves with every algorithm; checks each against the reference when the comparison is
/// meaningful (a finished exploration: not a time or region limit, and not the reference's
/// deliberately lossy search_thin_regions = false). Returns the solution of settings.algorithm.
inline MpqpSolution solve_cross_checked(const MpQp& qp, const MpqpSettings& settings = {}) {
  MpqpSolution out;
  MpqpSettings s = settings;
  s.algorithm = MpqpAlgorithm::Reference;
  const MpqpSolution ref = solve_mpqp(qp, s);
  auto limited = [](const MpqpSolution& x) {
    return x.info.status == MpqpStatus::TimeLimit || x.info.status == MpqpStatus::RegionLimit;
  };
  for (MpqpAlgorithm a : {MpqpAlgorithm::Reference, MpqpAlgorithm::FacetLdp,
                          MpqpAlgorithm::Combinatorial}) {
    s.algorithm = a;
    MpqpSolution x = a == MpqpAlgorithm::Reference ? ref : solve_mpqp(qp, s);
    if (a != MpqpAlgorithm::Reference && !limited(ref) && !limited(x) &&
        settings.search_thin_regions) {
      expect_same_solution(ref, x);
    }
    if (a == settings.algorithm) out = std::move(x);
  }
  return out;
}

}  // namespace plcbc::testing
