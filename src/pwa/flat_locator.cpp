#include "pwa/flat_locator.h"

#include <cmath>
#include <limits>
#include <string>

#include "common/errors.h"
#include "common/tolerances.h"
#include "pwa/locate.h"

namespace plcbc {

namespace {

/// h'x - k of one packed row.
inline double row_violation(const double* row, const double* x, int n) {
  double s = -row[n];
  for (int j = 0; j < n; ++j) s += row[j] * x[j];
  return s;
}

}  // namespace

FlatLocator::FlatLocator(const PwaLaw& law) : nx_(law.nx()) {
  row_start_.reserve(law.regions.size() + 1);
  row_start_.push_back(0);
  for (const CriticalRegion& cr : law.regions) {
    for (Eigen::Index i = 0; i < cr.H.rows(); ++i) {
      for (int j = 0; j < nx_; ++j) rows_.push_back(cr.H(i, j));
      rows_.push_back(cr.k(i));
    }
    row_start_.push_back(row_start_.back() + cr.H.rows());
  }
}

int FlatLocator::locate(const double* x) const {
  const int n = nx_, w = nx_ + 1;
  for (int r = 0; r < n_regions(); ++r) {
    bool inside = true;
    for (std::int64_t i = row_start_[r]; i < row_start_[r + 1] && inside; ++i)
      inside = row_violation(&rows_[static_cast<std::size_t>(i * w)], x, n) <= tol::kContainment;
    if (inside) return r;
  }
  return kOutside;
}

int FlatLocator::least_violation(const double* x) const {
  const int n = nx_, w = nx_ + 1;
  // max_i (h_i x - k_i) of region r, or a value > bound as soon as one row exceeds the bound.
  auto violation = [&](int r, double bound) {
    double v = -std::numeric_limits<double>::infinity();
    for (std::int64_t i = row_start_[r]; i < row_start_[r + 1]; ++i) {
      v = std::max(v, row_violation(&rows_[static_cast<std::size_t>(i * w)], x, n));
      if (v > bound) break;
    }
    return v;
  };
  // Pass 1: the least violation (pruned at the best so far). Pass 2: the lowest region within
  // kContainment of it (pruned at that threshold), as least_violation_region decides.
  double least = std::numeric_limits<double>::infinity();
  for (int r = 0; r < n_regions(); ++r) least = std::min(least, violation(r, least));
  const double threshold = least + tol::kContainment;
  for (int r = 0; r < n_regions(); ++r)
    if (violation(r, threshold) <= threshold) return r;
  return kOutside;  // no regions
}

int FlatLocator::safe_region(const Eigen::VectorXd& x, bool* inside) const {
  if (x.size() != nx_)
    throw InputError("state has " + std::to_string(x.size()) + " components, the law expects " +
                     std::to_string(nx_));
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (std::isnan(x(i))) throw InputError("state component " + std::to_string(i) + " is NaN");
  int r = locate(x.data());
  if (inside) *inside = r != kOutside;
  if (r == kOutside) r = least_violation(x.data());
  return r;
}

}  // namespace plcbc
