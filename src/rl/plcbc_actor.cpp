// Region-sparse PLCBC actor: per-region Adam and exact lazy soft target updates (see the header).
#include "rl/plcbc_actor.h"

#include <torch/torch.h>

#include "pwa/locate.h"
#include "rl/tensor_net.h"

namespace plcbc::rl {

namespace {

torch::Tensor affine(const torch::Tensor& W, const torch::Tensor& b, const torch::Tensor& x) {
  return torch::baddbmm(b.unsqueeze(2), W, x.unsqueeze(2)).squeeze(2);
}

/// Brings the targets of `rows` (distinct) up to the current clock, in closed form.
void sync_targets(PlcbcActor& a, const torch::Tensor& rows, double tau) {
  const auto age = (a.clock - a.synced_at.index_select(0, rows)).to(torch::kDouble);
  const auto decay = torch::pow(1.0 - tau, age);  // (1 - tau)^k, k = updates since the last sync
  const auto w = a.net->policy->weight.detach().index_select(0, rows);
  const auto b = a.net->policy->bias.detach().index_select(0, rows);
  a.target_weight.index_copy_(
      0, rows, w + decay.view({-1, 1, 1}) * (a.target_weight.index_select(0, rows) - w));
  a.target_bias.index_copy_(0, rows,
                            b + decay.view({-1, 1}) * (a.target_bias.index_select(0, rows) - b));
  a.synced_at.index_fill_(0, rows, a.clock);
}

/// Adam on the rows `rows` of param (moments m, v), bias correction per row from `steps`.
void adam_rows(torch::Tensor param, torch::Tensor& m, torch::Tensor& v, const torch::Tensor& rows,
               const torch::Tensor& grad, const torch::Tensor& steps, const AdamHyper& h) {
  std::vector<int64_t> shape(static_cast<std::size_t>(grad.dim()), 1);
  shape[0] = -1;
  const auto bc1 = (1.0 - torch::pow(h.beta1, steps)).view(shape);
  const auto bc2 = (1.0 - torch::pow(h.beta2, steps)).view(shape);
  const auto m_new = m.index_select(0, rows).lerp_(grad, 1.0 - h.beta1);
  const auto v_new = v.index_select(0, rows).mul_(h.beta2).addcmul_(grad, grad, 1.0 - h.beta2);
  m.index_copy_(0, rows, m_new);
  v.index_copy_(0, rows, v_new);
  const auto denom = (v_new / bc2).sqrt_().add_(h.eps);
  const auto p_new = param.index_select(0, rows) - h.lr * (m_new / bc1) / denom;
  param.index_copy_(0, rows, p_new);
}

}  // namespace

PlcbcActor make_plcbc_actor(PlcbcNetwork clone, std::shared_ptr<const PointLocator> locator) {
  torch::NoGradGuard no_grad;
  PlcbcActor a;
  a.net = clone;
  const auto& W = clone->policy->weight;
  const auto& b = clone->policy->bias;
  a.target_weight = W.detach().clone();
  a.target_bias = b.detach().clone();
  a.ref_weight = a.target_weight.clone();
  a.ref_bias = a.target_bias.clone();
  a.m_weight = torch::zeros_like(a.target_weight);
  a.v_weight = torch::zeros_like(a.target_weight);
  a.m_bias = torch::zeros_like(a.target_bias);
  a.v_bias = torch::zeros_like(a.target_bias);
  a.adam_steps = torch::zeros({clone->n_regions()}, torch::kLong);
  a.synced_at = torch::zeros({clone->n_regions()}, torch::kLong);
  a.locator = std::move(locator);
  return a;
}

int64_t plcbc_region(PlcbcActor& a, const Eigen::VectorXd& x) {
  if (a.locator) return a.locator->safe_region(x);
  torch::NoGradGuard no_grad;
  const auto xt =
      torch::from_blob(const_cast<double*>(x.data()), {1, x.size()}, torch::kDouble).clone();
  return a.net->region_index(xt).item<int64_t>();
}

torch::Tensor target_action(PlcbcActor& a, const torch::Tensor& x, const torch::Tensor& region,
                            double tau) {
  torch::NoGradGuard no_grad;
  sync_targets(a, std::get<0>(torch::_unique(region, /*sorted=*/true)), tau);
  return affine(a.target_weight.index_select(0, region), a.target_bias.index_select(0, region), x);
}

RegionSubset gather_regions(const PlcbcActor& a, const torch::Tensor& region) {
  RegionSubset s;
  std::tie(s.regions, s.inverse) = torch::_unique(region, true, true);
  s.weight = a.net->policy->weight.detach().index_select(0, s.regions).requires_grad_(true);
  s.bias = a.net->policy->bias.detach().index_select(0, s.regions).requires_grad_(true);
  return s;
}

torch::Tensor subset_action(const RegionSubset& sub, const torch::Tensor& x) {
  return affine(sub.weight.index_select(0, sub.inverse), sub.bias.index_select(0, sub.inverse), x);
}

torch::Tensor reference_action(const PlcbcActor& a, const RegionSubset& sub,
                               const torch::Tensor& x) {
  const auto rows = sub.regions.index_select(0, sub.inverse);
  return affine(a.ref_weight.index_select(0, rows), a.ref_bias.index_select(0, rows), x);
}

void apply_actor_step(PlcbcActor& a, const RegionSubset& sub, const torch::Tensor& grad_weight,
                      const torch::Tensor& grad_bias, const AdamHyper& h, double tau) {
  torch::NoGradGuard no_grad;
  const auto& rows = sub.regions;
  sync_targets(a, rows, tau);  // targets at the clock, with the parameters they have had
  a.adam_steps.index_add_(0, rows, torch::ones_like(rows));
  const auto steps = a.adam_steps.index_select(0, rows).to(torch::kDouble);
  adam_rows(a.net->policy->weight, a.m_weight, a.v_weight, rows, grad_weight, steps, h);
  adam_rows(a.net->policy->bias, a.m_bias, a.v_bias, rows, grad_bias, steps, h);
  // This update's soft step: every region's target moves toward its (new) parameters; for the
  // regions not in the batch that step is deferred to their next sync.
  ++a.clock;
  sync_targets(a, rows, tau);
}

void snapshot_reference(PlcbcActor& a) {
  torch::NoGradGuard no_grad;
  a.ref_weight.copy_(a.net->policy->weight);
  a.ref_bias.copy_(a.net->policy->bias);
}

void save_plcbc_actor(torch::serialize::OutputArchive& ar, const PlcbcActor& a) {
  ar.write("plcbc.weight", a.net->policy->weight.detach());
  ar.write("plcbc.bias", a.net->policy->bias.detach());
  ar.write("plcbc.target_weight", a.target_weight);
  ar.write("plcbc.target_bias", a.target_bias);
  ar.write("plcbc.ref_weight", a.ref_weight);
  ar.write("plcbc.ref_bias", a.ref_bias);
  ar.write("plcbc.m_weight", a.m_weight);
  ar.write("plcbc.v_weight", a.v_weight);
  ar.write("plcbc.m_bias", a.m_bias);
  ar.write("plcbc.v_bias", a.v_bias);
  ar.write("plcbc.adam_steps", a.adam_steps);
  ar.write("plcbc.synced_at", a.synced_at);
  save_int(ar, "plcbc.clock", a.clock);
}

void load_plcbc_actor(torch::serialize::InputArchive& ar, PlcbcActor& a) {
  auto read = [&](const char* key, torch::Tensor& dst) {
    // A fresh tensor per key: InputArchive::read into a defined tensor calls set_() on it,
    // which silently reinterprets a long tensor read after a double one.
    torch::Tensor t;
    ar.read(key, t);
    assign(dst, t, key);
  };
  read("plcbc.weight", a.net->policy->weight);
  read("plcbc.bias", a.net->policy->bias);
  read("plcbc.target_weight", a.target_weight);
  read("plcbc.target_bias", a.target_bias);
  read("plcbc.ref_weight", a.ref_weight);
  read("plcbc.ref_bias", a.ref_bias);
  read("plcbc.m_weight", a.m_weight);
  read("plcbc.v_weight", a.v_weight);
  read("plcbc.m_bias", a.m_bias);
  read("plcbc.v_bias", a.v_bias);
  read("plcbc.adam_steps", a.adam_steps);
  read("plcbc.synced_at", a.synced_at);
  a.clock = load_int(ar, "plcbc.clock");
}

}  // namespace plcbc::rl
