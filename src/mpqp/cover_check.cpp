#include "mpqp/cover_check.h"

#include <algorithm>

#include "mpqp/combinatorial_explorer.h"
#include "mpqp/neighbours.h"

namespace plcbc {
namespace {

// True if the region named `set` (or, for a weakly active set, by its strong rows) holds
// every point of `xs`.
bool holds(const ScaledMpqp& sp, const std::vector<ThetaRegion>& regions,
           const RegionIndex& index, const std::vector<int>& set,
           std::initializer_list<const Eigen::VectorXd*> xs) {
  auto it = index.find(set);
  if (it == index.end()) {
    const Candidate c = classify_candidate(sp, set);
    if (c.kind != CandidateKind::Redirect) return false;
    it = index.find(c.strong);
    if (it == index.end()) return false;
  }
  const ThetaRegion& t = regions[it->second];
  for (const Eigen::VectorXd* x : xs) {
    if ((t.A * *x - t.b).maxCoeff() > sp.tol.containment) return false;
  }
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
    std::vector<int> guess = reg.active;
    if (tag.kind == RowKind::Dual) {
      guess.erase(std::find(guess.begin(), guess.end(), tag.index));
    } else {
      guess.insert(std::upper_bound(guess.begin(), guess.end(), tag.index), tag.index);
    }
    rep.kind = FacetCover::Crossed;
    if (holds(sp, regions, index, guess, {&p, &q})) continue;
    std::vector<int> at_p;
    const QpAt qp = active_set_at(sp, p, at_p);
    if (qp == QpAt::Infeasible) {
      rep.kind = FacetCover::Infeasible;
      continue;
    }
    if (qp == QpAt::Optimal && holds(sp, regions, index, at_p, {&p, &q})) continue;
    if (qp == QpAt::Optimal) rep.across.push_back(at_p);
    // A region thinner than the step may lie between q and p: probe just across q.
    const Eigen::VectorXd near = q + sp.tol.min_facet_step * reg.A.row(f).transpose();
    std::vector<int> at_near;
    const QpAt qn = active_set_at(sp, near, at_near);
    if (qn == QpAt::Optimal && holds(sp, regions, index, at_near, {&near})) continue;
    if (qn == QpAt::Optimal) rep.across.push_back(at_near);
    rep.kind = qp == QpAt::Failure && qn != QpAt::Optimal ? FacetCover::QpFailed
                                                          : FacetCover::Uncovered;
  }
  return out;
}

}  // namespace plcbc
