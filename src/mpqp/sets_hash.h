#pragma once
#include <cstdint>
#include <vector>

#include "mpqp/critical_region.h"

namespace plcbc {

/// FNV-1a over the regions' active sets in their order (the solver's: sorted), a separator per
/// region: equal hashes mean the same region set (up to a collision), whatever the explorer,
/// the thread count or the number of ranks.
inline std::uint64_t sets_hash(const std::vector<CriticalRegion>& regions) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](std::uint64_t v) {
    h ^= v;
    h *= 1099511628211ull;
  };
  for (const CriticalRegion& r : regions) {
    for (int i : r.active_set) mix(static_cast<std::uint64_t>(i) + 1);
    mix(0);
  }
  return h;
}

}  // namespace plcbc
