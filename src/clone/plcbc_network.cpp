#include "clone/plcbc_network.h"

#include <torch/torch.h>

#include "common/errors.h"

namespace plcbc {

PlcbcNetworkImpl::PlcbcNetworkImpl(LocationNetwork loc, PolicyNetwork pol, const torch::Tensor& lo,
                                   const torch::Tensor& hi)
    : location(register_module("location", std::move(loc))),
      policy(register_module("policy", std::move(pol))) {
  const int64_t m = policy->n_outputs();
  if (location->n_regions() != policy->n_regions() || location->n_inputs() != policy->n_inputs())
    throw InputError("clone: location and policy networks disagree on regions or state size");
  if (lo.dim() != 1 || hi.dim() != 1 || lo.size(0) != m || hi.size(0) != m)
    throw InputError("clone: input bounds must have m = " + std::to_string(m) + " entries");
  u_min = register_buffer("u_min", lo.to(torch::kDouble).clone());
  u_max = register_buffer("u_max", hi.to(torch::kDouble).clone());
  if ((u_min > u_max).any().item<bool>()) throw InputError("clone: u_min > u_max");
  freeze_location();
}

CloneOutput PlcbcNetworkImpl::evaluate(const torch::Tensor& x) {
  const Location where = location->locate(x);
  auto u = policy->forward(x, where.region);
  if (!where.inside.all().item<bool>()) {
    const auto clipped = torch::max(torch::min(u, u_max), u_min);
    u = torch::where(where.inside.unsqueeze(1), u, clipped);
  }
  return {where.region, where.inside, u};
}

torch::Tensor PlcbcNetworkImpl::region_index(const torch::Tensor& x) {
  return location->region_index(x);
}

torch::Tensor PlcbcNetworkImpl::action(const torch::Tensor& x) { return evaluate(x).action; }

torch::Tensor PlcbcNetworkImpl::action_for_region(const torch::Tensor& x,
                                                  const torch::Tensor& region) {
  return policy->forward(x, region);
}

torch::Tensor PlcbcNetworkImpl::relaxed_action(const torch::Tensor& x, double temperature) {
  const auto p = location->forward_relaxed(x, temperature);  // [B, N_p]
  return (p.unsqueeze(2) * policy->forward_all(x)).sum(1);   // [B, m]
}

void PlcbcNetworkImpl::freeze_location() {
  for (auto& p : location->parameters()) p.set_requires_grad(false);
}

void PlcbcNetworkImpl::unfreeze_location() {
  for (auto& p : location->parameters()) p.set_requires_grad(true);
}

bool PlcbcNetworkImpl::location_frozen() const { return !location->weight1.requires_grad(); }

std::vector<torch::Tensor> PlcbcNetworkImpl::trainable_parameters() const {
  std::vector<torch::Tensor> out;
  for (const auto& p : parameters())
    if (p.requires_grad()) out.push_back(p);
  return out;
}

ParameterCount PlcbcNetworkImpl::parameter_count() const {
  const int64_t Np = n_regions(), Nc = location->n_rows(), n = n_inputs(), m = n_outputs();
  ParameterCount c;
  c.location_layer1 = Nc * (n + 1);
  c.location_layer2 = Nc + Np;
  c.location_layer2_dense = Np * Nc + Np;
  c.policy = Np * m * (n + 1);
  c.total = c.location_layer1 + c.location_layer2 + c.policy;
  for (const auto& p : trainable_parameters()) c.trainable += p.numel();
  return c;
}

PlcbcNetwork deep_copy(const PlcbcNetwork& net) {
  torch::NoGradGuard no_grad;
  LocationNetwork loc(-net->location->weight1.detach(), net->location->bias1.detach(),
                      net->location->rows_per_region(), net->location->theta_min,
                      net->location->theta_max);
  PolicyNetwork pol(net->policy->weight.detach(), net->policy->bias.detach());
  PlcbcNetwork copy(loc, pol, net->u_min, net->u_max);
  if (!net->location_frozen()) copy->unfreeze_location();
  return copy;
}

}  // namespace plcbc
