// One update of the off-policy core on a tiny case whose every number is computed by hand: the
// critic's target, the sign of the actor's step, and the KL term's gradient.
//
// Set-up: the pendulum's explicit law (PLCBC actor), a replay buffer holding ONE transition (so
// every minibatch row is that transition) and a critic of width 1 whose weights are set so
// that, for every observation s,
//   Q(s, u) = w3 * relu(w2 * relu(a * u + b1)) = -(a * u + b1)        (w2 = 1, w3 = -1)
// while a * u + b1 > 0. With a = 1 the actor's Q-gradient is dL/du = -dQ/du = +1; with a = 0, Q is
// constant and only the KL term acts. The critic's step size is 1e-12, so the actor sees the
// critic as set (to 1e-9). Adam's first step moves each parameter with a gradient by lr against
// the gradient's sign.
#include <gtest/gtest.h>

#include <functional>

#include "envs/make_env.h"
#include "pwa/pwa_law.h"
#include "rl/agent.h"
#include "rl/region_actor.h"

namespace plcbc::rl {
namespace {

constexpr double kB1 = 10.0, kGamma = 0.9, kReward = -2.0, kLr = 1e-3;

struct TinyCase {
  std::unique_ptr<Env> env = make_env("pendulum");
  PwaLaw law = solve_complete_law(env->mpc_problem(), "pendulum");
  OffPolicy l;
  Eigen::Vector2d x{0.05, 0.0}, x2{0.06, 0.2};  // MPC parameters near the upright
  int64_t r = 0, r2 = 0;

  RegionActor& actor() { return static_cast<RegionActor&>(*l.actor); }
  Observation at(const Eigen::Vector2d& p) {
    Observation o;
    o.x = p;
    o.obs = Eigen::Vector3d(std::cos(p[0]), std::sin(p[0]), p[1]);
    o.region = law_region(p);
    return o;
  }
  int64_t law_region(const Eigen::Vector2d& p) const { return PointLocator(law).safe_region(p); }

  TinyCase(double a, double kl_lambda, double policy_offset,
           const std::function<void(OffPolicyConfig&)>& tweak = {}) {
    TrainConfig tc = default_config(Algo::Plcbc);
    OffPolicyConfig& cfg = tc.off_policy;
    if (tweak) tweak(cfg);
    cfg.hidden = 1;
    cfg.batch_size = 4;
    cfg.learning_starts = 1;
    cfg.gamma = kGamma;
    cfg.critic_lr = 1e-12;
    cfg.actor_lr = kLr;
    cfg.kl_lambda = kl_lambda;
    cfg.kl_sigma = 0.25;  // sigma = 0.25 * half range (2) = 0.5
    l = make_off_policy_learner(tc, *env, law, 3);
    r = law_region(x);
    r2 = law_region(x2);
    // Region policies by hand: u = 0.5 at x (F = 0, g = 0.5), target of r2 gives u2 = 0.3.
    const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(1, 2);
    for (int64_t k = 0; k < static_cast<int64_t>(law.regions.size()); ++k) {
      actor().set_law(RegionActor::Copy::Online, k, zero, Eigen::VectorXd::Constant(1, 0.5));
      actor().set_law(RegionActor::Copy::Reference, k, zero, Eigen::VectorXd::Constant(1, 0.5));
      actor().set_law(RegionActor::Copy::Target, k, zero, Eigen::VectorXd::Constant(1, 0.3));
    }
    // pi differs from pi_old by the offset in region r.
    actor().set_law(RegionActor::Copy::Online, r, zero,
                    Eigen::VectorXd::Constant(1, 0.5 + policy_offset));
    // Critic (and its target): sizes {3 + 1, 1, 1, 1}; layer 0 weights [0, 0, 0, a], bias b1.
    nn::Vec<float> q(9);
    q << 0.f, 0.f, 0.f, float(a), float(kB1), 1.f, 0.f, -1.f, 0.f;
    l.critics[0].params = l.critic_targets[0].params = q;
    const Observation o = at(x), o2 = at(x2);
    store(l, o, Eigen::VectorXd::Constant(1, 0.4), kReward, o2, false);
  }
  /// dL/dmu of the actor loss at a minibatch (the Q term, clipped, plus the KL term), and the
  /// actor's gradient from it: update()'s step 3 written out with the named parts.
  const RegionActor::Gradient& actor_gradient() {
    Batch b;
    sample(l.buffer, l.cfg.batch_size, l.rng, b);
    const nn::Mat<double> mu = actor().mean(b);
    nn::Mat<double> u = mu;
    clip_columns(l.box, u);
    nn::Mat<float> sa(b.state_action.rows(), b.size()), du;
    sa.topRows(3) = b.state_action.topRows(3);
    sa.bottomRows(1) = u.cast<float>();
    nn::Tape<float> tape;
    q_term_gradient(l.critics[0], sa, 1, tape, du);
    nn::Mat<double> dmu = du.cast<double>();
    clip_backward(l.box, l.cfg.clip_gradient, mu, dmu);
    if (const nn::Mat<double>* old = actor().reference_mean(b))
      add_kl_gradient(l.cfg.kl_lambda, l.kl_inv_sigma2, mu, *old, dmu);
    return actor().gradient(dmu);
  }
};

TEST(OffPolicyUpdate, CriticTargetIsRewardPlusDiscountedTargetQAtTheTargetPolicysAction) {
  TinyCase c(/*a=*/1.0, /*kl_lambda=*/0.0, 0.0);
  ASSERT_EQ(c.l.critics[0].params.size(), 9);
  Batch b;
  sample(c.l.buffer, 4, c.l.rng, b);
  // Target policy of x''s region: u2 = 0.3 (F = 0).
  nn::Mat<double> u2;
  c.actor().target_actions(b, u2);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(u2(0, i), 0.3, 1e-12);
  // y = r + gamma Qbar(s', 0.3) = r - gamma (0.3 + b1); the critic's loss at the stored action
  // u = 0.4 is (y - Q(s, 0.4))^2 with Q(s, 0.4) = -(0.4 + b1).
  const UpdateInfo info = update(c.l);
  const double y_hand = kReward + kGamma * -(0.3 + kB1), q_hand = -(0.4 + kB1);
  EXPECT_NEAR(info.critic_loss, (y_hand - q_hand) * (y_hand - q_hand), 1e-3);
  EXPECT_TRUE(info.actor_updated);
}

TEST(OffPolicyUpdate, ActorStepsTowardHigherQ) {
  TinyCase c(/*a=*/1.0, /*kl_lambda=*/0.0, 0.0);
  // L = -mean Q(s, u) with dQ/du = -1: dL/du = +1/B per row, summed over the B = 4 rows of the
  // one transition: dL/dg = 1 and dL/dF = x (the region's policy is F x + g).
  const RegionActor::Gradient& g = c.actor_gradient();
  ASSERT_EQ(g.regions, std::vector<int64_t>{c.r});
  EXPECT_NEAR(g.params(2, 0), 1.0, 1e-6);          // g (after F's two entries)
  EXPECT_NEAR(g.params(0, 0), c.x[0], 1e-7);       // F's angle entry
  EXPECT_NEAR(g.params(1, 0), 0.0, 1e-12);         // F's speed entry (x[1] = 0)
  update(c.l);
  // Adam's first step moves g by -lr: Q is decreasing in u, so the step lowers the action.
  EXPECT_NEAR(c.actor().bias(c.r)[0], 0.5 - kLr, 1e-9);
}

TEST(OffPolicyUpdate, KlGradientIsLambdaTimesOffsetOverSigmaSquared) {
  const double lambda = 2.0, offset = 0.1, sigma = 0.5;
  TinyCase c(/*a=*/0.0, lambda, offset);  // Q constant: only the KL term has a gradient
  // d/dg [lambda * (mu - mu_old)^2 / (2 sigma^2)] = lambda * offset / sigma^2 = 0.8.
  EXPECT_NEAR(c.actor_gradient().params(2, 0), lambda * offset / (sigma * sigma), 1e-9);
  update(c.l);
  // The step moves the policy back toward pi_old by lr.
  EXPECT_NEAR(c.actor().bias(c.r)[0], 0.5 + offset - kLr, 1e-9);
  // Regions without samples are untouched.
  for (int64_t k = 0; k < static_cast<int64_t>(c.law.regions.size()); ++k)
    if (k != c.r) EXPECT_EQ(c.actor().adam_steps(k), 0);
}

TEST(OffPolicyUpdate, ResidualStartsAtZeroSoTheActorIsTheMpcAndThenLearns) {
  auto env = make_env("pendulum");
  const PwaLaw law = solve_complete_law(env->mpc_problem(), "pendulum");
  TrainConfig tc = default_config(Algo::Plcbc);
  tc.off_policy.residual_hidden = 16;
  OffPolicy with = make_off_policy_learner(tc, *env, law, 3);
  tc.off_policy.residual_hidden = 0;
  OffPolicy without = make_off_policy_learner(tc, *env, law, 3);
  ASSERT_NE(static_cast<RegionActor&>(*with.actor).residual(), nullptr);
  // Before training both act exactly alike (the residual's output layer is zero).
  auto e = env->clone();
  Eigen::VectorXd obs = e->reset(5);
  for (int t = 0; t < 50; ++t) {
    const Eigen::VectorXd a = with.actor->act(with.actor->observe(*e, obs));
    EXPECT_EQ(a, without.actor->act(without.actor->observe(*e, obs)));
    obs = e->step(a).observation;
  }
  // After updates, the residual's parameters have moved (it learns). The transitions are near
  // the upright, where the affine law is inside the input box: with the default (affine) base h
  // has no gradient where the law saturates (the test below), and a trajectory of the MPC from
  // a random start hangs in a saturated region, so a test on it would hinge on round-off.
  const PointLocator locator(law);
  for (int k = 0; k < 100; ++k) {
    const Eigen::Vector2d x(0.002 * (k - 50), 0.01 * (k % 7 - 3));
    const Eigen::Vector2d x2 = 0.9 * x;
    Observation o, o2;
    o.x = x;
    o.obs = Eigen::Vector3d(std::cos(x[0]), std::sin(x[0]), x[1]);
    o.region = locator.safe_region(x);
    o2.x = x2;
    o2.obs = Eigen::Vector3d(std::cos(x2[0]), std::sin(x2[0]), x2[1]);
    o2.region = locator.safe_region(x2);
    const Eigen::VectorXd u = with.actor->act(o);
    ASSERT_LT(std::abs(u[0]), 2.0);  // inside the box: the law is not saturated here
    store(with, o, u, -x.squaredNorm(), o2, false);
  }
  const nn::Vec<float> h0 = *static_cast<RegionActor&>(*with.actor).residual_params();
  for (int k = 0; k < 20; ++k) update(with);
  EXPECT_GT((*static_cast<RegionActor&>(*with.actor).residual_params() - h0).cwiseAbs().maxCoeff(),
            0.0f);
}

/// h's output layer (m = 1): its 8 weights and its bias, the last 9 parameters.
nn::Vec<float> output_layer(TinyCase& c) { return c.actor().residual_params()->tail(9); }

// Where region r's affine law saturates (g = 5 > the box's 2), the residual around the unclipped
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
    EXPECT_EQ(c.actor().act(c.at(c.x))[0], 2.0);  // clip(5): the MPC's saturated action
    const nn::Vec<float> out0 = output_layer(c);
    update(c.l);
    const float moved = (output_layer(c) - out0).cwiseAbs().maxCoeff();
    if (base == ResidualBase::Affine)
      EXPECT_EQ(moved, 0.0f);
    else
      EXPECT_GT(moved, 1e-5f);  // Adam's first step moves each entry with a gradient by ~lr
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
  const nn::Vec<float> h0 = *c.actor().residual_params();
  const auto moved = [&] { return (*c.actor().residual_params() - h0).cwiseAbs().maxCoeff(); };
  update(c.l);
  update(c.l);
  EXPECT_EQ(moved(), 0.0f);  // actor updates 0 and 1: h untouched
  EXPECT_EQ(c.l.actor_updates, 2);
  update(c.l);
  EXPECT_GT(moved(), 1e-5f);  // update 2: h's first Adam step
}

// Acting evaluates the actor on one state (nn::forward_one for h); the update evaluates it on a
// batch (nn::forward). Both are the same float network, so they agree to float round-off, here
// with a random (nonzero) output layer of h.
TEST(OffPolicyUpdate, ActingEqualsTheBatchedMeanToFloatRoundOff) {
  TinyCase c(/*a=*/1.0, /*kl_lambda=*/0.0, /*policy_offset=*/0.0, [](OffPolicyConfig& cfg) {
    cfg.residual_hidden = 8;
    cfg.residual_base = ResidualBase::Applied;
  });
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (Eigen::Index i = 0; i < 9; ++i) c.actor().residual_params()->tail(9)[i] = u(rng);
  const Observation o = c.at(c.x);
  Batch b;
  sample(c.l.buffer, 4, c.l.rng, b);  // every row is the stored transition from x
  const double batched = std::clamp(c.actor().mean(b)(0, 0), -2.0, 2.0);
  EXPECT_NE(batched, 0.5);  // h acts
  EXPECT_NEAR(c.actor().act(o)[0], batched, 1e-6);
}

}  // namespace
}  // namespace plcbc::rl
