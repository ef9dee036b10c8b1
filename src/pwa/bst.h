#pragma once
#include <Eigen/Dense>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "pwa/locate.h"
#include "pwa/pwa_law.h"

namespace plcbc {

/// Every knob of the binary search tree, with its default.
struct BstSettings {
  int max_depth = 48;              // deepest internal node; deeper nodes become leaves (<= 63)
  int leaf_size = 1;               // a node with at most this many candidate regions is a leaf
  int split_candidates = 128;      // hyperplanes scored per node (an even stride over the
                                   // candidates' facets); more = shallower tree, slower build
  std::size_t max_nodes = 200000;  // internal-node budget (bounds build time and memory when
                                   // many regions straddle); then remaining nodes become leaves
  double band = 1e-6;              // half-width of the "search both children" slab around each
                                   // node's hyperplane (absolute, in state units); see docs/pwa.md
};

/// Figures of a built tree.
struct BstStats {
  std::size_t n_nodes = 0;  // internal nodes
  std::size_t n_leaves = 0;
  int depth = 0;                  // longest root-to-leaf path (internal nodes on it)
  std::size_t max_leaf_size = 0;  // candidate regions in the largest leaf
  double mean_leaf_size = 0.0;
  std::size_t leaf_entries = 0;  // total candidate entries over all leaves
  std::size_t n_lps = 0;         // LPs solved while building
  double build_seconds = 0.0;
};

/// Binary search tree over region hyperplanes (Tøndel, Johansen & Bemporad, Automatica 2003).
/// An internal node holds a hyperplane a'x = b (a facet of some candidate region, unit norm):
/// s = a'x - b < -band goes left, s > band goes right, a state inside the slab searches both.
/// A child keeps every candidate region that reaches within band/2 of its side (decided by LP,
/// with cheap sufficient tests first). A leaf lists candidates in ascending index and checks
/// containment, so the answer is exactly locate_sequential's (lowest containing index, or
/// kOutside); a state outside the domain is never given a wrong region.
/// All data are flat arrays (the C export writes them out as they are).
class BstTree {
 public:
  int nx = 0;
  /// Child reference: >= 0 an internal node, < 0 the leaf -(ref + 1).
  std::int32_t root = -1;
  std::vector<double> plane;               // per internal node: a (nx) then b
  std::vector<std::int32_t> child;         // per internal node: left then right child reference
  std::vector<std::int32_t> leaf_start;    // n_leaves + 1 offsets into leaf_regions
  std::vector<std::int32_t> leaf_regions;  // candidates per leaf, ascending
  std::vector<std::int32_t> row_start;     // per region: n_regions + 1 offsets into rows
  std::vector<double> rows;                // per region row: h (nx) then k
  double band = 0.0;
  int max_depth = 0;
  BstStats stats;

  /// No checks: x points at nx finite doubles.
  int locate(const double* x) const;
  /// Checks the size and NaN (InputError), then locate(x.data()).
  int locate(const Eigen::VectorXd& x) const;
};

BstTree build_bst(const PwaLaw& law, const BstSettings& settings = {});

}  // namespace plcbc
