#include "clone/location_network.h"

#include <torch/torch.h>

#include <limits>
#include <numeric>
#include <string>

#include "common/errors.h"
#include "control/tolerances.h"

namespace plcbc {

namespace {

void check_state_batch(const torch::Tensor& x, int64_t n) {
  if (x.dim() != 2 || x.size(1) != n || x.scalar_type() != torch::kDouble)
    throw InputError("clone: states must be a float64 tensor [B, " + std::to_string(n) + "], got " +
                     std::to_string(x.dim()) + "-d " + std::string(c10::toString(x.scalar_type())));
}

}  // namespace

LocationNetworkImpl::LocationNetworkImpl(const torch::Tensor& H, const torch::Tensor& k,
                                         const std::vector<int64_t>& rows_per_region)
    : n_regions_(static_cast<int64_t>(rows_per_region.size())), rows_per_region_(rows_per_region) {
  const int64_t total = std::accumulate(rows_per_region.begin(), rows_per_region.end(), int64_t{0});
  if (H.dim() != 2 || k.dim() != 1 || H.size(0) != total || k.size(0) != total)
    throw InputError("clone: location network needs H [N_c, n] and k [N_c] with N_c = " +
                     std::to_string(total) + " (sum of rows per region)");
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
  weight1 = register_parameter("weight1", -H.to(torch::kDouble).clone());
  bias1 = register_parameter("bias1", k.to(torch::kDouble).clone());
  row_region = register_buffer(
      "row_region",
      torch::tensor(owner, torch::TensorOptions().dtype(torch::kLong)).reshape({total}));
  bias2 = register_buffer("bias2", torch::tensor(minus_nc, f64));
}

torch::Tensor LocationNetworkImpl::layer1(const torch::Tensor& x) const {
  check_state_batch(x, n_inputs());
  return torch::addmm(bias1, x, weight1.t());  // k - H x, one column per region inequality
}

torch::Tensor LocationNetworkImpl::lowest_index(const torch::Tensor& mask) const {
  // argmax/argmin do not promise the first of equal entries, so mask the index itself and take
  // its minimum: deterministic, and exactly the tie rule "lowest region index".
  const auto idx = torch::arange(n_regions_, torch::TensorOptions().dtype(torch::kLong));
  return torch::where(mask, idx.unsqueeze(0), torch::full_like(idx, n_regions_).unsqueeze(0))
      .amin(1);
}

torch::Tensor LocationNetworkImpl::least_violation(const torch::Tensor& x) {
  torch::NoGradGuard no_grad;
  const auto violation = -layer1(x);  // H x - k
  const int64_t B = x.size(0);
  const auto seg_max =
      torch::full({B, n_regions_}, -std::numeric_limits<double>::infinity(), x.options())
          .scatter_reduce(1, row_region.unsqueeze(0).expand({B, n_rows()}), violation, "amax",
                          /*include_self=*/true);
  return lowest_index(seg_max == seg_max.amin(1, /*keepdim=*/true));
}

Location LocationNetworkImpl::locate(const torch::Tensor& x) {
  torch::NoGradGuard no_grad;
  const auto a1 = (layer1(x) >= -tol::kContainment).to(torch::kDouble);
  const int64_t B = x.size(0);
  // Segment sum of each region's block: sums of 0/1 in float64 are exact integers.
  const auto z2 = torch::zeros({B, n_regions_}, x.options()).index_add(1, row_region, a1) + bias2;
  auto region = lowest_index(z2 >= 0.0);
  const auto inside = region < n_regions_;
  if (!inside.all().item<bool>()) region = torch::where(inside, region, least_violation(x));
  return {region, inside};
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
          .index_add(1, row_region, torch::log_sigmoid(layer1(x) / temperature));
  return torch::softmax(log_soft_and, 1);
}

}  // namespace plcbc
