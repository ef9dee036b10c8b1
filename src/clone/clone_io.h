#pragma once
#include <string>

#include "clone/plcbc_network.h"

namespace plcbc {

/// NET.pt is a torch::serialize archive holding everything needed to rebuild the network
/// without the law: "format" (long [2] = {kCloneMagic, kCloneVersion}), "H" [N_c, n], "k" [N_c],
/// "rows_per_region" (long [N_p]), "policy_weight" [N_p, m, n], "policy_bias" [N_p, m],
/// "u_min" [m], "u_max" [m], "location_frozen" (long [1]); all float64 unless noted.
inline constexpr int64_t kCloneMagic = 0x504C4342;  // "PLCB"
inline constexpr int64_t kCloneVersion = 1;

/// Atomic write; throws InputError if the path is not writable.
void save_clone(const PlcbcNetwork& net, const std::string& path);
/// Throws InputError naming the path and the missing or mis-sized entry.
PlcbcNetwork load_clone(const std::string& path);

}  // namespace plcbc
