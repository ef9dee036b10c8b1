#include "mpqp/cover_check.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "mpqp/combinatorial_explorer.h"
#include "mpqp/neighbours.h"

namespace plcbc {
namespace {

// The region named `set` (or, for a weakly active set, by its strong rows); null if none.
const ThetaRegion* region_of(const ScaledMpqp& sp, const std::vector<ThetaRegion>& regions,
                             const RegionIndex& index, const std::vector<int>& set) {
  auto it = index.find(set);
  if (it == index.end()) {
    const Candidate c = classify_candidate(sp, set);
    if (c.kind != CandidateKind::Redirect) return nullptr;
    it = index.find(c.strong);
    if (it == index.end()) return nullptr;
  }
  return &regions[it->second];
}

// Appends the part of the segment [q, p] in the region named `set`; false if it names none.
bool add_part(const ScaledMpqp& sp, const std::vector<ThetaRegion>& regions,
              const RegionIndex& index, const std::vector<int>& set, const Eigen::VectorXd& q,
              const Eigen::VectorXd& p, std::vector<SegmentPart>& parts) {
  const ThetaRegion* t = region_of(sp, regions, index, set);
  if (t == nullptr) return false;
  parts.push_back(segment_part(*t, q, p, sp.tol.containment));
  return true;
}

}  // namespace

std::vector<FacetReport> check_facets(const ScaledMpqp& sp,
                                      const std::vector<ThetaRegion>& regions,
                                      const RegionIndex& index, std::size_t r) {
  const ThetaRegion& reg = regions[r];
  std::vector<FacetReport> out(static_cast<std::size_t>(reg.A.rows()));
  for (Eigen::Index f = 0; f < reg.A.rows(); ++f) {
    FacetReport& rep = out[static_cast<std::size_t>(f)];
    const RowTag tag = reg.tags[static_cast<std::size_t>(f)];
    if (tag.kind == RowKind::Box) continue;  // Box
    const Eigen::VectorXd p = step_out_point(reg, static_cast<int>(f), sp.tol);
    if (p.cwiseAbs().maxCoeff() > 1.0) continue;  // Box: the facet ends at the box
    const Eigen::VectorXd& q = reg.facet_points[static_cast<std::size_t>(f)];
    const std::vector<int> guess = textbook_neighbour(reg, static_cast<int>(f));
    rep.kind = FacetCover::Crossed;
    // Crossed when regions of the law cover the segment from q to p: the textbook neighbour's
    // alone, or with that of the QP's set at p, or with those of the QP's sets in the gaps
    // between (a facet shared by two or more regions across).
    std::vector<SegmentPart> parts;
    add_part(sp, regions, index, guess, q, p, parts);
    if (covers_segment(parts)) continue;
    std::vector<int> at_p;
    const QpAt qp = active_set_at(sp, p, at_p);
    if (qp == QpAt::Infeasible) {
      rep.kind = FacetCover::Infeasible;
      continue;
    }
    if (qp == QpAt::Optimal && !add_part(sp, regions, index, at_p, q, p, parts)) {
      rep.across.push_back(at_p);
    }
    // Sets that name no region of the law go to `across` (explored in turn).
    const SegmentPartOf part_of = [&](const std::vector<int>& set) -> std::optional<SegmentPart> {
      const ThetaRegion* t = region_of(sp, regions, index, set);
      if (t == nullptr) {
        rep.across.push_back(set);
        return std::nullopt;
      }
      return segment_part(*t, q, p, sp.tol.containment);
    };
    if (qp == QpAt::Optimal && fill_segment(sp, q, p, parts, part_of)) continue;
    // A region thinner than the step may lie between q and p: probe just across q.
    const Eigen::VectorXd near = q + sp.tol.min_facet_step * reg.A.row(f).transpose();
    std::vector<int> at_near;
    const QpAt qn = active_set_at(sp, near, at_near);
    if (qn == QpAt::Optimal) {
      const ThetaRegion* t = region_of(sp, regions, index, at_near);
      if (t != nullptr && (t->A * near - t->b).maxCoeff() <= sp.tol.containment) continue;
      if (t == nullptr) rep.across.push_back(at_near);
    }
    rep.kind = qp == QpAt::Failure && qn != QpAt::Optimal ? FacetCover::QpFailed
                                                          : FacetCover::Uncovered;
  }
  return out;
}

}  // namespace plcbc
