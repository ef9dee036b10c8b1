#pragma once
#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <string>

#include "common/errors.h"

namespace plcbc::rl {

/// Uniform in [0, 1) from the 53 high bits of one draw (portable, stateless).
inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}
/// Standard normal by Box-Muller from two draws. Unlike std::normal_distribution it keeps no
/// cached value, so the generator alone is the whole random state (what checkpoints store).
inline double gaussian(std::mt19937_64& rng) {
  const double u1 = 1.0 - uniform01(rng);  // (0, 1]
  const double u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

/// SplitMix64 finaliser: decorrelates seeds derived from (seed, episode, stream).
inline std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t a, std::uint64_t b = 0) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (a + 1) + 0xBF58476D1CE4E5B9ULL * (b + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
/// Env seed of training episode `episode` of a run seeded with `seed`.
inline std::uint64_t episode_seed(std::uint64_t seed, std::int64_t episode) {
  return mix_seed(seed, static_cast<std::uint64_t>(episode), 1);
}

inline std::string rng_to_string(const std::mt19937_64& rng) {
  std::ostringstream s;
  s << rng;
  return s.str();
}
inline void rng_from_string(std::mt19937_64& rng, const std::string& text) {
  std::istringstream s(text);
  std::mt19937_64 loaded;
  if (!(s >> loaded)) throw InputError("checkpoint: a random generator state is unreadable");
  rng = loaded;
}

}  // namespace plcbc::rl
