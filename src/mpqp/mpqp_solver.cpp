#include "mpqp/mpqp_solver.h"

#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <utility>

#include "common/errors.h"
#include "common/peak_rss.h"
#include "common/tolerances.h"
#include "mpqp/combinatorial_explorer.h"
#include "mpqp/cover_check.h"
#include "mpqp/distributed_cover_check.h"
#include "mpqp/lp.h"
#include "mpqp/neighbours.h"
#include "mpqp/polytope.h"
#include "mpqp/rank_group.h"
#include "mpqp/rank_messages.h"
#include "mpqp/region_builder.h"
#include "mpqp/scaled_mpqp.h"
#include "mpqp/sets_hash.h"

namespace plcbc {

const char* to_string(MpqpStatus s) {
  switch (s) {
    case MpqpStatus::Solved:
      return "solved";
    case MpqpStatus::Incomplete:
      return "incomplete";
    case MpqpStatus::TimeLimit:
      return "time limit";
    case MpqpStatus::RegionLimit:
      return "region limit";
    case MpqpStatus::EmptyParameterSet:
      return "empty parameter set";
    case MpqpStatus::Infeasible:
      return "infeasible";
  }
  return "unknown";
}

const char* to_string(MpqpAlgorithm a) {
  switch (a) {
    case MpqpAlgorithm::Combinatorial:
      return "combinatorial";
    case MpqpAlgorithm::FacetLdp:
      return "facet_ldp";
    case MpqpAlgorithm::Reference:
      return "reference";
  }
  return "unknown";
}

std::optional<MpqpAlgorithm> parse_mpqp_algorithm(const std::string& name) {
  if (name == "combinatorial") return MpqpAlgorithm::Combinatorial;
  if (name == "facet_ldp") return MpqpAlgorithm::FacetLdp;
  if (name == "reference") return MpqpAlgorithm::Reference;
  return std::nullopt;
}

namespace {

using ActiveSet = std::vector<int>;
using Clock = std::chrono::steady_clock;
constexpr double kInf = std::numeric_limits<double>::infinity();
// Deterministic extra starting points tried when the Chebyshev centre of the feasible
// parameter set lies on a region boundary (its region is lower-dimensional).
constexpr int kSeedTries = 16;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Centre and radius of a ball of parameters that one U serves: max r s.t.
// G z - S theta + |S_i| r <= w, |theta_j| + r <= 1. Infeasible -> no parameter in the box has a
// feasible U.
lp::ChebyshevBall feasible_parameter_ball(const ScaledMpqp& sp, std::size_t& n_lps) {
  const Eigen::Index nv = sp.n_vars(), n = sp.n_params(), nc = sp.n_rows();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(nc + 2 * n, nv + n + 1);
  Eigen::VectorXd b(nc + 2 * n);
  A.topLeftCorner(nc, nv) = sp.G;
  A.block(0, nv, nc, n) = -sp.S;
  A.col(nv + n).head(nc) = sp.S.rowwise().norm();
  b.head(nc) = sp.w;
  for (Eigen::Index j = 0; j < n; ++j) {
    A(nc + 2 * j, nv + j) = 1.0;
    A(nc + 2 * j + 1, nv + j) = -1.0;
    A(nc + 2 * j, nv + n) = A(nc + 2 * j + 1, nv + n) = 1.0;
    b[nc + 2 * j] = b[nc + 2 * j + 1] = 1.0;
  }
  Eigen::VectorXd c = Eigen::VectorXd::Zero(nv + n + 1);
  c[nv + n] = -1.0;
  Eigen::VectorXd lb = Eigen::VectorXd::Constant(nv + n + 1, -kInf);
  const Eigen::VectorXd ub = Eigen::VectorXd::Constant(nv + n + 1, kInf);
  lb[nv + n] = 0.0;
  ++n_lps;
  const lp::LpResult r = lp::solve_lp(c, A, b, lb, ub);
  lp::ChebyshevBall ball;
  if (r.status != lp::LpStatus::Optimal) return ball;
  ball.feasible = true;
  ball.center = r.x.segment(nv, n);
  ball.radius = r.x[nv + n];
  return ball;
}

// Region in the user's parameters: theta = (x - center) ./ scale.
CriticalRegion to_user(const ScaledMpqp& sp, const MpQp& qp, const ThetaRegion& t,
                       std::size_t& n_lps) {
  const Eigen::Index n = sp.n_params();
  const Eigen::VectorXd inv_scale = sp.scale.cwiseInverse();
  CriticalRegion r;
  r.H = t.A * inv_scale.asDiagonal();
  r.k = t.b + r.H * sp.center;
  for (Eigen::Index i = 0; i < r.H.rows(); ++i) {
    const double norm = r.H.row(i).norm();
    r.H.row(i) /= norm;
    r.k[i] /= norm;
  }
  const Eigen::MatrixXd Zx = t.Z * inv_scale.asDiagonal();
  r.F = Zx - sp.Hinv_Ft;
  r.g = t.z0 - Zx * sp.center - sp.Hinv_f;
  for (int i : t.active) {
    for (int orig : sp.original_rows[static_cast<std::size_t>(i)]) r.active_set.push_back(orig);
  }
  std::sort(r.active_set.begin(), r.active_set.end());
  const Eigen::VectorXd unbounded = Eigen::VectorXd::Constant(n, kInf);
  // The dense LP starts from the theta ball's centre, an interior point of the same region.
  const Eigen::VectorXd theta_center_in_x = sp.center + sp.scale.cwiseProduct(t.center);
  const lp::ChebyshevBall ball =
      lp::chebyshev_ball(r.H, r.k, -unbounded, unbounded, n_lps, &theta_center_in_x);
  if (ball.feasible && std::isfinite(ball.radius)) {
    r.chebyshev_center = ball.center;
    r.chebyshev_radius = ball.radius;
  } else {  // cannot happen for a region found full-dimensional; keep a valid interior point
    r.chebyshev_center = theta_center_in_x;
    r.chebyshev_radius = t.radius * sp.scale.minCoeff();
  }
  (void)qp;
  return r;
}

// Deterministic point near the centre for seed attempt `k` (k = 0 is the centre itself).
Eigen::VectorXd seed_point(const lp::ChebyshevBall& ball, int k) {
  Eigen::VectorXd p = ball.center;
  if (k == 0) return p;
  if (k == 1) return Eigen::VectorXd::Zero(p.size());  // the box centre
  // The LP's ball can be degenerate (radius 0 at a boundary point): perturb by at least 0.1.
  const double spread = std::max(ball.radius, 0.1);
  std::uint64_t state = 0x9E3779B97F4A7C15ull * static_cast<std::uint64_t>(k);
  for (Eigen::Index j = 0; j < p.size(); ++j) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    const double u = static_cast<double>(state >> 11) * (1.0 / 9007199254740992.0);
    p[j] += (2.0 * u - 1.0) * 0.5 * spread / std::sqrt(static_cast<double>(p.size()));
  }
  return p.cwiseMax(-1.0).cwiseMin(1.0);
}

// Facet links (FacetCrossing reduced to one int per facet): an id of an examined active set,
// or one of these.
constexpr int kLinkBox = -1, kLinkInfeasible = -2, kLinkQpFailure = -3;

// What an examined active set turned out to be.
struct Outcome {
  BuildStatus status = BuildStatus::Empty;
  int region = -1;    // Ok: index into the explorer's regions
  int redirect = -1;  // Redirect: id of the active set without the weakly active rows
};

// A facet (region, row) and the set optimal just across its point q (see repair()).
struct NearLink {
  std::size_t region;
  int facet, id;
  double step;  // the probe is q + step a_f
};

class Explorer {
 public:
  Explorer(const ScaledMpqp& sp, const MpqpSettings& settings, Clock::time_point t0,
           tbb::task_arena& arena)
      : sp_(sp),
        settings_(settings),
        t0_(t0),
        arena_(arena),
        facet_test_(settings.algorithm == MpqpAlgorithm::FacetLdp ? lp::RedundancyTest::Ldp
                                                                  : lp::RedundancyTest::Lp) {
    // facet_ldp probes also 10 and 100 x farther: 1e-9 across a facet the QP (tolerance about
    // 1e-9) can still return the region's own set, which left 185 quadcopter facets unchecked
    // whose region across (in the law) starts exactly at the facet.
    probe_steps_ = {sp.tol.min_facet_step};
    if (facet_test_ == lp::RedundancyTest::Ldp) {
      probe_steps_.push_back(10 * sp.tol.min_facet_step);
      probe_steps_.push_back(100 * sp.tol.min_facet_step);
    }
  }

  // Explores from `start` until every facet is crossed or no new set appears; returns the
  // status (Solved, TimeLimit or RegionLimit).
  MpqpStatus run(const ActiveSet& start) {
    std::vector<int> level;
    intern(start, level);
    while (!level.empty()) {
      const MpqpStatus status = explore(std::move(level));
      if (status != MpqpStatus::Solved) return status;
      level = repair();
    }
    return MpqpStatus::Solved;
  }

  // The facet-completeness check (after a finished exploration): classifies every facet of
  // every region into info's facet counts and returns the number of uncovered facets.
  std::size_t check_facets(MpqpInfo& info) {
    for (std::size_t r = 0; r < regions_.size(); ++r) {
      const std::vector<int>& links = links_[r];
      for (std::size_t f = 0; f < links.size(); ++f) {
        ++info.facets;
        const int link = links[f];
        if (link == kLinkBox) {
          ++info.facets_box;
        } else if (link == kLinkInfeasible) {
          ++info.facets_infeasible;
        } else if (link == kLinkQpFailure) {
          ++info.facets_uncovered;
          ++info.facets_qp_failed;
        } else if (crossed_[r][f]) {
          ++info.facets_crossed;
        } else {
          ++info.facets_uncovered;
        }
      }
    }
    return info.facets_uncovered;
  }

  // Candidates that gave no region, by reason.
  void count_discards(MpqpInfo& info) const {
    for (const Outcome& o : outcomes_) {
      info.n_dependent += o.status == BuildStatus::Dependent;
      info.n_lower_dimensional += o.status == BuildStatus::LowerDimensional;
      info.n_empty += o.status == BuildStatus::Empty;
      info.n_redirected += o.status == BuildStatus::Redirect;
    }
  }

  std::vector<ThetaRegion>& regions() { return regions_; }
  std::size_t n_lps() const { return n_lps_; }
  std::size_t n_ldps() const { return n_ldps_; }
  std::size_t n_explored() const { return n_explored_; }

 private:
  bool out_of_time() const { return seconds_since(t0_) > settings_.time_limit_s; }

  // Builds the level and every level it leads to across facets.
  MpqpStatus explore(std::vector<int> level) {
    while (!level.empty()) {
      if (out_of_time()) return MpqpStatus::TimeLimit;
      n_explored_ += level.size();
      std::vector<BuildResult> built(level.size());
      arena_.execute([&] {
        tbb::parallel_for(std::size_t{0}, level.size(), [&](std::size_t i) {
          if (!out_of_time()) built[i] = build_region(sp_, sets_[level[i]], facet_test_);
        });
      });
      std::vector<int> next;
      const std::size_t first_new = regions_.size();
      std::vector<ActiveMaps> own_maps;  // per new region, from its build (for cross_facets)
      for (std::size_t i = 0; i < level.size(); ++i) {  // merge in level order: deterministic
        BuildResult& b = built[i];
        const std::size_t id = static_cast<std::size_t>(level[i]);
        outcomes_[id].status = b.status;
        n_lps_ += b.n_lps;
        n_ldps_ += b.n_ldps;
        if (b.status == BuildStatus::Ok) {
          outcomes_[id].region = static_cast<int>(regions_.size());
          regions_.push_back(std::move(b.region));
          own_maps.push_back(std::move(b.maps));
        }
        if (b.status == BuildStatus::Redirect) {
          const int target = intern(b.redirect, next);  // may grow outcomes_
          outcomes_[id].redirect = target;
        }
      }
      if (regions_.size() > settings_.region_limit) {
        regions_.resize(settings_.region_limit);
        return MpqpStatus::RegionLimit;
      }
      if (settings_.on_level) settings_.on_level(regions_.size(), seconds_since(t0_));
      if (out_of_time()) return MpqpStatus::TimeLimit;
      std::vector<std::vector<FacetCrossing>> crossings(regions_.size() - first_new);
      arena_.execute([&] {
        tbb::parallel_for(std::size_t{0}, crossings.size(), [&](std::size_t i) {
          crossings[i] = cross_facets(sp_, regions_[first_new + i], &own_maps[i]);
        });
      });
      for (const auto& list : crossings) {  // in region order: deterministic ids
        std::vector<int> links;
        links.reserve(list.size());
        for (const FacetCrossing& c : list) {
          switch (c.kind) {
            case CrossingKind::Box:
            case CrossingKind::OutsideBox:
              links.push_back(kLinkBox);
              break;
            case CrossingKind::Infeasible:
              links.push_back(kLinkInfeasible);
              break;
            case CrossingKind::QpFailure:
              links.push_back(kLinkQpFailure);
              break;
            case CrossingKind::Neighbour:
              links.push_back(intern(c.active, next));
              break;
          }
          if (c.has_thin_guess && settings_.search_thin_regions) intern(c.thin_guess, next);
        }
        crossed_.emplace_back(links.size(), 0);
        links_.push_back(std::move(links));
      }
      // Canonical level order (by active set), as the sets would be visited in a sorted queue.
      std::sort(next.begin(), next.end(), [&](int a, int b) { return sets_[a] < sets_[b]; });
      level = std::move(next);
    }
    return MpqpStatus::Solved;
  }

  // Checks every facet not yet known to be crossed: regions of the law must cover the segment
  // from its point q to its step-out point p (segment_covered; a region thinner than the step,
  // met in no way, leaves a gap at q). A facet that fails is probed once more just across q
  // (q + tol::kMinFacetStep a_f): the set optimal there, if new, is returned for exploration;
  // the facet counts as crossed when that set's region holds the probe point.
  std::vector<int> repair() {
    std::vector<int> next;
    for (std::size_t r = 0; r < regions_.size(); ++r) {
      for (std::size_t f = 0; f < links_[r].size(); ++f) {
        const int link = links_[r][f];
        if (link < 0 || crossed_[r][f]) continue;
        const ThetaRegion& reg = regions_[r];
        const Eigen::VectorXd& q = reg.facet_points[f];
        if (segment_covered(r, f, next)) {
          crossed_[r][f] = 1;
          continue;
        }
        if (!settings_.search_thin_regions || probed_.count({r, f})) continue;
        probed_.insert({r, f});
        for (double step : probe_steps_) {
          const Eigen::VectorXd near = q + step * reg.A.row(f).transpose();
          ActiveSet a;
          if (active_set_at(sp_, near, a) != QpAt::Optimal) continue;
          near_.push_back({r, static_cast<int>(f), intern(a, next), step});
        }
      }
    }
    for (const NearLink& n : near_) {
      if (crossed_[n.region][n.facet]) continue;
      const ThetaRegion& reg = regions_[n.region];
      const Eigen::VectorXd& q = reg.facet_points[static_cast<std::size_t>(n.facet)];
      const Eigen::VectorXd near = q + n.step * reg.A.row(n.facet).transpose();
      const bool built = outcomes_[static_cast<std::size_t>(n.id)].status != BuildStatus::Empty ||
                         std::find(next.begin(), next.end(), n.id) == next.end();
      // A farther probe counts only if its region also holds q (no gap between).
      if (built && holds(n.id, near) && (n.step == sp_.tol.min_facet_step || holds(n.id, q))) {
        crossed_[n.region][n.facet] = 1;
      }
    }
    std::sort(next.begin(), next.end(), [&](int a, int b) { return sets_[a] < sets_[b]; });
    return next;
  }

  // True if regions of the law cover the segment from the point q of facet f of region r to
  // its step-out point p: the region of its link (the set optimal at p) alone, or with the
  // textbook neighbour's (the region's set with the facet's row dropped or added), or with
  // those of the QP's sets in the gaps left between (fill_segment): a facet shared by two or
  // more regions across, the first thinner than the step at q. A set met in a gap that is not
  // yet known is queued into `next` (when thin regions are searched for) and the facet is
  // checked again after its exploration.
  bool segment_covered(std::size_t r, std::size_t f, std::vector<int>& next) {
    const ThetaRegion& reg = regions_[r];
    const Eigen::VectorXd& q = reg.facet_points[f];
    const Eigen::VectorXd p = step_out_point(reg, static_cast<int>(f), sp_.tol);
    std::vector<SegmentPart> parts;
    add_part(links_[r][f], q, p, parts);
    if (covers_segment(parts)) return true;
    const ActiveSet guess = textbook_neighbour(reg, static_cast<int>(f));
    if (const auto it = ids_.find(guess); it != ids_.end()) add_part(it->second, q, p, parts);
    if (covers_segment(parts)) return true;
    const SegmentPartOf part_of = [&](const ActiveSet& set) -> std::optional<SegmentPart> {
      int id = -1;
      if (settings_.search_thin_regions) {
        id = intern(set, next);
      } else if (const auto it = ids_.find(set); it != ids_.end()) {
        id = it->second;
      }
      std::vector<SegmentPart> one;
      if (id >= 0) add_part(id, q, p, one);
      if (one.empty()) return std::nullopt;
      return one.front();
    };
    return fill_segment(sp_, q, p, parts, part_of);
  }

  // Appends the part of the segment [q, p] in the region that set `id` names (following
  // redirects), if it names one.
  void add_part(int id, const Eigen::VectorXd& q, const Eigen::VectorXd& p,
                std::vector<SegmentPart>& parts) const {
    for (std::size_t hops = 0; hops <= outcomes_.size(); ++hops) {
      const Outcome& o = outcomes_[static_cast<std::size_t>(id)];
      if (o.status == BuildStatus::Redirect) {
        id = o.redirect;
        continue;
      }
      if (o.status == BuildStatus::Ok) {
        parts.push_back(
            segment_part(regions_[static_cast<std::size_t>(o.region)], q, p, sp_.tol.containment));
      }
      return;
    }
  }

  // True if the region that set `id` names (following redirects) holds x.
  bool holds(int id, const Eigen::VectorXd& x) const {
    for (std::size_t hops = 0; hops <= outcomes_.size(); ++hops) {
      const Outcome& o = outcomes_[static_cast<std::size_t>(id)];
      if (o.status == BuildStatus::Redirect) {
        id = o.redirect;
        continue;
      }
      if (o.status != BuildStatus::Ok) return false;
      const ThetaRegion& t = regions_[static_cast<std::size_t>(o.region)];
      return (t.A * x - t.b).maxCoeff() <= sp_.tol.containment;
    }
    return false;
  }

  // Id of `a`; a set seen for the first time is queued into `queue`.
  int intern(const ActiveSet& a, std::vector<int>& queue) {
    const auto [it, inserted] = ids_.emplace(a, static_cast<int>(sets_.size()));
    if (inserted) {
      sets_.push_back(a);
      outcomes_.emplace_back();
      queue.push_back(it->second);
    }
    return it->second;
  }

  const ScaledMpqp& sp_;
  const MpqpSettings& settings_;
  Clock::time_point t0_;
  tbb::task_arena& arena_;
  std::map<ActiveSet, int> ids_;   // every active set met, by id
  std::vector<ActiveSet> sets_;    // by id
  std::vector<Outcome> outcomes_;  // by id
  std::vector<ThetaRegion> regions_;
  std::vector<std::vector<int>> links_;     // per region, per facet: kLink* or the set across
  std::vector<std::vector<char>> crossed_;  // per region, per facet: known to be crossed
  std::set<std::pair<std::size_t, std::size_t>> probed_;  // facets probed just across q
  std::vector<NearLink> near_;
  std::size_t n_lps_ = 0, n_ldps_ = 0, n_explored_ = 0;
  lp::RedundancyTest facet_test_;
  std::vector<double> probe_steps_;  // repair(): probes q + step a_f
};

// The ranks of settings.ranks if more than one, else null (this process alone).
const RankGroup* split_over(const MpqpSettings& settings) {
  return settings.ranks && settings.ranks->size() > 1 ? settings.ranks : nullptr;
}

// Sums info's candidate and facet counts over the ranks (every rank gets the totals).
void sum_counts(const RankGroup& group, MpqpInfo& info) {
  std::size_t* fields[] = {&info.n_ldps,          &info.n_explored,        &info.n_dependent,
                           &info.n_lower_dimensional, &info.n_empty,       &info.n_redirected,
                           &info.facets,          &info.facets_box,        &info.facets_infeasible,
                           &info.facets_crossed,  &info.facets_uncovered,  &info.facets_qp_failed};
  std::vector<std::uint64_t> v;
  for (std::size_t* f : fields) v.push_back(*f);
  v = group.sum(v);
  for (std::size_t i = 0; i < v.size(); ++i) *fields[i] = static_cast<std::size_t>(v[i]);
}

// The combinatorial explorer from the seeds; its regions built (facets by LDP) and their facets
// checked by the facet rule (cover_check.h); the optimal sets found across uncovered facets
// are explored in turn until no new region appears. Returns the status; fills info.
// On ranks (split_over): each rank builds and checks the regions it owns, every step is taken
// by all ranks together, rank 0 finds the seed, and info's counts are the totals.
MpqpStatus solve_combinatorial(const ScaledMpqp& sp, const MpqpSettings& settings,
                               const lp::ChebyshevBall& ball, Clock::time_point t0,
                               tbb::task_arena& arena, std::vector<ThetaRegion>& found,
                               MpqpInfo& info, std::size_t& n_lps) {
  const RankGroup* group = split_over(settings);
  auto all_regions = [group](std::size_t mine) { return group ? group->total(mine) : mine; };
  CombinatorialExplorer explorer(
      sp, settings, [&] { return seconds_since(t0) > settings.time_limit_s; }, arena, group);
  MpqpStatus status = MpqpStatus::Infeasible;  // until a full-dimensional region is found
  for (int k = 0; k < kSeedTries && all_regions(explorer.regions().size()) == 0; ++k) {
    ActiveSet start;
    if (!group) {
      if (active_set_at(sp, seed_point(ball, k), start) != QpAt::Optimal) continue;
      status = explorer.run({start});
    } else {
      const bool found_seed = group->any(
          group->rank() == 0 && active_set_at(sp, seed_point(ball, k), start) == QpAt::Optimal);
      if (!found_seed) continue;
      status = explorer.run(group->rank() == 0 ? std::vector<ActiveSet>{start}
                                               : std::vector<ActiveSet>{});
    }
    if (status != MpqpStatus::Solved) break;
  }
  if (all_regions(explorer.regions().size()) == 0 && status == MpqpStatus::Solved) {
    status = MpqpStatus::Infeasible;
  }
  RegionIndex index;
  std::vector<std::vector<FacetReport>> reports;
  std::size_t built_upto = 0;
  while (all_regions(explorer.regions().size()) > 0) {
    const std::vector<std::vector<int>>& sets = explorer.regions();
    std::vector<BuildResult> built(sets.size() - built_upto);
    arena.execute([&] {
      tbb::parallel_for(std::size_t{0}, built.size(), [&](std::size_t i) {
        built[i] = build_region(sp, sets[built_upto + i], lp::RedundancyTest::Ldp);
      });
    });
    built_upto = sets.size();
    for (BuildResult& b : built) {  // in discovery order: deterministic
      n_lps += b.n_lps;
      info.n_ldps += b.n_ldps;
      // A set the LDP found full-dimensional that the LP rule does not (a sliver between the
      // two forms of the rule): counted, left out (the facet check sees any hole it leaves).
      if (b.status != BuildStatus::Ok) {
        ++info.n_lower_dimensional;
        continue;
      }
      index.emplace(b.region.active, found.size());
      found.push_back(std::move(b.region));
    }
    if (status != MpqpStatus::Solved) break;
    if (group) {
      reports = check_facets_on_ranks(sp, found, index, *group, arena);
    } else {
      reports.assign(found.size(), {});
      arena.execute([&] {
        tbb::parallel_for(std::size_t{0}, found.size(), [&](std::size_t r) {
          reports[r] = check_facets(sp, found, index, r);
        });
      });
    }
    std::vector<std::vector<int>> across;
    for (const auto& list : reports) {
      for (const FacetReport& rep : list) across.insert(across.end(), rep.across.begin(), rep.across.end());
    }
    const std::size_t before = all_regions(explorer.regions().size());
    if (group || !across.empty()) status = explorer.run(across);
    if (all_regions(explorer.regions().size()) == before) break;  // nothing new: the check stands
  }
  info.n_explored = explorer.n_explored;
  info.n_ldps += explorer.n_ldps;
  info.n_dependent = explorer.n_dependent;
  info.n_empty = explorer.n_empty;
  info.n_redirected = explorer.n_redirected;
  for (const auto& list : reports) {
    for (const FacetReport& rep : list) {
      ++info.facets;
      info.facets_box += rep.kind == FacetCover::Box;
      info.facets_infeasible += rep.kind == FacetCover::Infeasible;
      info.facets_crossed += rep.kind == FacetCover::Crossed;
      info.facets_uncovered += rep.kind == FacetCover::Uncovered || rep.kind == FacetCover::QpFailed;
      info.facets_qp_failed += rep.kind == FacetCover::QpFailed;
    }
  }
  if (group) {
    sum_counts(*group, info);
    info.sent_bytes_per_level = group->sum(explorer.sent_bytes_per_level);
    info.explored_per_level = group->sum(explorer.explored_per_level);
  }
  if (status == MpqpStatus::Solved && info.facets_uncovered > 0) status = MpqpStatus::Incomplete;
  return status;
}

// On ranks: every rank's regions to rank 0, which sorts them into sol (the others keep none);
// the law's counts, hash and per-rank figures into every rank's info. Rank 0 keeps its own
// regions and takes the others' one rank at a time, so it holds the law and one rank's bytes.
void gather_law(const RankGroup& group, MpqpSolution& sol) {
  const std::size_t mine = sol.regions.size();
  std::string bytes;
  if (group.rank() != 0) {
    for (CriticalRegion& r : sol.regions) {
      append_region(bytes, r);
      r = CriticalRegion{};  // released as it goes
    }
    sol.regions.clear();
    sol.regions.shrink_to_fit();
  }
  group.gather_each(std::move(bytes), [&sol](std::string& part) {
    read_regions(part, sol.regions);
    part = std::string();
  });
  std::sort(
      sol.regions.begin(), sol.regions.end(),
      [](const CriticalRegion& a, const CriticalRegion& b) { return a.active_set < b.active_set; });
  MpqpInfo& info = sol.info;
  info.ranks = group.size();
  info.regions_per_rank.clear();
  for (double v : group.all_values(static_cast<double>(mine)))
    info.regions_per_rank.push_back(static_cast<std::size_t>(v));
  std::string hash(sizeof info.sets_hash, '\0');
  if (group.rank() == 0) {
    info.sets_hash = sets_hash(sol.regions);
    std::memcpy(hash.data(), &info.sets_hash, sizeof info.sets_hash);
  }
  group.broadcast(hash);
  std::memcpy(&info.sets_hash, hash.data(), sizeof info.sets_hash);
  info.exchanged_bytes = group.total(group.bytes_sent());
  info.peak_rss_mb_per_rank = group.all_values(peak_rss_mb());
  info.mpi_seconds_per_rank = group.all_values(group.seconds_in_calls());
}

}  // namespace

MpqpSolution solve_mpqp(const MpQp& qp, const MpqpSettings& settings) {
  const Clock::time_point t0 = Clock::now();
  const ScaledMpqp sp = scale_mpqp(qp, settings.tolerances);
  const int threads = settings.threads > 0 ? settings.threads : tbb::info::default_concurrency();
  tbb::task_arena arena(threads);

  const RankGroup* group = split_over(settings);
  if (group && settings.algorithm != MpqpAlgorithm::Combinatorial) {
    throw InputError(std::string("the ") + to_string(settings.algorithm) +
                     " explorer runs in one process; on several ranks only the combinatorial "
                     "explorer does");
  }
  MpqpSolution sol;
  sol.info.algorithm = settings.algorithm;
  sol.info.max_normalised_rhs = sp.max_rhs;
  std::size_t n_lps = 0;
  // The one place the info record is filled.
  auto finish = [&](MpqpStatus status) {
    sol.info.status = status;
    sol.info.n_lps = n_lps;
    if (group) {
      sol.info.n_lps = static_cast<std::size_t>(group->total(n_lps));
      gather_law(*group, sol);
      std::size_t all = 0;
      for (std::size_t c : sol.info.regions_per_rank) all += c;
      sol.info.n_regions = all;
    } else {
      sol.info.n_regions = sol.regions.size();
      sol.info.sets_hash = sets_hash(sol.regions);
    }
    sol.info.threads = threads;
    sol.info.solve_time_s = seconds_since(t0);
    return sol;
  };

  // On ranks: rank 0's ball (only rank 0 seeds the exploration from its centre).
  lp::ChebyshevBall ball;
  if (!group || group->rank() == 0) ball = feasible_parameter_ball(sp, n_lps);
  if (group) ball.feasible = group->all_values(ball.feasible ? 1.0 : 0.0)[0] > 0;
  if (!ball.feasible) return finish(MpqpStatus::EmptyParameterSet);

  std::vector<ThetaRegion> combinatorial_regions;
  std::optional<Explorer> explorer;
  MpqpStatus status = MpqpStatus::Infeasible;  // until a full-dimensional region is found
  if (settings.algorithm == MpqpAlgorithm::Combinatorial) {
    status = solve_combinatorial(sp, settings, ball, t0, arena, combinatorial_regions, sol.info,
                                 n_lps);
  } else {
    explorer.emplace(sp, settings, t0, arena);
    for (int k = 0; k < kSeedTries && explorer->regions().empty(); ++k) {
      ActiveSet start;
      if (active_set_at(sp, seed_point(ball, k), start) != QpAt::Optimal) continue;
      status = explorer->run(start);
      if (status != MpqpStatus::Solved) break;
    }
    if (explorer->regions().empty() && status == MpqpStatus::Solved) {
      status = MpqpStatus::Infeasible;
    }
    n_lps += explorer->n_lps();
    sol.info.n_ldps = explorer->n_ldps();
    sol.info.n_explored = explorer->n_explored();
    explorer->count_discards(sol.info);
    if (status == MpqpStatus::Solved && explorer->check_facets(sol.info) > 0) {
      status = MpqpStatus::Incomplete;
    }
  }

  std::vector<ThetaRegion>& found = explorer ? explorer->regions() : combinatorial_regions;
  for (const ThetaRegion& t : found)
    sol.info.min_normalised_radius = std::min(sol.info.min_normalised_radius, t.radius);
  if (group) {
    for (double r : group->all_values(sol.info.min_normalised_radius))
      sol.info.min_normalised_radius = std::min(sol.info.min_normalised_radius, r);
  }
  sol.regions.resize(found.size());
  std::vector<std::size_t> lps(found.size(), 0);
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, found.size(),
                      [&](std::size_t i) {
                        sol.regions[i] = to_user(sp, qp, found[i], lps[i]);
                        found[i] = ThetaRegion{};  // released as it goes: lower peak memory
                      });
  });
  for (std::size_t c : lps) n_lps += c;
  std::sort(
      sol.regions.begin(), sol.regions.end(),
      [](const CriticalRegion& a, const CriticalRegion& b) { return a.active_set < b.active_set; });
  return finish(status);
}

}  // namespace plcbc
