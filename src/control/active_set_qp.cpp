#include "control/active_set_qp.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/errors.h"
#include "common/tolerances.h"

namespace plcbc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Step directions of Goldfarb-Idnani for adding constraint normal np to the active set N
// (columns = normals n_i of constraints n_i'z >= b_i). With J = L^{-T} (J J' = H^{-1}) and
// J'N = Q [R; 0]: primal direction z = J Q [0; d2], dual direction r = R^{-1} d1, d = Q'J'np.
// The factorisation is recomputed each iteration (the active set is small), which is simpler
// than the Givens updates of the original paper and just as exact.
struct Directions {
  Eigen::VectorXd z, r;
};

Directions directions(const Eigen::MatrixXd& J, const Eigen::MatrixXd& N,
                      const Eigen::VectorXd& np) {
  const Eigen::Index n = J.rows(), q = N.cols();
  Directions out;
  const Eigen::VectorXd v = J.transpose() * np;
  if (q == 0) {
    out.z = J * v;
    out.r.resize(0);
    return out;
  }
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(J.transpose() * N);
  Eigen::VectorXd d = qr.householderQ().transpose() * v;
  Eigen::VectorXd d1 = d.head(q);
  d.head(q).setZero();
  out.z = J * (qr.householderQ() * d);
  out.r = qr.matrixQR().topLeftCorner(q, q).triangularView<Eigen::Upper>().solve(d1);
  (void)n;
  return out;
}

}  // namespace

QpSolution solve_qp(const Eigen::MatrixXd& H, const Eigen::VectorXd& f, const Eigen::MatrixXd& A,
                    const Eigen::VectorXd& b, int max_iterations) {
  const Eigen::Index n = H.rows(), nc = A.rows();
  if (H.cols() != n || f.size() != n || A.cols() != n || b.size() != nc) {
    throw InputError("solve_qp: inconsistent sizes");
  }
  if (!f.allFinite() || !b.allFinite()) throw InputError("solve_qp: NaN or infinite data");
  QpSolution sol;
  sol.lambda = Eigen::VectorXd::Zero(nc);

  const Eigen::LLT<Eigen::MatrixXd> llt(H);
  if (llt.info() != Eigen::Success) throw NumericalError("solve_qp: H is not positive definite");
  // J = L^{-T}.
  const Eigen::MatrixXd J =
      llt.matrixU().solve(Eigen::MatrixXd::Identity(n, n));  // U = L', U^{-1} = L^{-T}

  // Constraints as n_i'z >= b_i with unit normals: n_i = -A_i/|A_i|, b_i = -b_i/|A_i|.
  Eigen::MatrixXd Nall(n, nc);
  Eigen::VectorXd bn(nc), scale(nc);
  std::vector<char> usable(static_cast<std::size_t>(nc), 1);
  for (Eigen::Index i = 0; i < nc; ++i) {
    const double s = A.row(i).norm();
    scale[i] = s;
    if (s < tol::kZero) {  // 0'z <= b_i: either always true or the problem is infeasible
      usable[static_cast<std::size_t>(i)] = 0;
      if (b[i] < -tol::kPrimalFeas) {
        sol.status = QpStatus::Infeasible;
        return sol;
      }
      Nall.col(i).setZero();
      bn[i] = 0.0;
      continue;
    }
    Nall.col(i) = -A.row(i).transpose() / s;
    bn[i] = -b[i] / s;
  }

  Eigen::VectorXd z = -llt.solve(f);
  std::vector<int> active;  // indices into the constraints
  Eigen::VectorXd u(0);     // multipliers of `active`
  auto active_normals = [&]() {
    Eigen::MatrixXd N(n, static_cast<Eigen::Index>(active.size()));
    for (std::size_t j = 0; j < active.size(); ++j)
      N.col(static_cast<Eigen::Index>(j)) = Nall.col(active[j]);
    return N;
  };
  auto drop = [&](std::size_t j) {
    active.erase(active.begin() + static_cast<std::ptrdiff_t>(j));
    Eigen::VectorXd nu(u.size() - 1);
    for (Eigen::Index i = 0, k = 0; i < u.size(); ++i) {
      if (static_cast<std::size_t>(i) != j) nu[k++] = u[i];
    }
    u = nu;
  };

  int it = 0;
  while (true) {
    // Step 1: most violated constraint (scaled slack), ties to the lowest index.
    Eigen::Index p = -1;
    double worst = -tol::kPrimalFeas;
    for (Eigen::Index i = 0; i < nc; ++i) {
      if (!usable[static_cast<std::size_t>(i)]) continue;
      if (std::find(active.begin(), active.end(), static_cast<int>(i)) != active.end()) continue;
      const double s = Nall.col(i).dot(z) - bn[i];
      if (s < worst) {
        worst = s;
        p = i;
      }
    }
    if (p < 0) break;  // primal feasible and dual feasible: optimal
    double up = 0.0;   // multiplier of the constraint being added
    // Step 2: move until p becomes active, dropping blocking constraints.
    while (true) {
      if (++it > max_iterations) {
        sol.status = QpStatus::MaxIterations;
        sol.z = z;
        sol.iterations = it;
        return sol;
      }
      const Eigen::MatrixXd N = active_normals();
      const Directions dir = directions(J, N, Nall.col(p));
      // Dual step length: the first active multiplier to reach zero.
      double t1 = kInf;
      std::size_t k_drop = 0;
      for (Eigen::Index j = 0; j < dir.r.size(); ++j) {
        if (dir.r[j] > tol::kZero) {
          const double t = u[j] / dir.r[j];
          if (t < t1) {
            t1 = t;
            k_drop = static_cast<std::size_t>(j);
          }
        }
      }
      const double zn = dir.z.dot(Nall.col(p));
      const double slack = Nall.col(p).dot(z) - bn[p];
      const double t2 = dir.z.norm() > tol::kZero && zn > tol::kZero ? -slack / zn : kInf;
      const double t = std::min(t1, t2);
      if (t == kInf) {  // no step can satisfy p: primal infeasible
        sol.status = QpStatus::Infeasible;
        sol.z = z;
        sol.iterations = it;
        return sol;
      }
      if (t2 == kInf) {  // partial step in the dual space only
        if (dir.r.size() > 0) u -= t * dir.r;
        up += t;
        drop(k_drop);
        continue;
      }
      z += t * dir.z;
      if (dir.r.size() > 0) u -= t * dir.r;
      up += t;
      if (t == t2) {  // full step: p joins the active set
        active.push_back(static_cast<int>(p));
        u.conservativeResize(u.size() + 1);
        u[u.size() - 1] = up;
        break;
      }
      drop(k_drop);
    }
  }

  sol.status = QpStatus::Optimal;
  sol.z = z;
  sol.iterations = it;
  for (std::size_t j = 0; j < active.size(); ++j) {
    sol.lambda[active[j]] = std::max(0.0, u[static_cast<Eigen::Index>(j)]) / scale[active[j]];
  }
  sol.active.assign(active.begin(), active.end());
  std::sort(sol.active.begin(), sol.active.end());
  sol.objective = 0.5 * z.dot(H * z) + f.dot(z);
  return sol;
}

}  // namespace plcbc
