#pragma once
// Solves an mpQP with both explorers (MpqpAlgorithm::Reference and ::Combinatorial) and checks
// that they agree: same status, same active sets, same law F, g on each. The two share only
// the scaling, the affine KKT maps and the output step (build_region for the facets); they
// find the sets in independent ways (facet crossing with LPs and QPs vs one-row moves tested
// by a least-distance problem), so agreement is evidence for both. Used by every test of
// this folder in place of solve_mpqp.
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
  EXPECT_EQ(to_string(ref.info.status), std::string(to_string(com.info.status)));
  std::vector<std::vector<int>> a, b;
  for (const CriticalRegion& r : ref.regions) a.push_back(r.active_set);
  for (const CriticalRegion& r : com.regions) b.push_back(r.active_set);
  std::vector<std::vector<int>> only_ref, only_com;
  std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(only_ref));
  std::set_difference(b.begin(), b.end(), a.begin(), a.end(), std::back_inserter(only_com));
  for (const auto& s : only_ref) ADD_FAILURE() << "only the reference has region " << describe(s);
  for (const auto& s : only_com) ADD_FAILURE() << "only combinatorial has region " << describe(s);
  if (!only_ref.empty() || !only_com.empty()) return;
  for (std::size_t i = 0; i < ref.regions.size(); ++i) {
    const CriticalRegion &p = ref.regions[i], &q = com.regions[i];
    const double scale = 1.0 + std::max(p.F.cwiseAbs().maxCoeff(), p.g.cwiseAbs().maxCoeff());
    EXPECT_LE((p.F - q.F).cwiseAbs().maxCoeff(), kCrossCheckLaw * scale) << describe(p.active_set);
    EXPECT_LE((p.g - q.g).cwiseAbs().maxCoeff(), kCrossCheckLaw * scale) << describe(p.active_set);
  }
}

/// Solves with settings.algorithm and with the other explorer; checks they agree when the
/// comparison is meaningful (a finished exploration: not a time or region limit, and not the
/// reference's deliberately lossy search_thin_regions = false). Returns the solution of
/// settings.algorithm.
inline MpqpSolution solve_cross_checked(const MpQp& qp, const MpqpSettings& settings = {}) {
  MpqpSettings ref_s = settings, com_s = settings;
  ref_s.algorithm = MpqpAlgorithm::Reference;
  com_s.algorithm = MpqpAlgorithm::Combinatorial;
  const MpqpSolution ref = solve_mpqp(qp, ref_s);
  const MpqpSolution com = solve_mpqp(qp, com_s);
  const bool limited = ref.info.status == MpqpStatus::TimeLimit ||
                       ref.info.status == MpqpStatus::RegionLimit ||
                       com.info.status == MpqpStatus::TimeLimit ||
                       com.info.status == MpqpStatus::RegionLimit;
  if (!limited && settings.search_thin_regions) expect_same_solution(ref, com);
  return settings.algorithm == MpqpAlgorithm::Reference ? ref : com;
}

}  // namespace plcbc::testing
