#pragma once
#include <Eigen/Dense>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "pwa/flat_locator.h"
#include "pwa/pwa_law.h"

namespace plcbc {

/// Exact point location whose cost does not grow with the number of regions: the online QP
/// min 1/2 U'HU + (F'x + f)'U s.t. GU <= W + Ex (control/active_set_qp.h) gives the optimum
/// U*(x) and its multipliers; the regions that can contain x are those whose active set A lies
/// between the strongly active rows S (multiplier > eps) and the weakly active rows W
/// (slack <= eps), S <= A <= W. Each such A is looked up in a hash map (active set -> regions)
/// and confirmed by a membership check; the answer is the lowest confirmed index, which is
/// the tie rule (a region containing x within kContainment has KKT residuals far below eps,
/// so its active set is among the candidates when the rows of W are linearly independent).
/// Everything else falls back to the exact scan of FlatLocator, so the answer is always
/// locate_sequential's / least_violation_region's:
///   - the QP is infeasible (x outside the feasible set), x is not finite, or the QP fails;
///   - the rows of W are linearly dependent (degenerate point) or W \ S has more than
///     kMaxFree rows;
///   - no candidate contains x (a hole in the law, or a state just outside the domain);
///   - x is within tol::kRouteMargin of a facet of the region found (there the tie rule may need a
///     region the route did not propose: steep multiplier rows make the KKT residuals of a
///     region containing x within kContainment exceed eps);
///   - always, if more than max(kMinSuspects, kSuspectShare x regions) regions are suspects
///     (a law whose active sets mean nothing is still located exactly).
/// A suspect is a region whose stored active set is not the QP's at its Chebyshev centre
/// (checked once, when built; typically a sliver, whose centre has many weakly active rows):
/// the QP route cannot find it, so every query also checks each suspect by its rows.
/// Outside the domain the cost is therefore FlatLocator's (one pruned pass for the least
/// violation and one for the answer).
class ActiveSetLocator {
 public:
  explicit ActiveSetLocator(const PwaLaw& law);

  /// Same contracts as FlatLocator::locate / least_violation (no checks: nx finite doubles,
  /// `flat` built from the same law).
  int locate(const double* x, const FlatLocator& flat) const;
  int least_violation(const double* x, const FlatLocator& flat) const;

  /// The QP route alone: the lowest confirmed containing region, or kNoAnswer when the route
  /// does not apply (locate then falls back to the scan). For tests and the benchmark.
  static constexpr int kNoAnswer = -2;
  int qp_locate(const double* x, const FlatLocator& flat) const;

  static constexpr int kMaxFree = 8;  // candidates enumerated: at most 2^kMaxFree
  // Suspects allowed before the route is off: each costs one row scan per query.
  static constexpr int kMinSuspects = 64;
  static constexpr double kSuspectShare = 0.01;

  /// Regions the QP route cannot find (checked by their rows on every query), ascending.
  const std::vector<int>& suspects() const { return suspects_; }
  bool route_usable() const { return usable_; }

 private:
  /// The confirmed candidates' lowest containing index and the least violation among the
  /// candidates; false when the QP route does not apply (then the caller falls back).
  struct Candidates {
    int lowest_containing = -1;
    double least = 0.0;
    int least_region = -1;  // lowest candidate within kContainment of `least`
  };
  bool candidates(const double* x, const FlatLocator& flat, Candidates& out) const;
  /// The online QP at x: strongly active rows S and the other weakly active rows (W \ S);
  /// false when the QP route does not apply there (infeasible, degenerate, too many free rows).
  bool partition(const double* x, std::vector<int>& strong, std::vector<int>& free_rows) const;

  Eigen::MatrixXd H_, F_, G_, E_;
  Eigen::VectorXd f_, W_, g_norm_;
  double dual_scale_ = 1.0;
  bool usable_ = false;        // few enough suspects for the QP route (checked when built)
  std::vector<int> suspects_;  // regions whose active set the QP does not give at their centre
  std::unordered_map<std::uint64_t, std::vector<int>> by_hash_;  // hash(active set) -> regions
  std::vector<std::vector<int>> active_sets_;                    // per region
};

}  // namespace plcbc
