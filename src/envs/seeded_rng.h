#pragma once
#include <cstdint>
#include <random>

namespace plcbc {

/// The envs' random source: std::mt19937_64 seeded with the episode seed. It is NOT numpy's
/// PCG64, so an episode matches Gymnasium's in its dynamics, not in its random draws.
/// uniform() is built from the raw 64-bit output (53 high bits), not from
/// std::uniform_real_distribution, so draws are identical across standard libraries.
class SeededRng {
 public:
  explicit SeededRng(std::uint64_t seed = 0) : engine_(seed) {}
  void seed(std::uint64_t s) { engine_.seed(s); }
  /// Uniform in [0, 1).
  double uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [low, high), computed as numpy does: low + (high - low) * U[0, 1).
  double uniform(double low, double high) { return low + (high - low) * uniform01(); }
  /// Standard normal by Box-Muller (portable; one draw per call).
  double normal();

 private:
  std::mt19937_64 engine_;
};

}  // namespace plcbc
