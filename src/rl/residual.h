#pragma once
#include <torch/serialize/archive.h>
#include <torch/types.h>

#include <cstdint>

#include "rl/tensor_net.h"

namespace plcbc::rl {

/// The nonlinear residual of the paper's remark in Section 5: each region's policy becomes
///   pi_r(x) = F_r x + g_r + h(s, F_r x + g_r),
/// where h is ONE small ReLU MLP shared by all regions (70k separate MLPs would not fit) that
/// sees the critic's state s and the region's own affine action, so the region enters h through
/// the action its law gives. h's output layer starts at zero, so the untrained network is the
/// MPC exactly. h has a target copy (soft-updated with the regions' targets) and a reference copy
/// (pi_old of the KL term), and one dense Adam state.
struct Residual {
  FlatMlp net, target, reference;
  AdamState opt;
};

/// h on [s_size + m] -> m with two hidden layers of `hidden`; output layer zero.
Residual make_residual(int64_t s_size, int64_t m, int hidden, double lr);

/// h(s, mu) with the parameters `params` (net.flat, target.flat or reference.flat):
/// s [B, s_size], mu [B, m] (any float type) -> float64 [B, m].
torch::Tensor residual_forward(const FlatMlp& net, const torch::Tensor& params,
                               const torch::Tensor& s, const torch::Tensor& mu);

/// h(s, mu) with the online parameters for ONE state, as acting needs it (mlp_forward_one).
Eigen::VectorXd residual_act(const Residual& r, const Eigen::VectorXd& s,
                             const Eigen::VectorXd& mu);

void save_residual(torch::serialize::OutputArchive& ar, const Residual& r);
void load_residual(torch::serialize::InputArchive& ar, Residual& r);

}  // namespace plcbc::rl
