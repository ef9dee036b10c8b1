// PLCBC-DDPG's per-region machinery on the pendulum's explicit law: routing of transitions to
// the buffer of x_t's region, and gradients reaching only the regions that own the samples.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "clone/build_clone.h"
#include "envs/make_env.h"
#include "pwa/locate.h"
#include "rl/agent.h"
#include "rl/region_actor.h"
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

/// PLCBC's learner on the pendulum's law with `cfg`, and its region actor.
OffPolicy plcbc_learner(const PendulumWithLaw& p, const OffPolicyConfig& cfg) {
  TrainConfig tc = default_config(Algo::Plcbc);
  tc.off_policy = cfg;
  return make_off_policy_learner(tc, *p.env, p.law, 5);
}
const RegionActor& region_actor(const OffPolicy& a) {
  return static_cast<const RegionActor&>(*a.actor);
}
std::vector<Eigen::MatrixXd> weights(const OffPolicy& a, int64_t regions) {
  std::vector<Eigen::MatrixXd> w;
  for (int64_t r = 0; r < regions; ++r) w.push_back(region_actor(a).weight(r));
  return w;
}

TEST(PlcbcRouting, TransitionsGoToTheBufferOfTheirStatesRegionAndOnlyOwnersLearn) {
  const PendulumWithLaw p;
  const auto& env = p.env;
  const PwaLaw& law = p.law;
  const auto regions = static_cast<int64_t>(law.regions.size());
  OffPolicyConfig cfg = plcbc_defaults();
  cfg.batch_size = 32;
  OffPolicy s = plcbc_learner(p, cfg);
  const auto w0 = weights(s, regions);

  // Collect 400 steps from several starts; no updates yet.
  auto e = env->clone();
  for (int ep = 0; ep < 2; ++ep) {
    Observation o = s.actor->observe(*e, e->reset(episode_seed(11, ep)));
    for (int t = 0; t < 200; ++t) {
      EXPECT_EQ(o.region, law_region(law, o.x));  // the clone's location = the law's
      o = explore_step(s, *e, o, 0);
    }
  }
  int64_t total = 0, nonempty = 0;
  for (int64_t r = 0; r < regions; ++r) {
    total += s.buffer.region_size(r);
    if (s.buffer.region_size(r) == 0) continue;
    ++nonempty;
    const Batch b = region_contents(s.buffer, r);
    for (Eigen::Index i = 0; i < b.x.cols(); ++i) {
      const Eigen::VectorXd x = b.x.col(i);
      EXPECT_EQ(law_region(law, x), r) << "transition stored in the wrong region's buffer";
      EXPECT_EQ(b.region[static_cast<std::size_t>(i)], r);
      EXPECT_EQ(b.next_region[static_cast<std::size_t>(i)],
                law_region(law, Eigen::VectorXd(b.next_x.col(i))));
      // The critic's state is the observation (cos, sin, thetadot) of the same state.
      EXPECT_NEAR(b.state_action(0, i), std::cos(x[0]), 1e-6);
      EXPECT_NEAR(b.state_action(1, i), std::sin(x[0]), 1e-6);
    }
  }
  EXPECT_EQ(total, 400);
  EXPECT_GE(nonempty, 2) << "the test needs transitions in more than one region";

  // Updates: only regions with stored transitions may change.
  for (int k = 0; k < 50; ++k) update(s);
  const auto w1 = weights(s, regions);
  int64_t changed = 0;
  for (int64_t r = 0; r < regions; ++r) {
    const bool moved = w0[static_cast<std::size_t>(r)] != w1[static_cast<std::size_t>(r)];
    if (s.buffer.region_size(r) == 0)
      EXPECT_FALSE(moved) << "region " << r << " has no data but its policy moved";
    changed += moved;
  }
  EXPECT_GT(changed, 0);
}

TEST(PlcbcRouting, KlTermHoldsThePolicyNearTheMpc) {
  const PendulumWithLaw p;
  const auto regions = static_cast<int64_t>(p.law.regions.size());
  double drift[2];
  int i = 0;
  for (double lambda : {0.0, 1000.0}) {
    OffPolicyConfig cfg = plcbc_defaults();
    cfg.kl_lambda = lambda;
    cfg.actor_lr = 1e-2;
    OffPolicy s = plcbc_learner(p, cfg);
    const auto w0 = weights(s, regions);
    auto e = p.env->clone();
    Observation o = s.actor->observe(*e, e->reset(3));
    for (int t = 0; t < 200; ++t) {
      o = explore_step(s, *e, o, 0);
      if (s.buffer.size() >= cfg.learning_starts) update(s);
    }
    const auto w1 = weights(s, regions);
    drift[i] = 0.0;
    for (int64_t r = 0; r < regions; ++r)
      drift[i] = std::max(drift[i], (w1[static_cast<std::size_t>(r)] -
                                     w0[static_cast<std::size_t>(r)]).cwiseAbs().maxCoeff());
    ++i;
  }
  EXPECT_LT(drift[1], 0.5 * drift[0]) << "lambda 0: " << drift[0] << ", lambda 1000: " << drift[1];
}

}  // namespace
}  // namespace plcbc::rl
