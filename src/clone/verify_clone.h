#pragma once
#include <Eigen/Dense>
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>

#include "clone/plcbc_network.h"
#include "pwa/locate.h"
#include "pwa/pwa_law.h"

namespace plcbc {

struct CloneCheckSettings {
  std::size_t samples = 100000;    // states compared (see verification_points for the mix)
  std::uint64_t seed = 1;          // sampling seed
  double action_tolerance = 1e-9;  // largest accepted |u_net - u_law| (max norm)
};

/// Outcome of comparing a clone with its law, state by state, in float64.
struct CloneCheck {
  std::size_t samples = 0, box_samples = 0, facet_samples = 0, outside_samples = 0;
  std::size_t law_outside = 0;       // states no region contains (answered by least violation)
  std::size_t index_mismatches = 0;  // clone region != law region
  double max_action_error = 0.0;     // max over states of max_i |u_net - u_law|_i
  double action_tolerance = 0.0;
  bool passed = false;             // no index mismatch and max_action_error <= tolerance
  Eigen::VectorXd first_mismatch;  // a state with an index mismatch (empty if none)
};

/// Throws InputError if the network's sizes (regions, nx, nu) differ from the law's.
CloneCheck verify_clone(PlcbcNetwork& net, const PwaLaw& law, const CloneCheckSettings& s = {});

nlohmann::json to_json(const CloneCheck& c);

}  // namespace plcbc
