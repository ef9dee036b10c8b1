#pragma once
#include <cstddef>
#include <map>
#include <optional>
#include <vector>

#include "mpqp/neighbours.h"
#include "mpqp/region_builder.h"
#include "mpqp/scaled_mpqp.h"

namespace plcbc {

/// The facet rule of the reference explorer, applied after the combinatorial exploration, so
/// that "Solved" means the same for both: every facet of every region lies on the box, on the
/// border of the feasible set, or is crossed into a region of the law.
enum class FacetCover : char {
  Box,         // a box row, or the step-out point lies outside the box
  Infeasible,  // the QP is infeasible just across: border of the feasible set
  Crossed,     // regions of the law cover the segment from the facet point q to the step-out
               // point p (or one holds the probe just across q)
  Uncovered,   // none of these: `across` lists the optimal sets found across, to explore
  QpFailed,    // the QP across did not converge (uncovered)
};

struct FacetReport {
  FacetCover kind = FacetCover::Box;
  std::vector<std::vector<int>> across;
};

/// The regions of a law by active set.
using RegionIndex = std::map<std::vector<int>, std::size_t>;

/// "Which part of the segment from a to b lies in the region of the law that `set` names (the
/// region of the set, or of its strong rows if it is weakly active)?" A point is a segment
/// with a == b: its part is [0, 1] if the region holds it, else empty.
struct PartQuestion {
  std::vector<int> set;
  Eigen::VectorXd a, b;
};

/// The facet rule for facet f of a region, as questions about the regions of the law asked one
/// at a time, so that the regions may be looked up where they are (in this process, or on the
/// ranks that own them): while question() is not null its answer is wanted, and answer() takes
/// it (none: the set names no region of the law) and runs the QPs up to the next question. The
/// rule, in order: covered by the textbook neighbour's region (the set with the facet's row
/// dropped or added) on the segment from the facet point q to the step-out point p
/// (step_out_point); else with the region of the QP's optimal set at p and those of the QP's
/// sets in the gaps left (SegmentFill); else a region must hold the probe q + min_facet_step
/// a_f. The optimal sets met that name no region go to the report's `across`.
class FacetCheck {
 public:
  FacetCheck(const ScaledMpqp& sp, const ThetaRegion& region, Eigen::Index facet);
  const PartQuestion* question() const { return step_ == Step::Done ? nullptr : &question_; }
  void answer(const ScaledMpqp& sp, const std::optional<SegmentPart>& part);
  const FacetReport& report() const { return report_; }

 private:
  enum class Step { Guess, AtP, Fill, Near, Done };
  void ask(Step step, const std::vector<int>& set, const Eigen::VectorXd& a,
           const Eigen::VectorXd& b);
  void probe_near(const ScaledMpqp& sp);  // the last test, or the verdict
  void finish(FacetCover kind);
  Eigen::VectorXd q_, p_, near_;
  std::vector<SegmentPart> parts_;
  std::optional<SegmentFill> fill_;
  QpAt at_p_ = QpAt::Failure;
  PartQuestion question_;
  Step step_ = Step::Done;
  FacetReport report_;
};

/// One report per facet of regions[r] (FacetCheck, the questions answered from `regions`): a
/// set that is not in `index` is looked up without its weakly active rows (classify_candidate).
std::vector<FacetReport> check_facets(const ScaledMpqp& sp,
                                      const std::vector<ThetaRegion>& regions,
                                      const RegionIndex& index, std::size_t r);

}  // namespace plcbc
