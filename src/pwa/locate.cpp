#include "pwa/locate.h"

#include <cmath>
#include <limits>
#include <string>

#include "common/errors.h"
#include "control/tolerances.h"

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
  int best = kOutside;
  double best_violation = std::numeric_limits<double>::infinity();
  for (std::size_t r = 0; r < law.regions.size(); ++r) {
    const CriticalRegion& cr = law.regions[r];
    const double v =
        cr.H.rows() > 0 ? (cr.H * x - cr.k).maxCoeff() : -std::numeric_limits<double>::infinity();
    if (v < best_violation) {  // strict: ties keep the lowest index
      best_violation = v;
      best = static_cast<int>(r);
    }
  }
  return best;
}

}  // namespace plcbc
