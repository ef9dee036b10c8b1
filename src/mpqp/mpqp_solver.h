#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "control/condense.h"
#include "mpqp/critical_region.h"
#include "mpqp/solver_tolerances.h"

namespace plcbc {

class RankGroup;  // mpqp/rank_group.h

/// The explorer behind solve_mpqp (docs/mpqp.md).
///  Combinatorial: active sets that differ by one row, each tested by one least-distance
///    problem in the parameter space (ParametricDAQP-style); facets only for the output.
///  FacetLdp: the reference's facet-crossing explorer with the facets found by LDP instead of
///    LP (lp::RedundancyTest::Ldp): same exploration and completeness rule, fewer LPs.
///  Reference: the facet-crossing explorer (Chebyshev LP, facets by LP, a step across each
///    facet), kept to cross-check the others.
enum class MpqpAlgorithm { Combinatorial, FacetLdp, Reference };
const char* to_string(MpqpAlgorithm a);
/// "combinatorial" or "reference"; nullopt for anything else.
std::optional<MpqpAlgorithm> parse_mpqp_algorithm(const std::string& name);

/// Every knob of the explicit solver, with its default.
struct MpqpSettings {
  /// FacetLdp: same region set, facets and status as Reference on every shipped config and
  /// test problem, about 2x faster (docs/mpqp.md).
  MpqpAlgorithm algorithm = MpqpAlgorithm::FacetLdp;
  int threads = 0;                       // worker threads; 0 = all cores (result is the same)
  double time_limit_s = 600;             // exceeded -> MpqpStatus::TimeLimit
  std::size_t region_limit = 1'000'000;  // exceeded -> MpqpStatus::RegionLimit
  /// Look for regions thinner than the facet step: explore the textbook neighbour across a
  /// facet also when the step-out point lies beyond it, and probe just across every facet the
  /// check finds uncrossed. Off is the first explorer, which lost such regions; kept to show
  /// that the facet check reports them (status Incomplete).
  bool search_thin_regions = true;
  MpqpTolerances tolerances;  // the solver's numerical decisions (defaults: common/tolerances.h)
  /// Called after each level of the exploration with the regions found so far and the seconds
  /// since the start (a progress display); empty: not called. Runs on the calling thread.
  std::function<void(std::size_t regions, double seconds)> on_level;
  /// The ranks the solve is split over (docs/mpqp.md, "Running under MPI"); null or one rank:
  /// this process alone. More than one: the combinatorial explorer only (another algorithm
  /// throws InputError), every rank calls solve_mpqp with the same problem and settings, and
  /// rank 0 receives the law.
  const RankGroup* ranks = nullptr;
};

/// Solved: the exploration ended and every facet of every region is either on the border of the
/// feasible set (or the box) or crossed into a region of the law (MpqpInfo::facets_uncovered
/// is 0). Incomplete: the exploration ended but some facets lead nowhere (holes possible), or
/// (set by confirm_fine_law) a law with regions finer than the solver's tolerances failed
/// its KKT certificate.
enum class MpqpStatus { Solved, Incomplete, TimeLimit, RegionLimit, EmptyParameterSet, Infeasible };
const char* to_string(MpqpStatus s);

/// Solver statistics, built in one place by the solver.
struct MpqpInfo {
  MpqpStatus status = MpqpStatus::Solved;
  double solve_time_s = 0.0;
  std::size_t n_regions = 0;
  std::size_t n_lps = 0;       // LPs solved (Chebyshev, redundancy, feasibility)
  std::size_t n_ldps = 0;      // least-distance problems (combinatorial explorer)
  MpqpAlgorithm algorithm = MpqpAlgorithm::FacetLdp;
  std::size_t n_explored = 0;  // candidate active sets examined
  int threads = 1;
  // Every examined candidate that gave no region, by reason (n_explored = n_regions + these).
  std::size_t n_dependent = 0;          // active rows linearly dependent (LICQ fails) or > n_vars
  std::size_t n_lower_dimensional = 0;  // region without interior (lp::has_interior)
  std::size_t n_empty = 0;              // region empty
  std::size_t n_redirected = 0;         // weakly active rows: the same region has a smaller name
  // The facet-completeness check, one entry per facet of every region (reference explorer;
  // the combinatorial one fills `facets` only: its completeness is the exhausted graph).
  std::size_t facets = 0;
  std::size_t facets_box = 0;         // a row of the parameter box, or ending at the box
  std::size_t facets_infeasible = 0;  // border of the feasible set: the QP is infeasible across
  std::size_t facets_crossed = 0;     // the point across lies in the neighbour's region
  std::size_t facets_uncovered = 0;   // none of these: the law may have a hole there
  std::size_t facets_qp_failed = 0;   // of the uncovered: the QP across did not converge
  /// The smallest Chebyshev radius of a region in the normalised parameters (infinity for no
  /// region): below tol::kFineRegionRadius the law is certified before it counts as solved
  /// (confirm_fine_law, pwa/pwa_law.h).
  double min_normalised_radius = std::numeric_limits<double>::infinity();
  /// The largest right-hand side of a unit constraint row over the normalised box
  /// (ScaledMpqp::max_rhs): above tol::kLargeRowRhs the solver's absolute tolerances are near
  /// its round-off, and the law is certified the same way.
  double max_normalised_rhs = 0.0;
  /// Regions that failed that certificate (0 if it did not run); > 0 makes the law Incomplete.
  std::size_t kkt_failed_regions = 0;
  /// FNV-1a of the sorted active sets (mpqp/sets_hash.h): equal for equal region sets.
  std::uint64_t sets_hash = 0;
  /// Solved on more than one rank (MpqpSettings::ranks); otherwise 1 and empty.
  int ranks = 1;
  std::vector<std::size_t> regions_per_rank;       // the regions each rank built; sum n_regions
  std::vector<double> peak_rss_mb_per_rank;        // each rank's peak memory at the end
  /// Per exchange of the explorer (the starting sets', then one after each level), all ranks
  /// together: the bytes of active sets sent, and the candidates classified before it.
  std::vector<std::uint64_t> sent_bytes_per_level, explored_per_level;
  std::uint64_t exchanged_bytes = 0;  // everything exchanged (sets, facet checks), all ranks
  std::vector<double> mpi_seconds_per_rank;  // in the ranks' calls: data moved, waiting
};

struct MpqpSolution {
  /// In a canonical order (sorted by active set). On more than one rank: on rank 0 only (the
  /// other ranks' solutions have the info, with the same status and counts, and no regions).
  std::vector<CriticalRegion> regions;
  MpqpInfo info;
};

/// Finds every full-dimensional critical region of `qp` inside its parameter box by exploring
/// neighbouring active sets. The region set and order are identical for any thread count.
/// This is the solver alone: a law's callers use solve_law (pwa/pwa_law.h), which also
/// KKT-certifies a Solved law finer than the solver resolves before it counts as solved.
MpqpSolution solve_mpqp(const MpQp& qp, const MpqpSettings& settings = {});

}  // namespace plcbc
