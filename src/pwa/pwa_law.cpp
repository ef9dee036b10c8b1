#include "pwa/pwa_law.h"

#include "common/errors.h"
#include "common/tolerances.h"
#include "pwa/kkt_certificate.h"

namespace plcbc {

void confirm_fine_law(PwaLaw& law, int threads) {
  const bool fine = law.info.min_normalised_radius < tol::kFineRegionRadius;
  const bool large = law.info.max_normalised_rhs > tol::kLargeRowRhs;
  if (law.info.status != MpqpStatus::Solved || !(fine || large)) return;
  KktCertifySettings ks;
  ks.threads = threads;
  const KktCertificate c = certify_kkt(law, ks);
  law.info.kkt_failed_regions = c.failed_regions;
  if (!c.passed()) law.info.status = MpqpStatus::Incomplete;
}

PwaLaw solve_law(const ParametricProblem& problem, const MpqpSettings& settings) {
  MpqpSolution sol = solve_mpqp(problem.mpqp(), settings);
  PwaLaw law{problem, std::move(sol.regions), sol.info};
  confirm_fine_law(law, settings.threads);
  return law;
}

PwaLaw solve_complete_law(const ParametricProblem& problem, const std::string& what,
                          const MpqpSettings& settings) {
  PwaLaw law = solve_law(problem, settings);
  if (law.info.status != MpqpStatus::Solved)
    throw InputError("explicit MPC of " + what + " did not finish: " + to_string(law.info.status));
  return law;
}

Eigen::VectorXd region_u0(const PwaLaw& law, int r, const Eigen::VectorXd& x) {
  const CriticalRegion& cr = law.regions[static_cast<std::size_t>(r)];
  const int m = law.nu();
  return cr.F.topRows(m) * x + cr.g.head(m);
}

}  // namespace plcbc
