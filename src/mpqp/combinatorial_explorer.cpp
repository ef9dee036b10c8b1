#include "mpqp/combinatorial_explorer.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <unordered_set>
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
  const double margin = sp.tol.full_dim_margin;
  const Eigen::VectorXd tight = d.head(m).array() - margin;
  ++out.n_ldps;
  const ldp::LdpResult r = ldp::solve_ldp(M.topRows(m), tight, 0.5 * margin);
  if (r.status != ldp::LdpStatus::Optimal) {
    out.kind = CandidateKind::Empty;
    return out;
  }
  if (out.kind != CandidateKind::Redirect) out.kind = CandidateKind::Region;
  return out;
}

namespace {

class Explorer {
 public:
  Explorer(const ScaledMpqp& sp, const MpqpSettings& settings) : sp_(sp), settings_(settings) {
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

  CombinatorialResult run(const std::vector<int>& start, const std::function<bool()>& out_of_time,
                          tbb::task_arena& arena) {
    CombinatorialResult res;
    std::vector<ActiveSetBits> level;
    visit(ActiveSetBits(sp_.n_rows(), start), level);
    while (!level.empty()) {
      if (out_of_time()) {
        res.status = MpqpStatus::TimeLimit;
        break;
      }
      res.n_explored += level.size();
      std::vector<std::vector<int>> rows(level.size());
      std::vector<Candidate> verdicts(level.size());
      arena.execute([&] {
        tbb::parallel_for(std::size_t{0}, level.size(), [&](std::size_t i) {
          rows[i] = level[i].rows();
          verdicts[i] = classify_candidate(sp_, rows[i]);
        });
      });
      std::vector<ActiveSetBits> next;
      for (std::size_t i = 0; i < level.size(); ++i) {  // merge in level order: deterministic
        const Candidate& c = verdicts[i];
        res.n_ldps += c.n_ldps;
        switch (c.kind) {
          case CandidateKind::Dependent:
            ++res.n_dependent;
            subsets(level[i], c.circuit, next);
            break;
          case CandidateKind::Empty:
            ++res.n_empty;
            break;
          case CandidateKind::Region:
            res.regions.push_back(std::move(rows[i]));
            subsets(level[i], res.regions.back(), next);
            supersets(level[i], res.regions.back(), next);
            break;
          case CandidateKind::Redirect:
            ++res.n_redirected;
            visit(ActiveSetBits(sp_.n_rows(), c.strong), next);
            subsets(level[i], rows[i], next);
            supersets(level[i], rows[i], next);
            break;
        }
      }
      if (res.regions.size() > settings_.region_limit) {
        res.regions.resize(settings_.region_limit);
        res.status = MpqpStatus::RegionLimit;
        break;
      }
      std::sort(next.begin(), next.end());
      level = std::move(next);
    }
    return res;
  }

 private:
  void visit(const ActiveSetBits& b, std::vector<ActiveSetBits>& queue) {
    if (explored_.insert(b).second) queue.push_back(b);
  }

  void subsets(const ActiveSetBits& b, const std::vector<int>& rows,
               std::vector<ActiveSetBits>& queue) {
    for (int i : rows) visit(b.without(i), queue);
  }

  void supersets(const ActiveSetBits& b, const std::vector<int>& rows,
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

  const ScaledMpqp& sp_;
  const MpqpSettings& settings_;
  std::vector<std::vector<int>> opposite_;  // per row: rows with the opposite G (dependent pair)
  std::vector<char> movable_;               // G_i != 0 (a pure parameter row is never active)
  std::unordered_set<ActiveSetBits, ActiveSetBitsHash> explored_;
};

}  // namespace

CombinatorialResult explore_combinatorial(const ScaledMpqp& sp, const std::vector<int>& start,
                                          const MpqpSettings& settings,
                                          const std::function<bool()>& out_of_time,
                                          tbb::task_arena& arena) {
  Explorer explorer(sp, settings);
  return explorer.run(start, out_of_time, arena);
}

}  // namespace plcbc
