#pragma once
// The MPC safety filter (control/safety_filter.h) in explicit form: the explicit laws of its two
// QPs over theta = (x, u), located instead of solved.
#include <Eigen/Dense>
#include <memory>

#include "control/safety_filter.h"
#include "mpqp/mpqp_solver.h"
#include "pwa/locate.h"
#include "pwa/pwa_law.h"

namespace plcbc {

/// SafetyFilter::filter by point location, for FilterOutside::Pass (the least-violation input
/// is a QP of its own):
///   c = u clipped to the input bounds; theta = (x, c);
///   theta in a region of the accept law         -> Accepted, u0 = c;
///   else in region r of the projection law      -> Projected, u0 = clip(u0_r(theta));
///   else                                        -> Outside, u0 = c.
/// The accept law's regions cover exactly the (x, c) whose constraints stay feasible with u0 = c,
/// and the projection law is the projection QP's minimiser, so on the parameter box this is the
/// online filter up to the tie at a region's border (within tol::kContainment, where both
/// answers agree to the projection's rho term). x beyond the MPC's box counts as Outside.
class ExplicitFilter {
 public:
  /// Laws of filter.accept_problem() and filter.projection_problem() (InputError otherwise).
  ExplicitFilter(PwaLaw accept, PwaLaw projection);

  FilterResult filter(const Eigen::VectorXd& x, const Eigen::VectorXd& u) const;

  const PwaLaw& accept_law() const { return accept_; }
  const PwaLaw& projection_law() const { return projection_; }

 private:
  PwaLaw accept_, projection_;
  std::unique_ptr<PointLocator> accept_locator_, projection_locator_;
  Eigen::VectorXd u_min_, u_max_;
};

/// Both laws solved by solve_law (the project's mpQP engine) under `settings`; check each law's
/// info.status (a time or region limit gives a partial law). InputError for a filter that is not
/// FilterOutside::Pass and as SafetyFilter::accept_problem.
struct ExplicitFilterLaws {
  PwaLaw accept, projection;
};
ExplicitFilterLaws solve_explicit_filter(const SafetyFilter& filter,
                                         const MpqpSettings& settings = {});

}  // namespace plcbc
