#pragma once
#include <cstddef>
#include <map>
#include <vector>

#include "mpqp/region_builder.h"
#include "mpqp/scaled_mpqp.h"

namespace plcbc {

/// The facet rule of the reference explorer, applied after the combinatorial exploration, so
/// that "Solved" means the same for both: every facet of every region lies on the box, on the
/// border of the feasible set, or is crossed into a region of the law.
enum class FacetCover : char {
  Box,         // a box row, or the step-out point lies outside the box
  Infeasible,  // the QP is infeasible just across: border of the feasible set
  Crossed,     // regions of the law cover the segment from the facet point q to the step-out
               // point p (or one holds the probe just across q)
  Uncovered,   // none of these: `across` lists the optimal sets found across, to explore
  QpFailed,    // the QP across did not converge (uncovered)
};

struct FacetReport {
  FacetCover kind = FacetCover::Box;
  std::vector<std::vector<int>> across;
};

/// The regions of a law by active set.
using RegionIndex = std::map<std::vector<int>, std::size_t>;

/// One report per facet of regions[r]. A facet is checked on the segment from its point q to
/// its step-out point p (step_out_point): covered by the textbook neighbour's region (the set
/// with the facet's row dropped or added), or with the region of the QP's optimal set at p and
/// those of the QP's sets in the gaps left (fill_segment); else a region must hold the probe
/// q + min_facet_step a_f. A set that is not in `index` is looked up without its weakly
/// active rows (classify_candidate).
std::vector<FacetReport> check_facets(const ScaledMpqp& sp,
                                      const std::vector<ThetaRegion>& regions,
                                      const RegionIndex& index, std::size_t r);

}  // namespace plcbc
