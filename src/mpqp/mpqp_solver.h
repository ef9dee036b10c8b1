#pragma once
#include <cstddef>
#include <vector>

#include "control/condense.h"
#include "mpqp/critical_region.h"

namespace plcbc {

/// Every knob of the explicit solver, with its default.
struct MpqpSettings {
  int threads = 0;                       // worker threads; 0 = all cores (result is the same)
  double time_limit_s = 600;             // exceeded -> MpqpStatus::TimeLimit
  std::size_t region_limit = 1'000'000;  // exceeded -> MpqpStatus::RegionLimit
};

enum class MpqpStatus { Solved, TimeLimit, RegionLimit, EmptyParameterSet, Infeasible };
const char* to_string(MpqpStatus s);

/// Solver statistics, built in one place by the solver.
struct MpqpInfo {
  MpqpStatus status = MpqpStatus::Solved;
  double solve_time_s = 0.0;
  std::size_t n_regions = 0;
  std::size_t n_lps = 0;       // LPs solved (Chebyshev, redundancy, feasibility)
  std::size_t n_explored = 0;  // candidate active sets examined
  int threads = 1;
};

struct MpqpSolution {
  std::vector<CriticalRegion> regions;  // in a canonical order (sorted by active set)
  MpqpInfo info;
};

/// Finds every full-dimensional critical region of `qp` inside its parameter box by exploring
/// neighbouring active sets. The region set and order are identical for any thread count.
MpqpSolution solve_mpqp(const MpQp& qp, const MpqpSettings& settings = {});

}  // namespace plcbc
