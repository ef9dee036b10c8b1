#pragma once
#include "clone/plcbc_network.h"
#include "pwa/pwa_law.h"

namespace plcbc {

/// The exact clone of an explicit law, with no training (paper Section 4.2): location weights
/// -H_r and biases k_r stacked in region order, policy weights F_r(0:m,:) and biases g_r(0:m),
/// input bounds from law.problem (missing bounds -> +-inf). Throws InputError naming the region
/// and field if the law is empty or mis-sized.
PlcbcNetwork build_clone(const PwaLaw& law);

}  // namespace plcbc
