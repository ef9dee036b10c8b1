#pragma once
// Test oracle for explicit solutions: samples the parameter box and compares each region
// lookup with the online QP (solve_qp) at the sample.
#include <Eigen/Dense>
#include <algorithm>
#include <random>
#include <set>
#include <vector>

#include "control/active_set_qp.h"
#include "control/condense.h"
#include "mpqp/mpqp_solver.h"

namespace plcbc::testing {

struct SampleReport {
  int feasible = 0;  // samples where the QP is feasible
  int holes = 0;     // feasible samples in no region
  int overlaps = 0;  // samples strictly inside two or more regions
  int outside = 0;   // infeasible samples inside some region (should be none)
  double max_law_error = 0.0;
  std::set<std::vector<int>> qp_active_sets;  // distinct optimal active sets of the online QP
};

inline double violation(const CriticalRegion& r, const Eigen::VectorXd& x) {
  return r.H.rows() ? (r.H * x - r.k).maxCoeff() : -1.0;
}

inline SampleReport sample_check(const MpQp& qp, const MpqpSolution& sol, int n_samples,
                                 unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> unif(0.0, 1.0);
  const Eigen::Index n = qp.theta_min.size();
  const Eigen::VectorXd f = qp.f.size() ? qp.f : Eigen::VectorXd::Zero(qp.H.rows());
  SampleReport rep;
  for (int s = 0; s < n_samples; ++s) {
    Eigen::VectorXd x(n);
    for (Eigen::Index j = 0; j < n; ++j) {
      x[j] = qp.theta_min[j] + unif(gen) * (qp.theta_max[j] - qp.theta_min[j]);
    }
    const QpSolution q = solve_qp(qp.H, qp.F.transpose() * x + f, qp.G, qp.W + qp.E * x);
    int containing = -1, n_interior = 0;
    for (std::size_t r = 0; r < sol.regions.size(); ++r) {
      const double v = violation(sol.regions[r], x);
      if (v <= 1e-9 && containing < 0) containing = static_cast<int>(r);
      if (v < -1e-9) ++n_interior;
    }
    if (q.status != QpStatus::Optimal) {
      if (containing >= 0 && violation(sol.regions[containing], x) < -1e-6) ++rep.outside;
      continue;
    }
    ++rep.feasible;
    rep.qp_active_sets.insert(q.active);
    if (containing < 0) {
      ++rep.holes;
      continue;
    }
    if (n_interior > 1) ++rep.overlaps;
    const CriticalRegion& r = sol.regions[static_cast<std::size_t>(containing)];
    const Eigen::VectorXd u = r.F * x + r.g;
    rep.max_law_error = std::max(rep.max_law_error, (u - q.z).cwiseAbs().maxCoeff());
  }
  return rep;
}

/// Independent count: the optimal active sets the online QP met that are no region's.
inline std::vector<std::vector<int>> missing_active_sets(const MpqpSolution& sol,
                                                         const SampleReport& rep) {
  std::set<std::vector<int>> found;
  for (const auto& r : sol.regions) found.insert(r.active_set);
  std::vector<std::vector<int>> missing;
  for (const auto& a : rep.qp_active_sets)
    if (found.count(a) == 0) missing.push_back(a);
  return missing;
}

}  // namespace plcbc::testing
