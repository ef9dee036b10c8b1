#include "mpqp/neighbours.h"

#include <algorithm>
#include <utility>

#include "control/active_set_qp.h"

namespace plcbc {

namespace {

QpAt take_active_set(const QpSolution& sol, std::vector<int>& active) {
  if (sol.status == QpStatus::Infeasible) return QpAt::Infeasible;
  if (sol.status != QpStatus::Optimal) return QpAt::Failure;
  active = sol.active;
  std::sort(active.begin(), active.end());
  return QpAt::Optimal;
}

// The QP at a step-out point p of `reg`, started from the region's own active set: p is just
// past one facet, so the region's minimiser there, with its multipliers (still >= 0 beyond a
// primal facet), is an iterate of Goldfarb-Idnani, which then only adds the rows it violates
// and drops what they displace, instead of rebuilding the active set from the unconstrained
// minimiser (mass_spring_2m_n4: 45,584 -> 8,892 iterations). Beyond a dual facet a multiplier
// is negative and solve_from starts cold.
QpAt active_set_near(const ScaledMpqp& sp, const ThetaRegion& reg, const ActiveMaps* maps,
                     const Eigen::VectorXd& p, std::vector<int>& active) {
  if (!sp.qp) return active_set_at(sp, p, active);
  const KktPoint own = maps != nullptr ? kkt_at(sp, *maps, p) : kkt_at(sp, reg.active, p);
  if (!own.independent) return active_set_at(sp, p, active);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(sp.n_vars());
  return take_active_set(sp.qp->solve_from(zero, sp.w + sp.S * p, reg.active, own.z, own.lambda),
                         active);
}

}  // namespace

QpAt active_set_at(const ScaledMpqp& sp, const Eigen::VectorXd& theta, std::vector<int>& active) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(sp.n_vars());
  const Eigen::VectorXd rhs = sp.w + sp.S * theta;
  return take_active_set(sp.qp ? sp.qp->solve(zero, rhs) : solve_qp(sp.H, zero, sp.G, rhs), active);
}

Eigen::VectorXd step_out_point(const ThetaRegion& reg, int f, const MpqpTolerances& t) {
  const Eigen::VectorXd& q = reg.facet_points[static_cast<std::size_t>(f)];
  const Eigen::VectorXd slack = reg.b - reg.A * q;
  double min_slack = t.facet_step * 2.0;  // no cap unless a slack is smaller
  for (Eigen::Index j = 0; j < reg.A.rows(); ++j) {
    if (j != f) min_slack = std::min(min_slack, slack[j]);
  }
  const double eps = std::max(std::min(t.facet_step, 0.5 * min_slack), t.min_facet_step);
  return q + eps * reg.A.row(f).transpose();
}

std::vector<int> textbook_neighbour(const ThetaRegion& reg, int f) {
  const RowTag tag = reg.tags[static_cast<std::size_t>(f)];
  std::vector<int> set = reg.active;
  if (tag.kind == RowKind::Dual)
    set.erase(std::find(set.begin(), set.end(), tag.index));
  else
    set.insert(std::upper_bound(set.begin(), set.end(), tag.index), tag.index);
  return set;
}

SegmentPart segment_part(const ThetaRegion& region, const Eigen::VectorXd& q,
                         const Eigen::VectorXd& p, double containment) {
  const Eigen::VectorXd at_q = region.A * q - region.b;
  const Eigen::VectorXd rate = region.A * (p - q);  // row values at t: at_q + t rate
  SegmentPart part{0.0, 1.0};
  for (Eigen::Index i = 0; i < at_q.size(); ++i) {
    const double room = containment - at_q[i];  // t rate_i <= room
    if (rate[i] > 0.0) {
      part.hi = std::min(part.hi, room / rate[i]);
    } else if (rate[i] < 0.0) {
      part.lo = std::max(part.lo, room / rate[i]);
    } else if (room < 0.0) {
      return SegmentPart{};
    }
  }
  return part;
}

std::optional<std::pair<double, double>> first_gap(std::vector<SegmentPart> parts) {
  std::sort(parts.begin(), parts.end(),
            [](const SegmentPart& a, const SegmentPart& b) { return a.lo < b.lo; });
  double reached = 0.0;  // [0, reached] is covered (once a part starts at 0)
  for (const SegmentPart& s : parts) {
    if (s.lo > s.hi) continue;
    if (s.lo > reached) return std::make_pair(reached, s.lo);
    reached = std::max(reached, s.hi);
    if (reached >= 1.0) return std::nullopt;
  }
  return std::make_pair(reached, 1.0);
}

SegmentFill::SegmentFill(const ScaledMpqp& sp, const Eigen::VectorXd& q, const Eigen::VectorXd& p,
                         std::vector<SegmentPart> parts)
    : q_(q), p_(p), parts_(std::move(parts)) {
  next_gap(sp);
}

void SegmentFill::next_gap(const ScaledMpqp& sp) {
  const auto gap = first_gap(parts_);
  if (!gap) {
    state_ = State::Covered;
    return;
  }
  state_ = State::Failed;
  if (probes_ == kSegmentProbes) return;
  ++probes_;
  t_ = 0.5 * (gap->first + gap->second);
  set_.clear();
  if (active_set_at(sp, q_ + t_ * (p_ - q_), set_) == QpAt::Optimal) state_ = State::Asking;
}

void SegmentFill::answer(const ScaledMpqp& sp, const std::optional<SegmentPart>& part) {
  state_ = State::Failed;
  if (!part || part->lo > t_ || part->hi < t_) return;
  parts_.push_back(*part);
  next_gap(sp);
}

bool fill_segment(const ScaledMpqp& sp, const Eigen::VectorXd& q, const Eigen::VectorXd& p,
                  std::vector<SegmentPart>& parts, const SegmentPartOf& part_of) {
  SegmentFill fill(sp, q, p, std::move(parts));
  while (fill.asking()) fill.answer(sp, part_of(fill.asked()));
  parts = std::move(fill.parts());
  return fill.covered();
}

std::vector<FacetCrossing> cross_facets(const ScaledMpqp& sp, const ThetaRegion& reg,
                                        const ActiveMaps* own) {
  const Eigen::Index nf = reg.A.rows();
  std::vector<FacetCrossing> out(static_cast<std::size_t>(nf));
  for (Eigen::Index f = 0; f < nf; ++f) {
    FacetCrossing& c = out[static_cast<std::size_t>(f)];
    const RowTag tag = reg.tags[static_cast<std::size_t>(f)];
    if (tag.kind == RowKind::Box) continue;  // kind Box
    const Eigen::VectorXd p = step_out_point(reg, static_cast<int>(f), sp.tol);
    if (p.cwiseAbs().maxCoeff() > 1.0) {
      c.kind = CrossingKind::OutsideBox;
      continue;
    }
    std::vector<int> guess = textbook_neighbour(reg, static_cast<int>(f));
    if (kkt_at(sp, guess, p).optimal) {
      c.kind = CrossingKind::Neighbour;
      c.active = std::move(guess);
      continue;
    }
    switch (active_set_near(sp, reg, own, p, c.active)) {
      case QpAt::Optimal:
        c.kind = CrossingKind::Neighbour;
        break;
      case QpAt::Infeasible:
        c.kind = CrossingKind::Infeasible;
        break;
      case QpAt::Failure:
        c.kind = CrossingKind::QpFailure;
        break;
    }
    c.thin_guess = std::move(guess);
    c.has_thin_guess = true;
  }
  return out;
}

}  // namespace plcbc
