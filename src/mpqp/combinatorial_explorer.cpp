#include "mpqp/combinatorial_explorer.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "common/tolerances.h"
#include "mpqp/active_set_bits.h"
#include "mpqp/ldp.h"
#include "mpqp/region_builder.h"

namespace plcbc {
namespace {

// Appends h theta <= k as a unit row unless it can never bind in the box [-1,1]^n; returns
// false when the row alone excludes the whole box (or is a violated constant row).
bool append_row(Eigen::MatrixXd& M, Eigen::VectorXd& d, Eigen::Index& m,
                const Eigen::Ref<const Eigen::RowVectorXd>& h, double k, double feas) {
  const double norm = h.norm();
  if (norm < tol::kZeroRow) return k >= -feas;
  const double ku = k / norm;
  const double reach = h.lpNorm<1>() / norm;  // max of the unit row over the box
  if (reach <= ku) return true;
  if (-reach > ku + feas) return false;
  M.row(m) = h / norm;
  d[m] = ku;
  ++m;
  return true;
}

// The rows of `active` in its linear dependency: the support of the one null vector of the
// active rows of Ghat, or every row if the null space has dimension > 1.
std::vector<int> dependency_circuit(const ScaledMpqp& sp, const std::vector<int>& active) {
  const Eigen::Index a = static_cast<Eigen::Index>(active.size());
  Eigen::MatrixXd GAt(sp.n_vars(), a);
  for (Eigen::Index r = 0; r < a; ++r) {
    GAt.col(r) = sp.Ghat.row(active[static_cast<std::size_t>(r)]).transpose();
  }
  Eigen::FullPivLU<Eigen::MatrixXd> lu(GAt);
  lu.setThreshold(sp.tol.rank_relative);
  if (lu.dimensionOfKernel() != 1) return active;
  const Eigen::VectorXd c = lu.kernel().col(0);
  const double big = c.cwiseAbs().maxCoeff();
  std::vector<int> circuit;
  for (Eigen::Index r = 0; r < a; ++r) {
    if (std::abs(c[r]) > sp.tol.rank_relative * big) {
      circuit.push_back(active[static_cast<std::size_t>(r)]);
    }
  }
  return circuit;
}

}  // namespace

Candidate classify_candidate(const ScaledMpqp& sp, const std::vector<int>& active) {
  Candidate out;
  const ActiveMaps maps = active_maps(sp, active);
  if (!maps.independent) {
    out.kind = CandidateKind::Dependent;
    out.circuit = dependency_circuit(sp, active);
    return out;
  }
  const Eigen::Index n = sp.n_params(), nc = sp.n_rows();
  const double feas = sp.tol.primal_feasibility;
  const double dual_zero = sp.tol.dual * dual_zero_scale(sp);
  Eigen::MatrixXd M(nc + 2 * n, n);
  Eigen::VectorXd d(nc + 2 * n);
  Eigen::Index m = 0;
  bool feasible = true;
  for (std::size_t r = 0; r < active.size() && feasible; ++r) {
    const Eigen::Index ri = static_cast<Eigen::Index>(r);
    if (maps.Lam.row(ri).norm() <= dual_zero) {
      out.kind = CandidateKind::Redirect;  // decided below, if the region is full-dimensional
      continue;
    }
    out.strong.push_back(active[r]);
    feasible = append_row(M, d, m, -maps.Lam.row(ri).tail(n), maps.Lam(ri, 0), feas);
  }
  const Eigen::MatrixXd GY = sp.Ghat * maps.Y;  // row j: G_j z(theta) as [1; theta] coefficients
  std::size_t next_active = 0;
  for (Eigen::Index j = 0; j < nc && feasible; ++j) {
    if (next_active < active.size() && active[next_active] == j) {
      ++next_active;
      continue;
    }
    feasible = append_row(M, d, m, GY.row(j).tail(n) - sp.S.row(j), sp.w[j] - GY(j, 0), feas);
  }
  if (!feasible) {
    out.kind = CandidateKind::Empty;
    return out;
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    M.row(m).setZero();
    M(m, j) = 1.0;
    d[m++] = 1.0;
    M.row(m).setZero();
    M(m, j) = -1.0;
    d[m++] = 1.0;
  }
  // Full-dimensional: a point with slack above the round-off of each row's numbers (the
  // reference's lp::has_interior rule, bounded with |theta| <= 1).
  Eigen::VectorXd tight(m);
  double smallest = 1.0;
  for (Eigen::Index r = 0; r < m; ++r) {
    const double margin = sp.tol.radius_round_off * (std::abs(d[r]) + M.row(r).lpNorm<1>());
    tight[r] = d[r] - margin;
    smallest = std::min(smallest, margin);
  }
  ++out.n_ldps;
  const ldp::LdpResult r = ldp::solve_ldp(M.topRows(m), tight, 0.5 * smallest);
  if (r.status != ldp::LdpStatus::Optimal) {
    out.kind = CandidateKind::Empty;
    return out;
  }
  if (out.kind != CandidateKind::Redirect) out.kind = CandidateKind::Region;
  return out;
}

CombinatorialExplorer::CombinatorialExplorer(const ScaledMpqp& sp, const MpqpSettings& settings,
                                             std::function<bool()> out_of_time,
                                             tbb::task_arena& arena, const RankGroup* group)
    : sp_(sp),
      settings_(settings),
      out_of_time_(std::move(out_of_time)),
      arena_(arena),
      group_(group && group->size() > 1 ? group : nullptr) {
  if (group_) outbox_.resize(static_cast<std::size_t>(group_->size()));
  const Eigen::Index nc = sp.n_rows();
  opposite_.resize(static_cast<std::size_t>(nc));
  movable_.assign(static_cast<std::size_t>(nc), 0);
  for (Eigen::Index i = 0; i < nc; ++i) {
    movable_[static_cast<std::size_t>(i)] = sp.G.row(i).norm() > tol::kZeroRow;
    for (Eigen::Index j = 0; j < nc; ++j) {
      if (j != i && movable_[static_cast<std::size_t>(i)] &&
          (sp.G.row(i) + sp.G.row(j)).cwiseAbs().maxCoeff() <= tol::kSameRow) {
        opposite_[static_cast<std::size_t>(i)].push_back(static_cast<int>(j));
      }
    }
  }
}

MpqpStatus CombinatorialExplorer::run(const std::vector<std::vector<int>>& starts) {
  std::vector<ActiveSetBits> level;
  for (const std::vector<int>& s : starts) visit(ActiveSetBits(sp_.n_rows(), s), level);
  if (group_) {
    explored_per_level.push_back(0);
    exchange(level);
  }
  std::sort(level.begin(), level.end());
  // With ranks, every decision to go on or stop is taken by all of them together.
  auto any_rank = [this](bool v) { return group_ ? group_->any(v) : v; };
  while (any_rank(!level.empty())) {
    if (any_rank(out_of_time_())) return MpqpStatus::TimeLimit;
    n_explored += level.size();
    std::vector<std::vector<int>> rows(level.size());
    std::vector<Candidate> verdicts(level.size());
    arena_.execute([&] {
      tbb::parallel_for(std::size_t{0}, level.size(), [&](std::size_t i) {
        rows[i] = level[i].rows();
        verdicts[i] = classify_candidate(sp_, rows[i]);
      });
    });
    std::vector<ActiveSetBits> next;
    for (std::size_t i = 0; i < level.size(); ++i) {  // merge in level order: deterministic
      const Candidate& c = verdicts[i];
      n_ldps += c.n_ldps;
      switch (c.kind) {
        case CandidateKind::Dependent:
          ++n_dependent;
          subsets(level[i], c.circuit, next);
          break;
        case CandidateKind::Empty:
          ++n_empty;
          break;
        case CandidateKind::Region:
          regions_.push_back(rows[i]);
          subsets(level[i], rows[i], next);
          supersets(level[i], rows[i], next);
          break;
        case CandidateKind::Redirect:
          ++n_redirected;
          visit(ActiveSetBits(sp_.n_rows(), c.strong), next);
          subsets(level[i], rows[i], next);
          supersets(level[i], rows[i], next);
          break;
      }
    }
    if (group_) {
      explored_per_level.push_back(level.size());
      exchange(next);
      // Over the limit: stop (no law is written; the regions are not truncated across ranks).
      if (group_->total(regions_.size()) > settings_.region_limit) return MpqpStatus::RegionLimit;
    } else if (regions_.size() > settings_.region_limit) {
      regions_.resize(settings_.region_limit);
      return MpqpStatus::RegionLimit;
    }
    std::sort(next.begin(), next.end());
    level = std::move(next);
  }
  return MpqpStatus::Solved;
}

void CombinatorialExplorer::visit(const ActiveSetBits& b, std::vector<ActiveSetBits>& queue) {
  if (group_) {
    const int owner = owner_of(b, group_->size());
    if (owner != group_->rank()) {
      outbox_[static_cast<std::size_t>(owner)].push_back(b);
      return;
    }
  }
  if (explored_.insert(b).second) queue.push_back(b);
}

void CombinatorialExplorer::exchange(std::vector<ActiveSetBits>& queue) {
  const std::size_t words = static_cast<std::size_t>((sp_.n_rows() + 63) / 64);
  std::vector<std::vector<std::uint64_t>> out(outbox_.size());
  std::uint64_t bytes = 0;
  for (std::size_t r = 0; r < outbox_.size(); ++r) {
    std::vector<ActiveSetBits>& sets = outbox_[r];
    std::sort(sets.begin(), sets.end());  // a set reached twice here is sent once
    sets.erase(std::unique(sets.begin(), sets.end()), sets.end());
    out[r].reserve(sets.size() * words);
    for (const ActiveSetBits& b : sets) out[r].insert(out[r].end(), b.words().begin(), b.words().end());
    bytes += out[r].size() * sizeof(std::uint64_t);
    sets.clear();
    sets.shrink_to_fit();
  }
  sent_bytes_per_level.push_back(bytes);
  const std::vector<std::vector<std::uint64_t>> in = group_->exchange(out);
  for (const std::vector<std::uint64_t>& from : in) {
    for (std::size_t k = 0; k + words <= from.size(); k += words) {
      const ActiveSetBits b = ActiveSetBits::from_words(from.data() + k, words);
      if (explored_.insert(b).second) queue.push_back(b);
    }
  }
}

void CombinatorialExplorer::subsets(const ActiveSetBits& b, const std::vector<int>& rows,
                                    std::vector<ActiveSetBits>& queue) {
  for (int i : rows) visit(b.without(i), queue);
}

void CombinatorialExplorer::supersets(const ActiveSetBits& b, const std::vector<int>& rows,
                                      std::vector<ActiveSetBits>& queue) {
  if (static_cast<int>(rows.size()) > sp_.n_vars()) return;
  for (int i = 0; i < sp_.n_rows(); ++i) {
    const std::size_t iu = static_cast<std::size_t>(i);
    if (!movable_[iu] || b.test(i)) continue;
    bool parallel = false;
    for (int j : opposite_[iu]) parallel = parallel || b.test(j);
    if (!parallel) visit(b.with(i), queue);
  }
}

}  // namespace plcbc
