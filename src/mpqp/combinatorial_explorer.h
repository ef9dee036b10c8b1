#pragma once
#include <cstddef>
#include <tbb/task_arena.h>

#include <functional>
#include <unordered_set>
#include <vector>

#include "mpqp/active_set_bits.h"
#include "mpqp/mpqp_solver.h"
#include "mpqp/rank_group.h"
#include "mpqp/scaled_mpqp.h"


namespace plcbc {

/// What one candidate active set is (the combinatorial explorer's test of a node).
enum class CandidateKind {
  Dependent,  // more rows than nv, or linearly dependent (LICQ fails): not a region
  Empty,      // its region has no interior (rows tightened by their round-off do not meet)
  Region,     // a full-dimensional critical region, every active row strongly active
  Redirect,   // full-dimensional, but some multiplier is zero on it: the region of `strong`
};

struct Candidate {
  CandidateKind kind = CandidateKind::Empty;
  std::vector<int> strong;  // Redirect: the set without the weakly active rows
  /// Dependent: the rows whose removal can make the set independent - those of its one linear
  /// dependency (a circuit), or every row if the set has more than one dependency.
  std::vector<int> circuit;
  std::size_t n_ldps = 0;
};

/// Classifies active set `active` (ascending rows of sp) with the affine KKT maps and one
/// least-distance problem in the parameter space: lambda_A(theta) >= 0, the inactive rows
/// feasible and the box, each tightened by the margin (no facets, no redundancy removal).
Candidate classify_candidate(const ScaledMpqp& sp, const std::vector<int>& active);

/// Explores the graph whose nodes are active sets and whose edges join sets that differ in
/// one row (ParametricDAQP, Arnstrom & Axehill, CDC 2024): a region or a weakly active set
/// leads to all its subsets by one row and all its supersets by one row (except adding a row
/// whose opposite row - G_j = -G_i - is in the set, or a row with G_i = 0: both dependent); a
/// dependent set leads to the subsets that drop a row of its dependency (the others stay
/// dependent); an empty set leads nowhere. Breadth-first by levels; a level is classified in
/// parallel in `arena` and merged in order, and the next level is sorted, so the result is the
/// same for any thread count. run() may be called again with more starting sets: the sets
/// explored before are remembered.
/// With a RankGroup of K > 1 ranks, each set belongs to rank owner_of(set, K): a rank classifies
/// the sets of the level it owns, remembers only its own explored sets and keeps only its own
/// regions; the sets it reaches that another rank owns are sent to that rank at the end of the
/// level (one exchange per level), which drops those it has explored. The levels are the same
/// sets as in one process, so the regions of all ranks together are one process's regions.
class CombinatorialExplorer {
 public:
  CombinatorialExplorer(const ScaledMpqp& sp, const MpqpSettings& settings,
                        std::function<bool()> out_of_time, tbb::task_arena& arena,
                        const RankGroup* group = nullptr);

  /// Explores from those of `starts` not explored yet; Solved (nothing left), TimeLimit or
  /// RegionLimit.
  MpqpStatus run(const std::vector<std::vector<int>>& starts);

  /// Active sets of the regions found (ascending rows), in discovery order (with a RankGroup:
  /// those this rank owns).
  const std::vector<std::vector<int>>& regions() const { return regions_; }
  std::size_t n_explored = 0, n_ldps = 0, n_dependent = 0, n_empty = 0, n_redirected = 0;
  /// With a RankGroup, per exchange (the starting sets', then one after each level; each run()
  /// appends its own): the bytes of active sets this rank sent to others, and the candidates
  /// of the level it classified before (0 for the starting sets).
  std::vector<std::uint64_t> sent_bytes_per_level, explored_per_level;

 private:
  void visit(const ActiveSetBits& b, std::vector<ActiveSetBits>& queue);
  /// Sends the sets queued for other ranks and visits those received into `queue`.
  void exchange(std::vector<ActiveSetBits>& queue);
  void subsets(const ActiveSetBits& b, const std::vector<int>& rows,
               std::vector<ActiveSetBits>& queue);
  void supersets(const ActiveSetBits& b, const std::vector<int>& rows,
                 std::vector<ActiveSetBits>& queue);

  const ScaledMpqp& sp_;
  const MpqpSettings& settings_;
  std::function<bool()> out_of_time_;
  tbb::task_arena& arena_;
  const RankGroup* group_;                        // null or one rank: every set is this rank's
  std::vector<std::vector<ActiveSetBits>> outbox_;  // per rank: sets it owns, found here
  std::vector<std::vector<int>> opposite_;  // per row: rows with the opposite G (dependent pair)
  std::vector<char> movable_;               // G_i != 0 (a pure parameter row is never active)
  std::unordered_set<ActiveSetBits, ActiveSetBitsHash> explored_;
  std::vector<std::vector<int>> regions_;
};

}  // namespace plcbc
