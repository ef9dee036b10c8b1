#pragma once
#include <cstdint>
#include <vector>

#include "pwa/pwa_law.h"

namespace plcbc {

/// Sequential point location over all regions' rows packed in one row-major array
/// [h_1 k_1 | h_2 k_2 | ...], scanned with early exit: a region is abandoned at its first
/// violated row. Same answers as locate_sequential and least_violation_region (pwa/locate.h),
/// several times faster on large laws because the scan is contiguous. Use it through
/// PointLocator (Locator::Flat); the active-set locator uses it for membership and fallback.
class FlatLocator {
 public:
  explicit FlatLocator(const PwaLaw& law);

  int nx() const { return nx_; }
  int n_regions() const { return static_cast<int>(row_start_.size()) - 1; }

  /// No checks below: x has nx finite entries.
  /// Lowest r with H_r x <= k_r + tol::kContainment, else kOutside.
  int locate(const double* x) const;
  /// least_violation_rule (pwa/least_violation.h), each region abandoned once its running
  /// violation exceeds the pass's bound.
  int least_violation(const double* x) const;
  /// max_i (H_r x - k_r)_i, or a value > bound as soon as one row exceeds `bound`.
  double violation(int r, const double* x, double bound) const;
  /// H_r x <= k_r + tol::kContainment.
  bool contains(int r, const double* x) const;
  /// max_i (H_r x - k_r)_i over region r's rows that are not a facet of the parameter box
  /// (h = +-e_j with k the box bound, exactly); -inf if there are none. For the active-set
  /// route's facet margin: no region lies beyond the box, so its facets need no margin.
  double violation_off_box(int r, const double* x) const;

 private:
  int nx_ = 0;
  std::vector<std::int64_t> row_start_;  // n_regions + 1 offsets into rows_ (in rows)
  std::vector<double> rows_;             // per row: h (nx) then k
  std::vector<char> box_row_;            // per row: 1 if it is a facet of the parameter box
};

}  // namespace plcbc
