#pragma once
#include <torch/serialize/archive.h>
#include <torch/types.h>

#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <string>

#include "clone/plcbc_network.h"
#include "pwa/locate.h"

namespace plcbc::rl {

/// The PLCBC actor of PLCBC-DDPG: the clone's network with its location part frozen, one target
/// policy per region and the reference policy pi_old of the KL term (all float64, [N_p, m, n] and
/// [N_p, m]).
///
/// Updates are region-sparse so that one costs about a DDPG update whatever N_p is (70k regions
/// for the quadcopter): only the regions present in a minibatch are touched.
///  - Adam is per region (PyTorch's SparseAdam idea): a region's moments and its bias-correction
///    step count advance only when it has samples in the batch. A region therefore learns from
///    its own buffer only, as the paper asks, and is not moved by stale momentum.
///  - Target policies are soft-updated lazily but exactly: between two updates of region r its
///    parameters p_r are constant, so k dense soft updates give
///    target_r <- p_r + (1 - tau)^k (target_r - p_r). A region's target is brought up to date in
///    this closed form when it is read or its parameters change (`synced_at` = the actor-update
///    count at which it was last brought up to date).
/// Acting locates one state at a time with the law's PointLocator when one is given (its
/// default fits the law: the active-set locator at 70k regions, far cheaper than evaluating
/// every row of the location network; see docs/pwa.md). Its answer is the network's:
/// the same rule (lowest containing index, else least violation with near-ties to the lowest).
struct PlcbcActor {
  PlcbcNetwork net{nullptr};
  torch::Tensor target_weight, target_bias;          // no grad
  torch::Tensor ref_weight, ref_bias;                // no grad: pi_old
  torch::Tensor m_weight, v_weight, m_bias, v_bias;  // per-region Adam moments
  torch::Tensor adam_steps;                          // long [N_p]: Adam steps of each region
  torch::Tensor synced_at;                           // long [N_p]: see above
  int64_t clock = 0;                                 // actor updates so far
  std::shared_ptr<const PointLocator> locator;       // optional, for acting
};

PlcbcActor make_plcbc_actor(PlcbcNetwork clone,
                            std::shared_ptr<const PointLocator> locator = nullptr);

/// Region of one state: the locator's answer, or the network's without one.
int64_t plcbc_region(PlcbcActor& a, const Eigen::VectorXd& x);

/// The target policy of each row's region, up to date: x [B, n], region long [B] -> [B, m].
torch::Tensor target_action(PlcbcActor& a, const torch::Tensor& x, const torch::Tensor& region,
                            double tau);

/// The distinct regions of a minibatch as leaf copies of their parameters, for one actor step.
struct RegionSubset {
  torch::Tensor regions;  // long [k], sorted distinct regions
  torch::Tensor inverse;  // long [B]: position of each row's region in `regions`
  torch::Tensor weight;   // [k, m, n], requires grad
  torch::Tensor bias;     // [k, m], requires grad
};
RegionSubset gather_regions(const PlcbcActor& a, const torch::Tensor& region);
/// pi_r(x) for each row, differentiable in the subset: x [B, n] -> [B, m].
torch::Tensor subset_action(const RegionSubset& sub, const torch::Tensor& x);
/// The reference policy pi_old of each row's region: [B, m].
torch::Tensor reference_action(const PlcbcActor& a, const RegionSubset& sub,
                               const torch::Tensor& x);

struct AdamHyper {
  double lr = 1e-3, beta1 = 0.9, beta2 = 0.999, eps = 1e-8;
};
/// One actor update of the subset's regions from the gradients of their leaf copies: per-region
/// Adam on the network's policy, then the soft target update of those regions.
void apply_actor_step(PlcbcActor& a, const RegionSubset& sub, const torch::Tensor& grad_weight,
                      const torch::Tensor& grad_bias, const AdamHyper& h, double tau);

/// pi_old <- the current policy (kl_reference "previous").
void snapshot_reference(PlcbcActor& a);

void save_plcbc_actor(torch::serialize::OutputArchive& ar, const PlcbcActor& a);
void load_plcbc_actor(torch::serialize::InputArchive& ar, PlcbcActor& a);

}  // namespace plcbc::rl
