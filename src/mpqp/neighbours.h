#pragma once
#include <Eigen/Dense>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

#include "mpqp/region_builder.h"

namespace plcbc {

/// What lies across one facet of a region, seen from the step-out point p (step_out_point).
enum class CrossingKind : char {
  Box,         // a row of the parameter box: nothing to explore
  OutsideBox,  // p is outside the parameter box (the facet ends at the box)
  Infeasible,  // the QP is infeasible at p: the facet is on the border of the feasible set
  QpFailure,   // the QP at p did not converge: the facet cannot be crossed (counted, incomplete)
  Neighbour,   // `active` is optimal at p
};

struct FacetCrossing {
  CrossingKind kind = CrossingKind::Box;
  std::vector<int> active;  // Neighbour: the active set optimal at p (sorted)
  /// When the textbook guess (the region's set with the facet's row dropped or added) was not
  /// optimal at p: that guess. It can still name a region thinner than the step, lying between
  /// the facet and p, so it is explored too (empty when the guess was the neighbour).
  std::vector<int> thin_guess;
  bool has_thin_guess = false;
};

/// p = q + eps * a_f for facet f with its relative-interior point q: eps = t.facet_step,
/// capped at half of q's slack to the other facets, at least t.min_facet_step.
Eigen::VectorXd step_out_point(const ThetaRegion& region, int facet, const MpqpTolerances& t);

/// The textbook neighbour across non-box facet f: the region's active set with the facet's row
/// dropped (a multiplier's facet, RowKind::Dual) or added (a constraint's), ascending.
std::vector<int> textbook_neighbour(const ThetaRegion& region, int facet);

/// The part of the segment from q to p inside {theta : A theta <= b + containment}, as the
/// interval of t in [0, 1] with q + t (p - q) in it (lo > hi: none).
struct SegmentPart {
  double lo = 1.0, hi = 0.0;
};
SegmentPart segment_part(const ThetaRegion& region, const Eigen::VectorXd& q,
                         const Eigen::VectorXd& p, double containment);
/// The first stretch of the segment [0, 1] that no part covers, as (from, to); none if the
/// parts cover it all. Each part is widened by the containment tolerance, so two regions that
/// meet on the segment overlap there: a gap is a stretch outside every region.
std::optional<std::pair<double, double>> first_gap(std::vector<SegmentPart> parts);
inline bool covers_segment(const std::vector<SegmentPart>& parts) { return !first_gap(parts); }

/// The part of the segment in the region of the law that an active set names; none if it
/// names no region of the law.
using SegmentPartOf = std::function<std::optional<SegmentPart>(const std::vector<int>& set)>;
/// Fills the gaps of `parts` (on the segment from q to p) with the regions of the law that the
/// QP's optimal sets name at the gaps' midpoints, one gap after another, at most
/// kSegmentProbes QPs. True if the segment ends covered; false when a midpoint's set names no
/// region of the law (part_of sees that set), that region misses the midpoint, or the QP
/// there fails.
bool fill_segment(const ScaledMpqp& sp, const Eigen::VectorXd& q, const Eigen::VectorXd& p,
                  std::vector<SegmentPart>& parts, const SegmentPartOf& part_of);

/// fill_segment one question at a time, for a caller that looks the regions up elsewhere (on
/// the ranks that own them): while asking(), the part of the segment in the region that
/// asked() names is wanted, and answer() takes it (none: the set names no region).
class SegmentFill {
 public:
  SegmentFill(const ScaledMpqp& sp, const Eigen::VectorXd& q, const Eigen::VectorXd& p,
              std::vector<SegmentPart> parts);
  bool asking() const { return state_ == State::Asking; }
  bool covered() const { return state_ == State::Covered; }
  /// The set optimal at the midpoint of the first gap (asking() only).
  const std::vector<int>& asked() const { return set_; }
  void answer(const ScaledMpqp& sp, const std::optional<SegmentPart>& part);
  std::vector<SegmentPart>& parts() { return parts_; }

 private:
  enum class State { Asking, Covered, Failed };
  void next_gap(const ScaledMpqp& sp);  // the next question, or the end
  Eigen::VectorXd q_, p_;
  std::vector<SegmentPart> parts_;
  std::vector<int> set_;
  double t_ = 0.0;  // asked(): where on the segment the QP gave it
  int probes_ = 0;
  State state_ = State::Failed;
};

/// A segment from a facet point to its step-out point (1e-6) crosses few regions: a facet of
/// random_problem(1, 10, 30, 4, 1.0) (tests/mpqp/general_mpqp_random_test.cpp) has 3 on it,
/// the most met; the cap only bounds the QPs spent on a facet that is not covered.
inline constexpr int kSegmentProbes = 8;

/// One crossing per row of region.A. For a non-box facet the neighbour is the optimal active
/// set at p: the textbook guess if its KKT conditions hold there, otherwise the QP's (solve_qp)
/// active set at p (LICQ failure, degenerate facet, or a region thinner than the step between).
/// `own` (optional): the region's own maps, active_maps(sp, region.active), kept from
/// build_region so the QPs' warm starts do not factorise them again.
std::vector<FacetCrossing> cross_facets(const ScaledMpqp& sp, const ThetaRegion& region,
                                        const ActiveMaps* own = nullptr);

enum class QpAt { Optimal, Infeasible, Failure };
/// Optimal active set of the QP at theta (solve_qp).
QpAt active_set_at(const ScaledMpqp& sp, const Eigen::VectorXd& theta, std::vector<int>& active);

}  // namespace plcbc
