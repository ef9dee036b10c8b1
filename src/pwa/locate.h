#pragma once
#include <Eigen/Dense>
#include <memory>
#include <string>

#include "pwa/pwa_law.h"

namespace plcbc {

/// Returned by point location for a state that no region contains.
inline constexpr int kOutside = -1;

/// Point-location strategies behind one contract (PointLocator). Every one returns the same
/// region for every state: the tie rule below, and outside the domain the least-violation rule
/// (pwa/least_violation.h).
///   Sequential  the reference: every region in index order (Eigen, on the law itself);
///   Flat        the same scan over all rows packed in one array, early exit (pwa/flat_locator.h);
///   Bst         binary search tree (pwa/bst.h): < 100 ns on small laws, does not scale to 12-D;
///   ActiveSet   the online QP's active set, hashed to its region, confirmed by a membership
///               check; exact fallback to Flat (pwa/active_set_locator.h). Large laws.
enum class Locator { Sequential, Flat, Bst, ActiveSet };

const char* to_string(Locator l);
/// "sequential", "flat", "bst", "active-set" (also "auto" -> default_locator(law)); else
/// InputError naming `what`.
Locator locator_from_name(const std::string& name, const PwaLaw& law, const std::string& what);

/// The locator that fits the law: Bst for small laws (at most kBstMaxRegionsPlanar regions in
/// 1-D or 2-D, kBstMaxRegions in higher dimension: the tree builds in about a second and
/// answers in ~100 ns), else ActiveSet (one small QP, whatever the number of regions). The BST
/// build grows fast with the dimension (measured: 2,405 regions in 4-D took 29 s; on 70k
/// regions in 12-D it never finishes), so it is never the default there.
inline constexpr int kBstMaxRegionsPlanar = 5000;
inline constexpr int kBstMaxRegions = 300;
Locator default_locator(const PwaLaw& law);

/// Tie rule (shared facets): the answer is the LOWEST region index r with
/// H_r x <= k_r + tol::kContainment. Every locator (sequential, flat, BST, active set, the
/// network clone, the C export) returns exactly this region, or kOutside when there is none.
int locate_sequential(const PwaLaw& law, const Eigen::VectorXd& x);

/// least_violation_rule (pwa/least_violation.h) over the law's regions: the "safe answer"
/// outside the domain. For a state inside the domain it is a containing region.
int least_violation_region(const PwaLaw& law, const Eigen::VectorXd& x);

class FlatLocator;
class BstTree;
class ActiveSetLocator;

/// One point-location contract over the strategies of `Locator`. Built once per law (the
/// structures are copies: the locator does not need the law afterwards, except Sequential,
/// which reads `law` and needs it to outlive the locator). Thread-safe for queries.
class PointLocator {
 public:
  PointLocator(const PwaLaw& law, Locator kind);
  explicit PointLocator(const PwaLaw& law) : PointLocator(law, default_locator(law)) {}
  ~PointLocator();
  PointLocator(PointLocator&&) noexcept;
  PointLocator& operator=(PointLocator&&) noexcept;

  Locator kind() const { return kind_; }
  int nx() const { return nx_; }
  int n_regions() const { return n_regions_; }

  /// The tie rule: lowest containing region, else kOutside. Checks size and NaN (InputError).
  int locate(const Eigen::VectorXd& x) const;
  /// The least-violation rule (a containing region inside the domain).
  int least_violation(const Eigen::VectorXd& x) const;
  /// locate(x), else least_violation(x); `inside` (optional) tells which.
  int safe_region(const Eigen::VectorXd& x, bool* inside = nullptr) const;

 private:
  Locator kind_;
  int nx_ = 0, n_regions_ = 0;
  const PwaLaw* law_ = nullptr;  // Sequential only
  std::unique_ptr<FlatLocator> flat_;
  std::unique_ptr<BstTree> bst_;
  std::unique_ptr<ActiveSetLocator> active_set_;
};

/// When the safe action is clipped to [u_min, u_max].
///   OutsideOnly  only outside the domain (inside, the law's u0 already satisfies the bounds
///                up to round-off): the law's exact answer; what the clone reproduces.
///   Always       always (an actuator never sees u0 beyond its bounds, even by 1e-12): the MPC
///                baseline and the supervised labels of rl/.
enum class Clip { OutsideOnly, Always };

/// The law's action everywhere: inside the domain the tie-rule region's u0, outside the
/// least-violation region's u0, clipped as `clip` says. `region` and `inside` (optional) report
/// which region and case applied. InputError for a NaN or wrong-size state or a law without
/// regions.
Eigen::VectorXd safe_action(const PwaLaw& law, const PointLocator& locator,
                            const Eigen::VectorXd& x, Clip clip, int* region = nullptr,
                            bool* inside = nullptr);

/// safe_action with the Sequential locator and Clip::OutsideOnly (the reference answer).
Eigen::VectorXd law_safe_action(const PwaLaw& law, const Eigen::VectorXd& x, int* region = nullptr,
                                bool* inside = nullptr);

}  // namespace plcbc
