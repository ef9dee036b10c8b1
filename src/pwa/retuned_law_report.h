#pragma once
// What still holds when a law's per-region u0 = F_r x + g_r is replaced (a fine-tuned law on the
// MPC law's regions, `plcbc deploy`): per region, by LP over the region, whether the unclipped
// u0 stays within the input bounds, whether the one-step prediction x+ = A x + B u0 + c stays
// within the state bounds, and how far F_r, g_r moved from the original law's.
#include <nlohmann/json.hpp>
#include <vector>

#include "pwa/pwa_law.h"

namespace plcbc {

struct RetunedRegion {
  Eigen::VectorXd u_low, u_high;  // min and max of each input of u0 over the region (unclipped)
  bool u_within = true;           // u_min - kPrimalFeas <= u0 <= u_max + kPrimalFeas everywhere
  double u_excess = 0.0;          // the largest excess beyond an input bound (0 if within)
  double x_excess = 0.0;          // the largest excess of x+ beyond a finite state bound
  bool x_within = true;           // x_excess <= kPrimalFeas
  double dF = 0.0, dg = 0.0;      // max |entry| of F_r - F_mpc (u0 rows) and of g_r - g_mpc
  double dF_norm = 0.0;           // Frobenius norm of F_r - F_mpc
  bool lp_failed = false;         // an LP did not end optimal (then the flags above are false)
};

struct RetunedLawReport {
  std::vector<RetunedRegion> regions;
  int u_within = 0, x_within = 0, lp_failures = 0;  // counts of regions
  double worst_u_excess = 0.0, worst_x_excess = 0.0, max_dF = 0.0, max_dg = 0.0;
};

/// `tuned` must have `original`'s regions (same count and H, k) and an MPC problem; InputError
/// otherwise.
RetunedLawReport retuned_law_report(const PwaLaw& original, const PwaLaw& tuned);

/// The summary (counts and worst values) and, with `per_region`, one object per region.
nlohmann::json to_json(const RetunedLawReport& r, bool per_region);

}  // namespace plcbc
