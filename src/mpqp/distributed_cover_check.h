#pragma once
#include <tbb/task_arena.h>

#include <vector>

#include "mpqp/cover_check.h"
#include "mpqp/rank_group.h"

namespace plcbc {

/// check_facets for the regions of one rank of a RankGroup (collective): `regions` and `index`
/// are the regions this rank owns (owner_of their active set). Each facet's FacetCheck, its
/// questions sent in rounds to the owners of their sets, which answer from their regions; a set
/// that is no region of its owner is classified here and, if weakly active, asked again of the
/// owner of its strong rows. So the reports are those check_facets gives with every rank's
/// regions in one process. One report list per region of `regions`.
std::vector<std::vector<FacetReport>> check_facets_on_ranks(
    const ScaledMpqp& sp, const std::vector<ThetaRegion>& regions, const RegionIndex& index,
    const RankGroup& group, tbb::task_arena& arena);

}  // namespace plcbc
