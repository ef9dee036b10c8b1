// The region-sparse PLCBC actor: lazy soft target updates equal dense ones, per-region Adam
// equals a standalone Adam on each region, untouched regions stay bit for bit, and a checkpoint
// restores every tensor.
#include "rl/plcbc_actor.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <random>
#include <sstream>

#include "clone/build_clone.h"
#include "pwa/flat_locator.h"
#include "pwa/synthetic_laws.h"
#include "rl/tensor_net.h"

namespace plcbc::rl {
namespace {

constexpr double kTau = 0.05;
constexpr double kExact = 1e-12;  // closed form vs. repeated lerp: rounding only

/// `steps` actor steps on random region subsets with random gradients; `on_step` sees each.
template <class F>
void random_steps(PlcbcActor& a, int steps, F on_step) {
  std::mt19937_64 rng(3);
  const int64_t Np = a.net->n_regions(), m = a.net->n_outputs(), n = a.net->n_inputs();
  for (int t = 0; t < steps; ++t) {
    std::vector<int64_t> rows;
    for (int b = 0; b < 3; ++b) rows.push_back(static_cast<int64_t>(rng() % (Np / 2)));  // half
    const RegionSubset sub = gather_regions(a, torch::tensor(rows, torch::kLong));
    const auto k = sub.regions.size(0);
    torch::manual_seed(t);
    const auto gw = torch::randn({k, m, n}, torch::kDouble);
    const auto gb = torch::randn({k, m}, torch::kDouble);
    apply_actor_step(a, sub, gw, gb, {}, kTau);
    on_step(sub, gw, gb);
  }
}

TEST(PlcbcActor, LazyTargetsEqualDenseSoftUpdates) {
  const PwaLaw law = synthetic::separable_law(2);  // 9 regions; only regions 0..3 are updated
  PlcbcActor a = make_plcbc_actor(build_clone(law));
  auto dense_w = a.target_weight.clone(), dense_b = a.target_bias.clone();
  random_steps(a, 40, [&](const RegionSubset&, const torch::Tensor&, const torch::Tensor&) {
    dense_w.lerp_(a.net->policy->weight.detach(), kTau);  // Algorithm 1: every region, every step
    dense_b.lerp_(a.net->policy->bias.detach(), kTau);
  });
  const int64_t Np = a.net->n_regions();
  const auto all = torch::arange(Np, torch::kLong);
  const auto x = torch::randn({Np, a.net->n_inputs()}, torch::kDouble);
  const auto lazy = target_action(a, x, all, kTau);
  const auto dense = torch::baddbmm(dense_b.unsqueeze(2), dense_w, x.unsqueeze(2)).squeeze(2);
  EXPECT_LT((lazy - dense).abs().max().item<double>(), kExact);
  EXPECT_GT((a.net->policy->weight - dense_w).abs().max().item<double>(), 1e-3)
      << "the targets should lag the trained policy";
}

TEST(PlcbcActor, PerRegionAdamEqualsAStandaloneAdamAndOthersStayPut) {
  const PwaLaw law = synthetic::separable_law(2);
  PlcbcActor a = make_plcbc_actor(build_clone(law));
  const auto w0 = a.net->policy->weight.detach().clone();
  const int64_t watched = 1;
  auto w_ref = w0[watched].clone(), b_ref = a.net->policy->bias.detach()[watched].clone();
  AdamState ref = make_adam({w_ref, b_ref}, AdamHyper{}.lr);
  random_steps(a, 30,
               [&](const RegionSubset& sub, const torch::Tensor& gw, const torch::Tensor& gb) {
                 const auto hit = (sub.regions == watched).nonzero();
                 if (hit.numel() == 0)
                   return;  // a standalone learner of region 1 sees only its own steps
                 const int64_t i = hit[0][0].item<int64_t>();
                 adam_step(ref, {w_ref, b_ref}, {gw[i], gb[i]});
               });
  ASSERT_GT(a.adam_steps[watched].item<int64_t>(), 0);
  EXPECT_EQ(a.adam_steps[watched].item<int64_t>(), ref.step);
  EXPECT_LT((a.net->policy->weight.detach()[watched] - w_ref).abs().max().item<double>(), kExact);
  EXPECT_LT((a.net->policy->bias.detach()[watched] - b_ref).abs().max().item<double>(), kExact);
  // Regions never in a batch (the upper half) are untouched, bit for bit.
  const auto upper = torch::arange(a.net->n_regions() / 2, a.net->n_regions(), torch::kLong);
  EXPECT_TRUE(torch::equal(a.net->policy->weight.detach().index_select(0, upper),
                           w0.index_select(0, upper)));
  EXPECT_EQ(a.adam_steps.index_select(0, upper).sum().item<int64_t>(), 0);
}

TEST(PlcbcActor, CheckpointRestoresEveryTensor) {
  const PwaLaw law = synthetic::separable_law(2);
  PlcbcActor a = make_plcbc_actor(build_clone(law));
  random_steps(a, 10, [](const RegionSubset&, const torch::Tensor&, const torch::Tensor&) {});
  torch::serialize::OutputArchive out;
  save_plcbc_actor(out, a);
  std::ostringstream bytes;
  out.save_to(bytes);

  PlcbcActor b = make_plcbc_actor(build_clone(law));
  std::istringstream in_bytes(bytes.str());
  torch::serialize::InputArchive in;
  in.load_from(in_bytes);
  load_plcbc_actor(in, b);
  EXPECT_EQ(a.clock, b.clock);
  const std::vector<std::pair<torch::Tensor, torch::Tensor>> pairs = {
      {a.net->policy->weight, b.net->policy->weight},
      {a.net->policy->bias, b.net->policy->bias},
      {a.target_weight, b.target_weight},
      {a.target_bias, b.target_bias},
      {a.ref_weight, b.ref_weight},
      {a.m_weight, b.m_weight},
      {a.v_weight, b.v_weight},
      {a.m_bias, b.m_bias},
      {a.v_bias, b.v_bias},
      {a.adam_steps, b.adam_steps},
      {a.synced_at, b.synced_at}};
  for (std::size_t i = 0; i < pairs.size(); ++i)
    EXPECT_TRUE(torch::equal(pairs[i].first.detach(), pairs[i].second.detach())) << "tensor " << i;
}

TEST(PlcbcActor, LocatorRegionEqualsTheNetworks) {
  const PwaLaw law = synthetic::kuhn_law(2, 3);
  PlcbcActor with_tree = make_plcbc_actor(build_clone(law), std::make_shared<PointLocator>(law));
  PlcbcActor without = make_plcbc_actor(build_clone(law));
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> box(-1.5, 1.5);  // beyond the [-1, 1] domain too
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector2d x(box(rng), box(rng));
    EXPECT_EQ(plcbc_region(with_tree, x), plcbc_region(without, x)) << x.transpose();
  }
}

}  // namespace
}  // namespace plcbc::rl
