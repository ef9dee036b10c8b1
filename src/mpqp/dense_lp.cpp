#include "mpqp/dense_lp.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "common/tolerances.h"
#include "mpqp/householder.h"

namespace plcbc::dense_lp {
namespace {

using mpqp_detail::reflect;

using SmallMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxVariables,
                  kMaxVariables>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxVariables, 1>;

// Per-thread storage of the m-sized vectors (one LP per region build: no allocation per LP).
struct Workspace {
  Eigen::VectorXd slack, rate, row_norm;
  std::vector<char> in_working_set;
};

Workspace& workspace(Eigen::Index m) {
  thread_local Workspace ws;
  if (ws.slack.size() < m) {
    ws.slack.resize(m);
    ws.rate.resize(m);
    ws.row_norm.resize(m);
  }
  ws.in_working_set.assign(static_cast<std::size_t>(m), 0);
  return ws;
}

}  // namespace

Result maximise(const Eigen::Ref<const Eigen::MatrixXd>& A,
                const Eigen::Ref<const Eigen::VectorXd>& b,
                const Eigen::Ref<const Eigen::VectorXd>& c,
                const Eigen::Ref<const Eigen::VectorXd>& y0) {
  Result out;
  const Eigen::Index m = A.rows(), p = A.cols();
  out.y = y0;
  if (p == 0 || p > kMaxVariables) return out;
  Workspace& ws = workspace(m);
  auto slack = ws.slack.head(m);
  auto rate = ws.rate.head(m);
  auto row_norm = ws.row_norm.head(m);
  slack.noalias() = b - A * out.y;
  row_norm = A.rowwise().norm();
  const double c_norm = c.norm();
  if (!(c_norm > 0.0)) return out;

  Eigen::Index working[kMaxVariables];
  Eigen::Index w = 0;
  // Householder QR of the working rows as columns, A_W' = Q R (reflectors below the diagonal of
  // F, R on and above it, as Eigen's HouseholderQR stores them), kept across iterations: a row
  // entering appends one column (the earlier reflectors applied to it), a row leaving keeps
  // the columns before it factorised. qtc.col(k) = H_{k-1} ... H_0 c (the prefix of k columns).
  SmallMatrix F(p, p);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxVariables,
                kMaxVariables + 1>
      qtc(p, p + 1);
  SmallVector tau(p), d(p), lambda(p);
  qtc.col(0) = c;
  Eigen::Index factored = 0;
  // Dantzig's rule (most negative multiplier) first; Bland's (smallest row index) once the
  // iterations suggest a cycle at a degenerate vertex.
  const int bland_after = static_cast<int>(2 * (m + p));
  const int max_iterations = static_cast<int>(6 * (m + p) + 20);
  while (out.iterations++ < max_iterations) {
    // Projection d of c onto the null space of A_W, and the multipliers of c = A_W' lambda.
    for (; factored < w; ++factored) {
      const Eigen::Index k = factored;
      auto col = F.col(k);
      col = A.row(working[k]).transpose();
      for (Eigen::Index h = 0; h < k; ++h) {
        reflect(col.data() + h, F.col(h).data() + h + 1, p - h, tau[h]);
      }
      double beta = 0.0;
      col.tail(p - k).makeHouseholderInPlace(tau[k], beta);
      F(k, k) = beta;
      qtc.col(k + 1) = qtc.col(k);
      reflect(qtc.col(k + 1).data() + k, F.col(k).data() + k + 1, p - k, tau[k]);
    }
    if (w == 0) {
      d = c;
    } else {
      lambda.head(w) = qtc.col(w).head(w);
      for (Eigen::Index i = w - 1; i >= 0; --i) {  // R lambda = (Q'c)_{1..w}
        lambda[i] /= F(i, i);
        for (Eigen::Index r = 0; r < i; ++r) lambda[r] -= lambda[i] * F(r, i);
      }
      d = qtc.col(w);
      d.head(w).setZero();
      for (Eigen::Index h = w - 1; h >= 0; --h) {
        reflect(d.data() + h, F.col(h).data() + h + 1, p - h, tau[h]);
      }
    }
    const double d_norm = d.norm();
    if (w < p && d_norm > tol::kDenseLpDirection * c_norm) {
      // Ratio test: the first row the move y + t d reaches (ties: the lower index).
      rate.noalias() = A * d;
      Eigen::Index enter = -1;
      double t_best = std::numeric_limits<double>::infinity();
      for (Eigen::Index i = 0; i < m; ++i) {
        if (ws.in_working_set[static_cast<std::size_t>(i)]) continue;
        // A row nearly parallel to d does not block it (it would make A_W ill-conditioned);
        // the final feasibility check catches the (bounded) drift this allows.
        if (!(rate[i] > tol::kDenseLpCosine * d_norm * row_norm[i])) continue;
        const double t = std::max(0.0, slack[i]) / rate[i];
        if (t < t_best) {
          t_best = t;
          enter = i;
        }
      }
      if (enter < 0) {
        out.status = Status::Unbounded;
        return out;
      }
      out.y += t_best * d;
      slack -= t_best * rate;
      working[w++] = enter;
      ws.in_working_set[static_cast<std::size_t>(enter)] = 1;
      continue;
    }
    // Stationary on W: optimal unless a multiplier is negative.
    Eigen::Index leave = -1;
    double most_negative = -tol::kDenseLpDual * c_norm;
    for (Eigen::Index k = 0; k < w; ++k) {
      if (!(lambda[k] < -tol::kDenseLpDual * c_norm)) continue;
      if (out.iterations > bland_after) {
        if (leave < 0 || working[k] < working[leave]) leave = k;
      } else if (lambda[k] < most_negative) {
        most_negative = lambda[k];
        leave = k;
      }
    }
    if (leave < 0) {
      const double excess = (A * out.y - b).maxCoeff();
      const double b_max = m > 0 ? b.cwiseAbs().maxCoeff() : 0.0;
      if (out.y.allFinite() && !(excess > tol::kPrimalFeas * (1.0 + b_max))) {
        out.status = Status::Optimal;
      }
      return out;
    }
    ws.in_working_set[static_cast<std::size_t>(working[leave])] = 0;
    for (Eigen::Index k = leave; k + 1 < w; ++k) working[k] = working[k + 1];
    --w;
    factored = std::min(factored, leave);
  }
  return out;  // iteration limit: Failed
}

}  // namespace plcbc::dense_lp
