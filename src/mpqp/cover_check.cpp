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

}  // namespace

FacetCheck::FacetCheck(const ScaledMpqp& sp, const ThetaRegion& reg, Eigen::Index f) {
  if (reg.tags[static_cast<std::size_t>(f)].kind == RowKind::Box) return;  // Box
  p_ = step_out_point(reg, static_cast<int>(f), sp.tol);
  if (p_.cwiseAbs().maxCoeff() > 1.0) return;  // Box: the facet ends at the box
  q_ = reg.facet_points[static_cast<std::size_t>(f)];
  near_ = q_ + sp.tol.min_facet_step * reg.A.row(f).transpose();
  ask(Step::Guess, textbook_neighbour(reg, static_cast<int>(f)), q_, p_);
}

void FacetCheck::ask(Step step, const std::vector<int>& set, const Eigen::VectorXd& a,
                     const Eigen::VectorXd& b) {
  step_ = step;
  question_.set = set;
  question_.a = a;
  question_.b = b;
}

void FacetCheck::finish(FacetCover kind) {
  report_.kind = kind;
  step_ = Step::Done;
}

void FacetCheck::answer(const ScaledMpqp& sp, const std::optional<SegmentPart>& part) {
  switch (step_) {
    case Step::Guess: {  // the textbook neighbour's region alone
      if (part) parts_.push_back(*part);
      if (covers_segment(parts_)) return finish(FacetCover::Crossed);
      std::vector<int> at_p;
      at_p_ = active_set_at(sp, p_, at_p);
      if (at_p_ == QpAt::Infeasible) return finish(FacetCover::Infeasible);
      if (at_p_ == QpAt::Failure) return probe_near(sp);
      return ask(Step::AtP, at_p, q_, p_);
    }
    case Step::AtP:  // with the region of the QP's set at p, then those in the gaps between
      if (part) {
        parts_.push_back(*part);
      } else {
        report_.across.push_back(question_.set);
      }
      fill_.emplace(sp, q_, p_, std::move(parts_));
      break;
    case Step::Fill:
      if (!part) report_.across.push_back(question_.set);
      fill_->answer(sp, part);
      break;
    case Step::Near:  // a region thinner than the step may lie between q and p
      if (part && part->lo <= part->hi) return finish(FacetCover::Crossed);
      if (!part) report_.across.push_back(question_.set);
      return finish(FacetCover::Uncovered);
    case Step::Done:
      return;
  }
  if (fill_->covered()) return finish(FacetCover::Crossed);
  if (fill_->asking()) return ask(Step::Fill, fill_->asked(), q_, p_);
  probe_near(sp);
}

void FacetCheck::probe_near(const ScaledMpqp& sp) {
  std::vector<int> at_near;
  const QpAt qn = active_set_at(sp, near_, at_near);
  if (qn == QpAt::Optimal) return ask(Step::Near, at_near, near_, near_);
  finish(at_p_ == QpAt::Failure ? FacetCover::QpFailed : FacetCover::Uncovered);
}

std::vector<FacetReport> check_facets(const ScaledMpqp& sp,
                                      const std::vector<ThetaRegion>& regions,
                                      const RegionIndex& index, std::size_t r) {
  const ThetaRegion& reg = regions[r];
  std::vector<FacetReport> out(static_cast<std::size_t>(reg.A.rows()));
  for (Eigen::Index f = 0; f < reg.A.rows(); ++f) {
    FacetCheck check(sp, reg, f);
    while (const PartQuestion* q = check.question()) {
      const ThetaRegion* t = region_of(sp, regions, index, q->set);
      check.answer(sp,
                   t ? std::optional<SegmentPart>(segment_part(*t, q->a, q->b, sp.tol.containment))
                     : std::nullopt);
    }
    out[static_cast<std::size_t>(f)] = check.report();
  }
  return out;
}

}  // namespace plcbc
