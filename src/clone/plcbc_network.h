#pragma once
#include <torch/nn/module.h>
#include <torch/nn/pimpl.h>
#include <torch/types.h>

#include <cstdint>
#include <vector>

#include "clone/location_network.h"
#include "clone/policy_network.h"

namespace plcbc {

/// Parameter count of a PLCBC network with N_p regions, N_c = sum_r n_c^r region rows, n states,
/// m inputs. Linear in N_p: total = N_p (nbar_c (n + 2) + 1 + m (n + 1)), nbar_c = N_c / N_p.
struct ParameterCount {
  int64_t location_layer1 = 0;        // N_c (n + 1): weights -H and biases k
  int64_t location_layer2 = 0;        // N_c + N_p: the unit block weights and biases -n_c^r
  int64_t location_layer2_dense = 0;  // N_p N_c + N_p: the same layer as the paper's dense matrix
  int64_t policy = 0;                 // N_p m (n + 1): weights F_r(0:m,:) and biases g_r(0:m)
  int64_t total = 0;                  // location_layer1 + location_layer2 + policy
  int64_t trainable = 0;              // scalars in trainable_parameters() right now
};

/// Network output for a batch: region, whether a region contains the state, and the action.
struct CloneOutput {
  torch::Tensor region;  // long [B]
  torch::Tensor inside;  // bool [B]
  torch::Tensor action;  // [B, m]
};

/// PLCBC: the location network feeding an N_p-way junction that routes each state to its own
/// region's affine policy (paper Section 4). Built from a law by build_clone (clone/build_clone.h).
/// Semantics, all float64:
///  - inside the domain (some region contains x, tolerance tol::kContainment) the region is the
///    lowest containing index and the action is that region's policy, unclipped: at construction
///    it equals the law's u0 exactly (to rounding);
///  - elsewhere (beyond the parameter box, or in it but in no region) the region is the safe
///    answer of pwa/locate.h (the state clamped to the box, located; least violation at the
///    clamped state if no region holds it) and its policy, evaluated at x itself, is clipped
///    to [u_min, u_max] of the law's problem.
/// The location part starts frozen (the paper fine-tunes only the policies); it has no gradient
/// through the exact steps anyway, only through relaxed_action.
class PlcbcNetworkImpl : public torch::nn::Module {
 public:
  PlcbcNetworkImpl(LocationNetwork location, PolicyNetwork policy, const torch::Tensor& u_min,
                   const torch::Tensor& u_max);

  /// action(x).
  torch::Tensor forward(const torch::Tensor& x) { return action(x); }
  /// Region, containment and action in one pass. The action is differentiable in the policy
  /// parameters (it is the routed perceptron's output; clipped entries have zero gradient).
  CloneOutput evaluate(const torch::Tensor& x);
  /// Region index, long [B] (the safe answer of pwa/locate.h outside the domain).
  torch::Tensor region_index(const torch::Tensor& x);
  /// evaluate(x).action: [B, m].
  torch::Tensor action(const torch::Tensor& x);
  /// The raw (unclipped) policy of the given regions: x [B, n], region long [B] -> [B, m].
  /// For per-region actor updates (one replay buffer per region).
  torch::Tensor action_for_region(const torch::Tensor& x, const torch::Tensor& region);
  /// Relaxed mode: sum_r p_r(x) pi_r(x) with p = location->forward_relaxed(x, T). Differentiable
  /// in the policies and, when unfrozen, in the location weights. Not clipped.
  torch::Tensor relaxed_action(const torch::Tensor& x, double temperature);

  void freeze_location();
  void unfreeze_location();
  bool location_frozen() const;
  /// Parameters with requires_grad: the policy, plus the location weights when unfrozen.
  std::vector<torch::Tensor> trainable_parameters() const;
  ParameterCount parameter_count() const;

  int64_t n_regions() const { return location->n_regions(); }
  int64_t n_inputs() const { return location->n_inputs(); }
  int64_t n_outputs() const { return policy->n_outputs(); }

  LocationNetwork location;
  PolicyNetwork policy;
  torch::Tensor u_min;  // buffer [m], may hold -inf
  torch::Tensor u_max;  // buffer [m], may hold +inf
};
TORCH_MODULE(PlcbcNetwork);

/// An independent copy (own tensors, same frozen state), e.g. for a target actor.
PlcbcNetwork deep_copy(const PlcbcNetwork& net);

}  // namespace plcbc
