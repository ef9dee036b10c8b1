#pragma once
#include <torch/nn/module.h>
#include <torch/nn/pimpl.h>
#include <torch/types.h>

#include <cstdint>
#include <vector>

namespace plcbc {

/// Result of exact point location for a batch of states.
struct Location {
  torch::Tensor region;  // long [B]: the safe region (pwa's safe_region_sequential, below)
  torch::Tensor inside;  // bool [B]: the state is in the box and some region contains it
};

/// The location network of the paper's Section 4.2.1, for N_p regions {x : H_r x <= k_r}, with a
/// clamp to the law's parameter box [lo, hi] in front (pwa/locate.h: the safe answer clips first):
///   clamp:     c = lo + relu(x - lo) - relu(x - hi) (computed by selections, so c = x bit for
///              bit inside the box; lo/hi may be -+inf: no clamp on that axis);
///   hidden 1:  z1 = W1 c + b1 with W1 = [-H_1; ...; -H_Np], b1 = [k_1; ...; k_Np] (one neuron per
///              region inequality), a1 = step(z1) with step(z) = 1 iff z >= -tol::kContainment;
///   hidden 2:  z2_r = sum_{i in block r} a1_i - n_c^r (weights 1 on the region's own block,
///              done as a segment sum, never as a dense N_p x N_c matrix), a2_r = [z2_r >= 0];
///   output:    the one-hot of the LOWEST r with a2_r = 1 (the tie rule of pwa/locate.h).
/// When no region contains c, the region of least violation at c: pwa's one rule
/// (least_violation_rule in pwa/least_violation.h, applied to v_r = max_i (H_r c - k_r)_i).
/// Together: safe_region_sequential (pwa/locate.h) of the law, state by state.
/// Relaxed mode (for gradients): p = softmax_r( sum_{i in block r} log sigmoid(z1_i / T) ),
/// i.e. region r's logit is the log of the product of its soft constraint indicators.
/// All tensors are float64. locate() processes big batches in chunks so that the [B, N_c]
/// layer-1 activations stay below 32 MB; forward_relaxed does not chunk (it keeps the graph).
class LocationNetworkImpl : public torch::nn::Module {
 public:
  /// H: [N_c, n] all regions' rows stacked in region order; k: [N_c];
  /// rows_per_region: n_c^r for r = 0..N_p-1, summing to N_c.
  /// lo, hi: [n], the parameter box (theta_min, theta_max; +-inf entries clamp nothing).
  LocationNetworkImpl(const torch::Tensor& H, const torch::Tensor& k,
                      const std::vector<int64_t>& rows_per_region, const torch::Tensor& lo,
                      const torch::Tensor& hi);

  /// One-hot [B, N_p] (float64) of region(x).
  torch::Tensor forward(const torch::Tensor& x);
  /// Exact location of the clamped state, with the least-violation fallback at it.
  Location locate(const torch::Tensor& x);
  /// locate(x).region.
  torch::Tensor region_index(const torch::Tensor& x);
  /// Least-violation region at x itself, unclamped (pwa's least_violation_region), long [B].
  torch::Tensor least_violation(const torch::Tensor& x);
  /// The clamp layer: c = x clipped to [theta_min, theta_max].
  torch::Tensor clip(const torch::Tensor& x) const;
  /// Relaxed softmax output [B, N_p] at temperature T > 0 (differentiable in x, W1, b1).
  torch::Tensor forward_relaxed(const torch::Tensor& x, double temperature);

  int64_t n_regions() const { return n_regions_; }
  int64_t n_inputs() const { return weight1.size(1); }
  int64_t n_rows() const { return weight1.size(0); }
  const std::vector<int64_t>& rows_per_region() const { return rows_per_region_; }

  torch::Tensor weight1;      // parameter [N_c, n] = -H
  torch::Tensor bias1;        // parameter [N_c] = k
  torch::Tensor row_region;   // buffer long [N_c]: region of each row (the block structure)
  torch::Tensor bias2;        // buffer [N_p] = -n_c^r
  torch::Tensor padded_rows;  // buffer long [N_p, max n_c]: each region's rows, padded with N_c
  torch::Tensor theta_min;    // buffer [n]: the clamp's lower bounds (may hold -inf)
  torch::Tensor theta_max;    // buffer [n]: the clamp's upper bounds (may hold +inf)

 private:
  torch::Tensor outside_box(const torch::Tensor& x) const;      // bool [B]: some x_j clipped
  torch::Tensor layer1(const torch::Tensor& c) const;           // z1 [B, N_c]
  torch::Tensor layer1_by_row(const torch::Tensor& c) const;    // z1 transposed, [N_c, B]
  torch::Tensor lowest_index(const torch::Tensor& mask) const;  // first true per column, else N_p
  torch::Tensor least_violation_by_row(const torch::Tensor& z1) const;
  Location locate_chunk(const torch::Tensor& x);

  int64_t n_regions_ = 0;
  std::vector<int64_t> rows_per_region_;
};
TORCH_MODULE(LocationNetwork);

}  // namespace plcbc
