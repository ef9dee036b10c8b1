#pragma once
#include <Eigen/Dense>
#include <cstddef>
#include <cstdint>

#include "pwa/pwa_law.h"

namespace plcbc {

/// States at which a clone is compared with its law; each matrix holds one state per column.
struct VerificationPoints {
  Eigen::MatrixXd box;      // uniform in the parameter box [theta_min, theta_max]
  Eigen::MatrixXd facet;    // Chebyshev centres projected onto their own region's facets (ties)
  Eigen::MatrixXd outside;  // in the box grown by 25% per side, one coordinate pushed outside
  std::size_t size() const {
    return static_cast<std::size_t>(box.cols() + facet.cols() + outside.cols());
  }
};

/// `samples` states in all, seeded: 10% outside the box, up to 20% on facets (every facet once
/// before any twice), the rest in the box. Throws InputError if the parameter box is not finite.
VerificationPoints verification_points(const PwaLaw& law, std::size_t samples, std::uint64_t seed);

}  // namespace plcbc
