// One update of the off-policy core on a tiny case whose every number is computed by hand: the
// critic's target, the sign of the actor's step, and the KL term's gradient.
//
// Set-up: the pendulum's explicit law (PLCBC actor), a replay buffer holding ONE transition (so
// every minibatch row is that transition) and a critic of width 1 whose weights are set so
// that, for every observation s,
//   Q(s, u) = w3 * relu(w2 * relu(a * u + b1)) = -(a * u + b1)        (w2 = 1, w3 = -1)
// while a * u + b1 > 0. With a = 1 the actor's Q-gradient is dL/du = -dQ/du = +1; with a = 0, Q is
// constant and only the KL term acts. The critic's step size is 1e-12, so the actor sees the
// critic as set (to 1e-9). Adam's first moment after its first step is (1 - beta1) * gradient,
// which reads the actor's gradient off the optimiser state.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <functional>

#include "clone/build_clone.h"
#include "envs/make_env.h"
#include "pwa/pwa_law.h"
#include "rl/plcbc_learner.h"

namespace plcbc::rl {
namespace {

constexpr double kB1 = 10.0, kGamma = 0.9, kReward = -2.0, kBeta1 = 0.9;

struct TinyCase {
  std::unique_ptr<Env> env = make_env("pendulum");
  PwaLaw law = solve_complete_law(env->mpc_problem(), "pendulum");
  PlcbcLearner l;
  Eigen::Vector2d x{0.05, 0.0}, x2{0.06, 0.2};  // MPC parameters near the upright
  int64_t r = 0, r2 = 0;

  TinyCase(double a, double kl_lambda, double policy_offset,
           const std::function<void(OffPolicyConfig&)>& tweak = {}) {
    torch::set_num_threads(1);
    OffPolicyConfig cfg = plcbc_defaults();
    if (tweak) tweak(cfg);
    cfg.hidden = 1;
    cfg.batch_size = 4;
    cfg.learning_starts = 1;
    cfg.gamma = kGamma;
    cfg.critic_lr = 1e-12;
    cfg.actor_lr = 1e-3;
    cfg.kl_lambda = kl_lambda;
    cfg.kl_sigma = 0.25;  // sigma = 0.25 * half range (2) = 0.5
    l = make_plcbc_learner(cfg, *env, build_clone(law), 3);
    r = plcbc_region(l.actor, x);
    r2 = plcbc_region(l.actor, x2);
    // Region policies by hand: u = 0.5 at x (W = 0, b = 0.5), target of r2 gives u2 = 0.3.
    {
      torch::NoGradGuard no_grad;
      auto& W = l.actor.net->policy->weight;
      auto& b = l.actor.net->policy->bias;
      W.zero_();
      b.fill_(0.5);
      l.actor.ref_weight.zero_();
      l.actor.ref_bias.fill_(0.5);
      b[r].fill_(0.5 + policy_offset);  // pi differs from pi_old by the offset in region r
      l.actor.target_weight.zero_();
      l.actor.target_bias.fill_(0.3);
      // Critic (and its target): sizes {3 + 1, 1, 1, 1}; layer 0 weights [0, 0, 0, a], bias b1.
      for (auto* net : {&l.core.critics[0], &l.core.critic_targets[0]})
        net->flat.copy_(torch::tensor({0.f, 0.f, 0.f, float(a), float(kB1), 1.f, 0.f, -1.f, 0.f}));
    }
    const Eigen::Vector3d s(std::cos(x[0]), std::sin(x[0]), x[1]);
    const Eigen::Vector3d s2(std::cos(x2[0]), std::sin(x2[0]), x2[1]);
    add(l.core.buffer, {s, Eigen::VectorXd::Constant(1, 0.4), kReward, s2, false, r, r2, x, x2});
  }
};

TEST(OffPolicyUpdate, CriticTargetIsRewardPlusDiscountedTargetQAtTheTargetPolicysAction) {
  TinyCase c(/*a=*/1.0, /*kl_lambda=*/0.0, 0.0);
  ASSERT_EQ(c.l.core.critics[0].flat.numel(), 9);
  const Batch b = sample(c.l.core.buffer, 4, c.l.core.rng);
  // Target policy of x''s region: u2 = 0.3 (W = 0); Qbar(s', 0.3) = -(0.3 + 10).
  const auto u2 = target_action(c.l.actor, b.next_x, b.next_region, c.l.core.cfg.tau);
  EXPECT_NEAR(u2[0][0].item<double>(), 0.3, 1e-12);
  const auto y = critic_target(c.l.core, b, u2);
  const double y_hand = kReward + kGamma * -(0.3 + kB1);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(y[i][0].item<double>(), y_hand, 1e-5);
  // The critic's loss at the stored action u = 0.4: (y - Q(s, 0.4))^2.
  const UpdateInfo info = update(c.l);
  const double q_hand = -(0.4 + kB1);
  EXPECT_NEAR(info.critic_loss, (y_hand - q_hand) * (y_hand - q_hand), 1e-3);
  EXPECT_TRUE(info.actor_updated);
}

TEST(OffPolicyUpdate, ActorStepsTowardHigherQ) {
  TinyCase c(/*a=*/1.0, /*kl_lambda=*/0.0, 0.0);
  update(c.l);
  // dL/db = -dQ/du = +1 for every row; Adam's first step moves b by -lr * sign = -1e-3.
  EXPECT_NEAR(c.l.actor.m_bias[c.r][0].item<double>(), (1 - kBeta1) * 1.0, 1e-7);
  EXPECT_NEAR(c.l.actor.net->policy->bias[c.r][0].item<double>(), 0.5 - 1e-3, 1e-9);
  // dL/dW = x (the region's policy is W x + b): the angle entry x[0] = 0.05, the speed 0.
  EXPECT_NEAR(c.l.actor.m_weight[c.r][0][0].item<double>(), (1 - kBeta1) * c.x[0], 1e-7);
  EXPECT_NEAR(c.l.actor.m_weight[c.r][0][1].item<double>(), 0.0, 1e-12);
  // Q is decreasing in u, so the step lowers the action: Q(s, pi(s)) increased.
  EXPECT_LT(c.l.actor.net->policy->bias[c.r][0].item<double>(), 0.5);
}

TEST(OffPolicyUpdate, KlGradientIsLambdaTimesOffsetOverSigmaSquared) {
  const double lambda = 2.0, offset = 0.1, sigma = 0.5;
  TinyCase c(/*a=*/0.0, lambda, offset);  // Q constant: only the KL term has a gradient
  update(c.l);
  // d/db [lambda * (mu - mu_old)^2 / (2 sigma^2)] = lambda * offset / sigma^2 = 0.8.
  const double g = lambda * offset / (sigma * sigma);
  EXPECT_NEAR(c.l.actor.m_bias[c.r][0].item<double>(), (1 - kBeta1) * g, 1e-7);
  // The step moves the policy back toward pi_old by lr.
  EXPECT_NEAR(c.l.actor.net->policy->bias[c.r][0].item<double>(), 0.5 + offset - 1e-3, 1e-9);
  // Regions without samples are untouched.
  for (int64_t k = 0; k < c.l.actor.net->n_regions(); ++k)
    if (k != c.r) EXPECT_EQ(c.l.actor.adam_steps[k].item<int64_t>(), 0);
}

TEST(OffPolicyUpdate, ResidualStartsAtZeroSoTheActorIsTheMpcAndThenLearns) {
  auto env = make_env("pendulum");
  const PwaLaw law = solve_complete_law(env->mpc_problem(), "pendulum");
  OffPolicyConfig cfg = plcbc_defaults();
  cfg.residual_hidden = 16;
  PlcbcLearner with = make_plcbc_learner(cfg, *env, build_clone(law), 3);
  cfg.residual_hidden = 0;
  PlcbcLearner without = make_plcbc_learner(cfg, *env, build_clone(law), 3);
  ASSERT_TRUE(with.residual);
  // Before training both act exactly alike (the residual's output layer is zero).
  auto e = env->clone();
  Eigen::VectorXd obs = e->reset(5);
  for (int t = 0; t < 50; ++t) {
    const Observation o = observe(with, *e, obs);
    const Eigen::VectorXd a = actor_action(with, o);
    EXPECT_EQ(a, actor_action(without, observe(without, *e, obs)));
    obs = e->step(a).observation;
  }
  // After updates, the residual's parameters have moved (it learns). The transitions are near
  // the upright, where the affine law is inside the input box: with the default (affine) base h
  // has no gradient where the law saturates (the test below), and a trajectory of the MPC from
  // a random start hangs in a saturated region, so a test on it would hinge on round-off.
  for (int k = 0; k < 100; ++k) {
    const Eigen::Vector2d x(0.002 * (k - 50), 0.01 * (k % 7 - 3));
    const Eigen::Vector2d x2 = 0.9 * x;
    Observation o;
    o.x = x;
    o.obs = Eigen::Vector3d(std::cos(x[0]), std::sin(x[0]), x[1]);
    o.region = plcbc_region(with.actor, x);
    const Eigen::VectorXd u = actor_action(with, o);
    ASSERT_LT(std::abs(u[0]), 2.0);  // inside the box: the law is not saturated here
    const Eigen::Vector3d s2(std::cos(x2[0]), std::sin(x2[0]), x2[1]);
    add(with.core.buffer, {o.obs, u, -x.squaredNorm(), s2, false, o.region,
                           plcbc_region(with.actor, x2), x, x2});
  }
  const auto h0 = with.residual->net.flat.detach().clone();
  for (int k = 0; k < 20; ++k) update(with);
  EXPECT_GT((with.residual->net.flat.detach() - h0).abs().max().item<double>(), 0.0);
}

// Where region r's affine law saturates (b = 5 > the box's 2), the residual around the unclipped
// law (Affine) gets no gradient: 5 + h(s, 5) stays above the box, so the clip passes nothing.
// Around the applied action (Applied) it does: 2 + h(s, 2) sits on the box's face, and the
// critic's Q = -(u + b1) asks for a lower u, a step back into the box. Untrained, both act as
// the MPC (u = 2).
TEST(OffPolicyUpdate, AppliedResidualLearnsWhereTheAffineLawSaturates) {
  for (const ResidualBase base : {ResidualBase::Affine, ResidualBase::Applied}) {
    SCOPED_TRACE(to_string(base));
    TinyCase c(/*a=*/1.0, /*kl_lambda=*/0.0, /*policy_offset=*/4.5, [&](OffPolicyConfig& cfg) {
      cfg.residual_hidden = 8;
      cfg.residual_base = base;
    });
    ASSERT_TRUE(c.l.residual);
    Observation o;
    o.x = c.x;
    o.obs = Eigen::Vector3d(std::cos(c.x[0]), std::sin(c.x[0]), c.x[1]);
    o.region = c.r;
    EXPECT_EQ(actor_action(c.l, o)[0], 2.0);  // clip(5): the MPC's saturated action
    const auto& h = c.l.residual->net.flat;
    const int64_t last = 1 * (8 + 1);  // h's output layer (m = 1): 8 weights and a bias
    const auto out0 = h.detach().narrow(0, h.numel() - last, last).clone();
    update(c.l);
    const double moved =
        (h.detach().narrow(0, h.numel() - last, last) - out0).abs().max().item<double>();
    if (base == ResidualBase::Affine)
      EXPECT_EQ(moved, 0.0);
    else
      EXPECT_GT(moved, 1e-5);  // Adam's first step moves each entry with a gradient by ~lr
  }
}
// off_policy.residual_start: h is frozen for the first `residual_start` actor updates, then
// learns (the same saturated case as above, where an applied residual has a gradient).
TEST(OffPolicyUpdate, ResidualStaysFrozenUntilItsStartUpdate) {
  TinyCase c(/*a=*/1.0, /*kl_lambda=*/0.0, /*policy_offset=*/4.5, [](OffPolicyConfig& cfg) {
    cfg.residual_hidden = 8;
    cfg.residual_base = ResidualBase::Applied;
    cfg.residual_start = 2;
  });
  const auto h0 = c.l.residual->net.flat.detach().clone();
  const auto moved = [&] { return (c.l.residual->net.flat.detach() - h0).abs().max().item<double>(); };
  update(c.l);
  update(c.l);
  EXPECT_EQ(moved(), 0.0);  // actor updates 0 and 1: h untouched
  EXPECT_EQ(c.l.actor.clock, 2);
  update(c.l);
  EXPECT_GT(moved(), 1e-5);  // update 2: h's first Adam step
}

// Acting evaluates h on one state in Eigen (mlp_forward_one); the update evaluates it batched in
// torch. Both are the same float32 network, so they agree to float round-off: on a random
// 16-64-64-4 MLP, and in the action of a learner whose h has a random (nonzero) output layer.
TEST(OffPolicyUpdate, OneStateForwardEqualsTheBatchedOneToFloatRoundOff) {
  torch::manual_seed(11);
  const FlatMlp net = make_mlp({16, 64, 64, 4});
  const auto x = torch::randn({1, 16}, torch::kFloat);
  const Eigen::VectorXf xe = Eigen::Map<const Eigen::VectorXf>(x.data_ptr<float>(), 16);
  const Eigen::VectorXf one = mlp_forward_one(net, xe);
  const auto batched = mlp_forward(net, x).detach();
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(one[j], batched[0][j].item<float>(), 1e-5f) << j;

  TinyCase c(/*a=*/1.0, /*kl_lambda=*/0.0, /*policy_offset=*/0.0, [](OffPolicyConfig& cfg) {
    cfg.residual_hidden = 8;
    cfg.residual_base = ResidualBase::Applied;
  });
  auto& h = c.l.residual->net.flat;
  {
    torch::NoGradGuard no_grad;
    h.narrow(0, h.numel() - 9, 9).uniform_(-1.0, 1.0);  // the output layer (8 weights, a bias)
  }
  Observation o;
  o.x = c.x;
  o.obs = Eigen::Vector3d(std::cos(c.x[0]), std::sin(c.x[0]), c.x[1]);  // h's (the critic's) state
  o.region = c.r;
  const auto s = to_row(o.obs), base = torch::full({1, 1}, 0.5, torch::kDouble);  // u = 0.5
  const double by_torch =
      clip_box(c.l.core.box, base + residual_forward(c.l.residual->net, h, s, base)).item<double>();
  EXPECT_NE(by_torch, 0.5);  // h acts
  EXPECT_NEAR(actor_action(c.l, o)[0], by_torch, 1e-6);
}

// clip_box_inward: the clip's value; the gradient of an inside component as is; a saturated
// component's gradient only when a descent step (-grad) moves it back into the box.
TEST(OffPolicyUpdate, InwardClipPassesOnlyGradientsThatBringASaturatedActionBack) {
  const ActionBox box = make_action_box(Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(1, 1, 1),
                                        0.1, "test");
  const auto u = torch::tensor({{-3.0, 0.5, 3.0}}, torch::kDouble).requires_grad_(true);
  const auto clipped = clip_box_inward(box, u);
  EXPECT_TRUE(torch::equal(clipped, clip_box(box, u.detach())));
  // Loss +sum(u): descent lowers every component, i.e. brings the one above the box (3) back
  // and pushes the one below (-3) further out.
  auto g = torch::autograd::grad({clipped.sum()}, {u})[0];
  EXPECT_EQ(g[0][0].item<double>(), 0.0);
  EXPECT_EQ(g[0][1].item<double>(), 1.0);
  EXPECT_EQ(g[0][2].item<double>(), 1.0);
  // Loss -sum(u): the opposite.
  g = torch::autograd::grad({(-clip_box_inward(box, u)).sum()}, {u})[0];
  EXPECT_EQ(g[0][0].item<double>(), -1.0);
  EXPECT_EQ(g[0][1].item<double>(), -1.0);
  EXPECT_EQ(g[0][2].item<double>(), 0.0);
  // The plain clip passes nothing where saturated.
  g = torch::autograd::grad({clip_box(box, u).sum()}, {u})[0];
  EXPECT_EQ(g[0][0].item<double>(), 0.0);
  EXPECT_EQ(g[0][2].item<double>(), 0.0);
}

}  // namespace
}  // namespace plcbc::rl
