#include "pwa/bst.h"

#include <climits>
#include <cmath>
#include <string>

#include "common/errors.h"
#include "common/tolerances.h"
#include "pwa/least_violation.h"

namespace plcbc {

namespace {

bool region_contains(const BstTree& t, int r, const double* x) {
  const int n = t.nx;
  for (std::int32_t i = t.row_start[r]; i < t.row_start[r + 1]; ++i)
    if (row_violation(&t.rows[static_cast<std::size_t>(i) * (n + 1)], x, n) > tol::kContainment)
      return false;
  return true;
}

}  // namespace

int BstTree::locate(const double* x) const {
  const int n = nx;
  std::int32_t pending[64];  // right children of slab nodes still to visit (<= one per depth)
  int n_pending = 0;
  int best = INT_MAX;
  std::int32_t ref = root;
  for (;;) {
    while (ref >= 0) {
      const double* p = &plane[static_cast<std::size_t>(ref) * (n + 1)];
      double s = -p[n];
      for (int j = 0; j < n; ++j) s += p[j] * x[j];
      // Rare case first: inside the slab search both children (right one later).
      if (std::abs(s) <= band) pending[n_pending++] = child[2 * ref + 1];
      // Branch-free descent: with the slab handled, the sign picks the child.
      ref = child[2 * ref + (s > band ? 1 : 0)];
    }
    const std::int32_t leaf = -(ref + 1);
    for (std::int32_t i = leaf_start[leaf]; i < leaf_start[leaf + 1]; ++i) {
      const int r = leaf_regions[i];
      if (r >= best) break;
      if (region_contains(*this, r, x)) {
        best = r;
        break;
      }
    }
    if (n_pending == 0) break;
    ref = pending[--n_pending];
  }
  return best == INT_MAX ? kOutside : best;
}

int BstTree::locate(const Eigen::VectorXd& x) const {
  if (x.size() != nx)
    throw InputError("state has " + std::to_string(x.size()) + " components, the law expects " +
                     std::to_string(nx));
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (std::isnan(x(i))) throw InputError("state component " + std::to_string(i) + " is NaN");
  return locate(x.data());
}

}  // namespace plcbc
