// Interval bounds through a ReLU MLP on hand-built networks whose bound follows by hand, and
// on a random network against its outputs at random inputs of the box.
#include "rl/interval_bound.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/errors.h"

namespace plcbc::rl {
namespace {

nn::Mlp<float> network(std::vector<int> sizes, std::vector<float> params) {
  nn::Mlp<float> net;
  net.sizes = std::move(sizes);
  net.params = Eigen::Map<const nn::Vec<float>>(params.data(), static_cast<Eigen::Index>(params.size()));
  return net;
}

// One linear layer, y = 2 x1 - 3 x2 + 0.5 on [-1, 1] x [0, 2]: 2 x1 in [-2, 2], -3 x2 in
// [-6, 0], so y in [-7.5, 2.5] (one layer: the bound is exact).
TEST(IntervalBound, OneLayerIsTheExactRange) {
  const auto net = network({2, 1}, {2.0f, -3.0f, 0.5f});
  const OutputInterval b = interval_bound(net, Eigen::Vector2d(-1, 0), Eigen::Vector2d(1, 2));
  EXPECT_DOUBLE_EQ(b.lo[0], -7.5);
  EXPECT_DOUBLE_EQ(b.hi[0], 2.5);
  EXPECT_DOUBLE_EQ(b.magnitude()[0], 7.5);
}

// |x| = relu(x) + relu(-x) on [-1, 2]: relu(x) in [0, 2], relu(-x) in [0, 1], so the interval
// is [0, 3] (the true range is [0, 2]: intervals lose the dependence between the two units).
TEST(IntervalBound, ReluLayersClampAtZero) {
  // Layer 0 (1 -> 2): weight (1, -1), bias (0, 0); layer 1 (2 -> 1): weight (1, 1), bias 0.
  const auto net = network({1, 2, 1}, {1.0f, -1.0f, 0.0f, 0.0f, 1.0f, 1.0f, 0.0f});
  const OutputInterval b =
      interval_bound(net, Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 2.0));
  EXPECT_DOUBLE_EQ(b.lo[0], 0.0);
  EXPECT_DOUBLE_EQ(b.hi[0], 3.0);
}

TEST(IntervalBound, ContainsEveryOutputOfARandomNetworkOverTheBox) {
  std::mt19937_64 rng(3);
  const auto net = nn::make_mlp<float>({3, 16, 16, 2}, rng);
  const Eigen::Vector3d lo(-1, -2, 0), hi(1, 2, 0.5);
  const OutputInterval b = interval_bound(net, lo, hi);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    Eigen::Vector3d x;
    for (int j = 0; j < 3; ++j) x[j] = lo[j] + u01(rng) * (hi[j] - lo[j]);
    const nn::Vec<float> y = nn::forward_one(net, nn::Vec<float>(x.cast<float>()));
    for (int k = 0; k < 2; ++k) {
      EXPECT_GE(y[k], b.lo[k] - 1e-5);
      EXPECT_LE(y[k], b.hi[k] + 1e-5);
    }
  }
}

TEST(IntervalBound, RefusesABoxOfTheWrongSizeOrNotFinite) {
  const auto net = network({2, 1}, {1.0f, 1.0f, 0.0f});
  EXPECT_THROW(interval_bound(net, Eigen::VectorXd::Zero(3), Eigen::VectorXd::Ones(3)),
               InputError);
  EXPECT_THROW(interval_bound(net, Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1)), InputError);
  EXPECT_THROW(interval_bound(net, Eigen::Vector2d(0, -INFINITY), Eigen::Vector2d(1, 1)),
               InputError);
}

}  // namespace
}  // namespace plcbc::rl
