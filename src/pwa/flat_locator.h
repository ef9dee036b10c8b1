#pragma once
#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "pwa/pwa_law.h"

namespace plcbc {

/// Sequential point location over all regions' rows packed in one row-major array
/// [h_1 k_1 | h_2 k_2 | ...], scanned with early exit: a region is abandoned at its first
/// violated row. Same answers as locate_sequential and least_violation_region (pwa/locate.h),
/// several times faster on large laws because the scan is contiguous, and the only locator that
/// stays usable where the BST does not: on the 69,776-region, 12-D quadcopter law the BST hits
/// its node budget with leaves of ~40k candidates (docs/pwa.md), while this scan costs ~1 ms.
class FlatLocator {
 public:
  explicit FlatLocator(const PwaLaw& law);

  int nx() const { return nx_; }
  int n_regions() const { return static_cast<int>(row_start_.size()) - 1; }

  /// Lowest r with H_r x <= k_r + tol::kContainment, else kOutside. No checks: x has nx
  /// finite entries.
  int locate(const double* x) const;
  /// least_violation_region's rule (lowest index within kContainment of the least violation),
  /// with branch and bound: a region is abandoned once its running violation exceeds the bound.
  int least_violation(const double* x) const;
  /// locate(x), else least_violation(x). Checks size and NaN (InputError).
  int safe_region(const Eigen::VectorXd& x, bool* inside = nullptr) const;

 private:
  int nx_ = 0;
  std::vector<std::int64_t> row_start_;  // n_regions + 1 offsets into rows_ (in rows)
  std::vector<double> rows_;             // per row: h (nx) then k
};

}  // namespace plcbc
