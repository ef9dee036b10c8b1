#include "envs/seeded_rng.h"

#include <cmath>

namespace plcbc {

double SeededRng::normal() {
  const double u1 = 1.0 - uniform01();  // (0, 1]: log is finite
  const double u2 = uniform01();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

}  // namespace plcbc
