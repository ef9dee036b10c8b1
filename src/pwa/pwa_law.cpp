#include "pwa/pwa_law.h"

namespace plcbc {

Eigen::VectorXd region_u0(const PwaLaw& law, int r, const Eigen::VectorXd& x) {
  const CriticalRegion& cr = law.regions[static_cast<std::size_t>(r)];
  const int m = law.nu();
  return cr.F.topRows(m) * x + cr.g.head(m);
}

}  // namespace plcbc
