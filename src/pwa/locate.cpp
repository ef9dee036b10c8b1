#include "pwa/locate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "common/errors.h"
#include "common/tolerances.h"

namespace plcbc {

namespace {

void check_state(const PwaLaw& law, const Eigen::VectorXd& x) {
  if (x.size() != law.nx())
    throw InputError("state has " + std::to_string(x.size()) + " components, the law expects " +
                     std::to_string(law.nx()));
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (std::isnan(x(i))) throw InputError("state component " + std::to_string(i) + " is NaN");
}

}  // namespace

int locate_sequential(const PwaLaw& law, const Eigen::VectorXd& x) {
  check_state(law, x);
  for (std::size_t r = 0; r < law.regions.size(); ++r) {
    const CriticalRegion& cr = law.regions[r];
    bool inside = true;
    for (Eigen::Index i = 0; i < cr.H.rows() && inside; ++i)
      inside = cr.H.row(i).dot(x) <= cr.k(i) + tol::kContainment;
    if (inside) return static_cast<int>(r);
  }
  return kOutside;
}

int least_violation_region(const PwaLaw& law, const Eigen::VectorXd& x) {
  check_state(law, x);
  std::vector<double> v(law.regions.size());
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t r = 0; r < law.regions.size(); ++r) {
    const CriticalRegion& cr = law.regions[r];
    v[r] =
        cr.H.rows() > 0 ? (cr.H * x - cr.k).maxCoeff() : -std::numeric_limits<double>::infinity();
    least = std::min(least, v[r]);
  }
  for (std::size_t r = 0; r < v.size(); ++r)
    if (v[r] <= least + tol::kContainment) return static_cast<int>(r);
  return kOutside;  // no regions at all
}

Eigen::VectorXd law_safe_action(const PwaLaw& law, const Eigen::VectorXd& x, int* region,
                                bool* inside) {
  int r = locate_sequential(law, x);
  if (inside) *inside = r != kOutside;
  const bool outside = r == kOutside;
  if (outside) r = least_violation_region(law, x);
  if (r == kOutside) throw InputError("the law has no regions");
  if (region) *region = r;
  Eigen::VectorXd u = region_u0(law, r, x);
  if (outside) {
    if (law.problem.u_max.size() == u.size()) u = u.cwiseMin(law.problem.u_max);
    if (law.problem.u_min.size() == u.size()) u = u.cwiseMax(law.problem.u_min);
  }
  return u;
}

}  // namespace plcbc
