#include "clone/location_network.h"

#include <torch/torch.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <string>

#include "common/errors.h"
#include "common/tolerances.h"
#include "pwa/least_violation.h"

namespace plcbc {

namespace {

void check_state_batch(const torch::Tensor& x, int64_t n) {
  if (x.dim() != 2 || x.size(1) != n || x.scalar_type() != torch::kDouble)
    throw InputError("clone: states must be a float64 tensor [B, " + std::to_string(n) + "], got " +
                     std::to_string(x.dim()) + "-d " + std::string(c10::toString(x.scalar_type())));
}

}  // namespace

LocationNetworkImpl::LocationNetworkImpl(const torch::Tensor& H, const torch::Tensor& k,
                                         const std::vector<int64_t>& rows_per_region,
                                         const torch::Tensor& lo, const torch::Tensor& hi)
    : n_regions_(static_cast<int64_t>(rows_per_region.size())), rows_per_region_(rows_per_region) {
  const int64_t total = std::accumulate(rows_per_region.begin(), rows_per_region.end(), int64_t{0});
  if (H.dim() != 2 || k.dim() != 1 || H.size(0) != total || k.size(0) != total)
    throw InputError("clone: location network needs H [N_c, n] and k [N_c] with N_c = " +
                     std::to_string(total) + " (sum of rows per region)");
  if (lo.dim() != 1 || hi.dim() != 1 || lo.size(0) != H.size(1) || hi.size(0) != H.size(1))
    throw InputError("clone: the parameter box needs theta_min and theta_max of n = " +
                     std::to_string(H.size(1)) + " entries");
  if (n_regions_ == 0) throw InputError("clone: location network needs at least one region");
  std::vector<int64_t> owner;
  owner.reserve(static_cast<std::size_t>(total));
  std::vector<double> minus_nc;
  for (int64_t r = 0; r < n_regions_; ++r) {
    if (rows_per_region[static_cast<std::size_t>(r)] < 0)
      throw InputError("clone: region " + std::to_string(r) + " has a negative row count");
    owner.insert(owner.end(),
                 static_cast<std::size_t>(rows_per_region[static_cast<std::size_t>(r)]), r);
    minus_nc.push_back(-static_cast<double>(rows_per_region[static_cast<std::size_t>(r)]));
  }
  const auto f64 = torch::TensorOptions().dtype(torch::kDouble);
  theta_min = register_buffer("theta_min", lo.to(torch::kDouble).clone());
  theta_max = register_buffer("theta_max", hi.to(torch::kDouble).clone());
  if (torch::isnan(theta_min).any().item<bool>() || torch::isnan(theta_max).any().item<bool>() ||
      (theta_min > theta_max).any().item<bool>())
    throw InputError("clone: the parameter box needs theta_min <= theta_max (no NaN)");
  weight1 = register_parameter("weight1", -H.to(torch::kDouble).clone());
  bias1 = register_parameter("bias1", k.to(torch::kDouble).clone());
  row_region = register_buffer(
      "row_region",
      torch::tensor(owner, torch::TensorOptions().dtype(torch::kLong)).reshape({total}));
  bias2 = register_buffer("bias2", torch::tensor(minus_nc, f64));
  // Region r's rows padded to the longest block with the sentinel column N_c (violation -inf),
  // so the per-region max is one gather and an amax (scatter_reduce is far slower on CPU).
  const int64_t width =
      std::max<int64_t>(1, *std::max_element(rows_per_region.begin(), rows_per_region.end()));
  std::vector<int64_t> padded(static_cast<std::size_t>(n_regions_ * width), total);
  for (int64_t r = 0, row = 0; r < n_regions_; ++r)
    for (int64_t i = 0; i < rows_per_region[static_cast<std::size_t>(r)]; ++i, ++row)
      padded[static_cast<std::size_t>(r * width + i)] = row;
  padded_rows = register_buffer("padded_rows",
                                torch::tensor(padded, torch::TensorOptions().dtype(torch::kLong))
                                    .reshape({n_regions_, width}));
}

torch::Tensor LocationNetworkImpl::clip(const torch::Tensor& x) const {
  check_state_batch(x, n_inputs());
  // lo + relu(x - lo) - relu(x - hi) in exact arithmetic; written as selections so that c has
  // x's own bits inside the box (the rounded relu form would not), as pwa's ParameterBox::clip.
  const auto lo = theta_min.unsqueeze(0), hi = theta_max.unsqueeze(0);
  return torch::where(x < lo, lo, torch::where(x > hi, hi, x));
}

torch::Tensor LocationNetworkImpl::outside_box(const torch::Tensor& x) const {
  return ((x < theta_min.unsqueeze(0)) | (x > theta_max.unsqueeze(0))).any(1);
}

torch::Tensor LocationNetworkImpl::layer1(const torch::Tensor& c) const {
  check_state_batch(c, n_inputs());
  return torch::addmm(bias1, c, weight1.t());  // k - H c, one column per region inequality
}

torch::Tensor LocationNetworkImpl::layer1_by_row(const torch::Tensor& c) const {
  check_state_batch(c, n_inputs());
  // Row-major layout [N_c, B] for the exact path: gathers and segment sums over regions then
  // move whole contiguous rows (along dim 1 they are an order of magnitude slower on CPU).
  return torch::addmm(bias1.unsqueeze(1), weight1, c.t());
}

torch::Tensor LocationNetworkImpl::lowest_index(const torch::Tensor& mask) const {
  // argmax/argmin do not promise the first of equal entries, so mask the index itself and take
  // its minimum: deterministic, and exactly the tie rule "lowest region index". mask: [N_p, B].
  const auto idx = torch::arange(n_regions_, torch::TensorOptions().dtype(torch::kLong));
  return torch::where(mask, idx.unsqueeze(1), torch::full_like(idx, n_regions_).unsqueeze(1))
      .amin(0);
}

torch::Tensor LocationNetworkImpl::least_violation_by_row(const torch::Tensor& z1) const {
  const int64_t B = z1.size(1);
  const auto padded_violation = torch::cat(
      {-z1, torch::full({1, B}, -std::numeric_limits<double>::infinity(), z1.options())}, 0);
  const auto seg_max = padded_violation.index_select(0, padded_rows.reshape({-1}))
                           .view({n_regions_, padded_rows.size(1), B})
                           .amax(1);  // [N_p, B]: max_i (H_r x - k_r)_i
  // pwa's one least-violation rule, column by column, on the per-region violations.
  const auto v = seg_max.t().contiguous();  // [B, N_p]
  const auto va = v.accessor<double, 2>();
  auto region = torch::empty({B}, torch::TensorOptions().dtype(torch::kLong));
  auto ra = region.accessor<int64_t, 1>();
  for (int64_t b = 0; b < B; ++b)
    ra[b] = least_violation_rule(static_cast<int>(n_regions_),
                                 [&](int r, double) { return va[b][r]; });
  return region;
}

torch::Tensor LocationNetworkImpl::least_violation(const torch::Tensor& x) {
  torch::NoGradGuard no_grad;
  return least_violation_by_row(layer1_by_row(x));
}

Location LocationNetworkImpl::locate(const torch::Tensor& x) {
  torch::NoGradGuard no_grad;
  check_state_batch(x, n_inputs());
  // Layer 1 is [B, N_c]: large laws (N_c ~ 2e5) would need gigabytes at B = 4096, so big batches
  // go through in chunks of at most kMaxLayer1Elements activations (the result is the same).
  constexpr int64_t kMaxLayer1Elements = int64_t{1} << 22;         // 32 MB of float64
  const int64_t widest = std::max(n_rows(), padded_rows.numel());  // layer 1 or the padded max
  const int64_t chunk = std::max<int64_t>(1, kMaxLayer1Elements / std::max<int64_t>(1, widest));
  if (x.size(0) > chunk) {
    std::vector<torch::Tensor> regions, insides;
    for (int64_t start = 0; start < x.size(0); start += chunk) {
      const Location part = locate_chunk(x.slice(0, start, std::min(x.size(0), start + chunk)));
      regions.push_back(part.region);
      insides.push_back(part.inside);
    }
    return {torch::cat(regions), torch::cat(insides)};
  }
  return locate_chunk(x);
}

Location LocationNetworkImpl::locate_chunk(const torch::Tensor& x) {
  const auto z1 = layer1_by_row(clip(x));  // [N_c, B], at c = clip(x) to the parameter box
  const int64_t B = x.size(0);
  // Segment sum of each region's block: sums of 0/1 in float64 are exact integers.
  const auto a1 = (z1 >= -tol::kContainment).to(torch::kDouble);
  const auto z2 =
      torch::zeros({n_regions_, B}, x.options()).index_add(0, row_region, a1) + bias2.unsqueeze(1);
  auto region = lowest_index(z2 >= 0.0);
  const auto found = region < n_regions_;  // some region contains c
  if (!found.all().item<bool>()) region = torch::where(found, region, least_violation_by_row(z1));
  return {region, found & ~outside_box(x)};
}

torch::Tensor LocationNetworkImpl::region_index(const torch::Tensor& x) { return locate(x).region; }

torch::Tensor LocationNetworkImpl::forward(const torch::Tensor& x) {
  return torch::one_hot(region_index(x), n_regions_).to(torch::kDouble);
}

torch::Tensor LocationNetworkImpl::forward_relaxed(const torch::Tensor& x, double temperature) {
  if (!(temperature > 0.0))
    throw InputError("clone: relaxed temperature must be > 0, got " + std::to_string(temperature));
  const auto log_soft_and =
      torch::zeros({x.size(0), n_regions_}, x.options())
          .index_add(1, row_region, torch::log_sigmoid(layer1(clip(x)) / temperature));
  return torch::softmax(log_soft_and, 1);
}

}  // namespace plcbc
