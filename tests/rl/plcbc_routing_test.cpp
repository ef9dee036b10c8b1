// PLCBC-DDPG's per-region machinery on the pendulum's explicit law: routing of transitions to
// the buffer of x_t's region, and gradients reaching only the regions that own the samples.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "clone/build_clone.h"
#include "envs/make_env.h"
#include "pwa/locate.h"
#include "rl/explore.h"
#include "rl/plcbc_learner.h"
#include "rl/rl_random.h"
#include "rl/train.h"
#include "rl_test_util.h"

namespace plcbc::rl {
namespace {

/// The law's own region of x (pwa's safe answer: outside the domain, clip to the box first).
int law_region(const PwaLaw& law, const Eigen::VectorXd& x) {
  int r = kOutside;
  law_safe_action(law, x, &r);
  return r;
}

/// The pendulum and its explicit law, as `plcbc train` builds them; one thread.
struct PendulumWithLaw {
  std::unique_ptr<Env> env = make_env("pendulum");
  testing::TempDir dir{"plcbc_law"};
  PwaLaw law;
  PendulumWithLaw() {
    torch::set_num_threads(1);
    TrainOptions o;
    o.out_dir = dir.str();
    law = law_for_run(*env, o);
  }
};

TEST(PlcbcRouting, TransitionsGoToTheBufferOfTheirStatesRegionAndOnlyOwnersLearn) {
  const PendulumWithLaw p;
  const auto& env = p.env;
  const PwaLaw& law = p.law;
  OffPolicyConfig cfg = plcbc_defaults();
  cfg.batch_size = 32;
  PlcbcLearner s = make_plcbc_learner(cfg, *env, build_clone(law), 5);
  const auto w0 = s.actor.net->policy->weight.detach().clone();

  // Collect 400 steps from several starts; no updates yet.
  auto e = env->clone();
  for (int ep = 0; ep < 2; ++ep) {
    Observation o = observe(s, *e, e->reset(episode_seed(11, ep)));
    for (int t = 0; t < 200; ++t) {
      EXPECT_EQ(o.region, law_region(law, o.x));  // the clone's location = the law's
      explore_step(s, *e, o);
    }
  }
  int64_t total = 0, nonempty = 0;
  for (int64_t r = 0; r < static_cast<int64_t>(law.regions.size()); ++r) {
    total += s.core.buffer.region_size(r);
    if (s.core.buffer.region_size(r) == 0) continue;
    ++nonempty;
    const Batch b = region_contents(s.core.buffer, r);
    for (int64_t i = 0; i < b.x.size(0); ++i) {
      const Eigen::VectorXd x = to_eigen(b.x[i]);
      EXPECT_EQ(law_region(law, x), r) << "transition stored in the wrong region's buffer";
      EXPECT_EQ(b.region[i].item<int64_t>(), r);
      EXPECT_EQ(b.next_region[i].item<int64_t>(), law_region(law, to_eigen(b.next_x[i])));
      // The critic's state is the observation (cos, sin, thetadot) of the same state.
      EXPECT_NEAR(b.state[i][0].item<double>(), std::cos(x[0]), 1e-6);
      EXPECT_NEAR(b.state[i][1].item<double>(), std::sin(x[0]), 1e-6);
    }
  }
  EXPECT_EQ(total, 400);
  EXPECT_GE(nonempty, 2) << "the test needs transitions in more than one region";

  // Updates: only regions with stored transitions may change.
  for (int k = 0; k < 50; ++k) update(s);
  const auto w1 = s.actor.net->policy->weight.detach();
  int64_t changed = 0;
  for (int64_t r = 0; r < w1.size(0); ++r) {
    const bool moved = !torch::equal(w0[r], w1[r]);
    if (s.core.buffer.region_size(r) == 0)
      EXPECT_FALSE(moved) << "region " << r << " has no data but its policy moved";
    changed += moved;
  }
  EXPECT_GT(changed, 0);
  // The location network stays frozen.
  EXPECT_TRUE(s.actor.net->location_frozen());
}

TEST(PlcbcRouting, KlTermHoldsThePolicyNearTheMpc) {
  const PendulumWithLaw p;
  const auto& env = p.env;
  const PwaLaw& law = p.law;
  double drift[2];
  int i = 0;
  for (double lambda : {0.0, 1000.0}) {
    OffPolicyConfig cfg = plcbc_defaults();
    cfg.kl_lambda = lambda;
    cfg.actor_lr = 1e-2;
    PlcbcLearner s = make_plcbc_learner(cfg, *env, build_clone(law), 5);
    const auto w0 = s.actor.net->policy->weight.detach().clone();
    auto e = env->clone();
    Observation o = observe(s, *e, e->reset(3));
    for (int t = 0; t < 200; ++t) {
      explore_step(s, *e, o);
      if (s.core.buffer.size() >= cfg.learning_starts) update(s);
    }
    drift[i++] = (s.actor.net->policy->weight.detach() - w0).abs().max().item<double>();
  }
  EXPECT_LT(drift[1], 0.5 * drift[0]) << "lambda 0: " << drift[0] << ", lambda 1000: " << drift[1];
}

}  // namespace
}  // namespace plcbc::rl
