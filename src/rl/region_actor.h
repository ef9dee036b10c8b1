#pragma once
// The actor of PLCBC-DDPG (the paper's Algorithms 1 and 2): the clone's network with its
// location part frozen, one affine policy pi_r(x) = F_r x + g_r per region on the MPC parameter
// x, in the MPC's action coordinates, optionally plus a residual h shared by all regions
// (the paper's remark in Section 5):
//   mu = base + h(s, base),  base = lin (residual_base affine) or clip(lin) (applied),
//   lin = F_r x + g_r,
// where s is the critic's state. h's output layer starts at zero, so the untrained actor is the
// MPC exactly. pi_old of the KL term is the clone (kl_reference initial) or the policy at the
// start of the episode (previous).
//
// Updates are region-sparse, so one costs about a DDPG update whatever the region count (70k on
// the quadcopter): only the regions of a minibatch are touched.
//  - Adam is per region (PyTorch's SparseAdam idea): a region's moments and its bias-correction
//    step count advance only when it has samples in the batch, so it learns from its own buffer
//    only and is not moved by stale momentum.
//  - Target policies are soft-updated lazily but exactly: between two updates of region r its
//    parameters p_r are constant, so k dense soft updates give
//    target_r <- p_r + (1 - tau)^k (target_r - p_r), applied when the target is read or p_r
//    changes (`synced_at_` = the actor-update count at which it was last brought up to date).
// Acting locates a state with the law's PointLocator (the same rule as the location network:
// lowest containing index, else least violation).
#include <memory>
#include <random>

#include "clone/plcbc_network.h"
#include "pwa/locate.h"
#include "rl/off_policy.h"

namespace plcbc::rl {

/// The critic's state for an observation and an MPC parameter (off_policy.critic_input).
Eigen::VectorXd critic_state(CriticInput which, const Eigen::VectorXd& obs,
                             const Eigen::VectorXd& x);

class RegionActor : public Actor {
 public:
  /// From the clone of the law that `locator` locates in; h (cfg.residual_hidden > 0) on
  /// [critic_state_size | m] initialised from `init`.
  RegionActor(const OffPolicyConfig& cfg, const ActionBox& box, const PlcbcNetwork& clone,
              std::shared_ptr<const PointLocator> locator, int critic_state_size,
              std::mt19937_64& init);

  Observation observe(const Env& env, const Eigen::VectorXd& obs) override;
  Eigen::VectorXd to_env(const Env& env, const Eigen::VectorXd& u) const override {
    return env.action_from_mpc(u);
  }
  Eigen::VectorXd from_env(const Env& env, const Eigen::VectorXd& a) const override {
    return env.action_to_mpc(a);
  }
  Eigen::VectorXd act(const Observation& o) override;
  void target_actions(const Batch& b, nn::Mat<double>& u2) override;
  const nn::Mat<double>& mean(const Batch& b) override;
  const nn::Mat<double>* reference_mean(const Batch& b) override;
  void learn(const nn::Mat<double>& dmu) override;
  void begin_episode() override;
  void save(torch::serialize::OutputArchive& ar) const override;
  void load(torch::serialize::InputArchive& ar) override;

  /// The gradient of the loss with respect to the actor's parameters from dL/dmu of the last
  /// mean(): each region of the batch's dL/d[vec(F_r); g_r] (column i for regions[i]) and
  /// h's dL/dparams (empty without h). learn() applies it.
  struct Gradient {
    std::vector<int64_t> regions;  // the batch's distinct regions, sorted
    nn::Mat<double> params;        // [m n + m, regions]
    nn::Vec<float> h;
  };
  const Gradient& gradient(const nn::Mat<double>& dmu);
  /// The MLP h (for tests): its parameters and its forward on [s; base].
  const nn::Mlp<float>* residual() const { return residual_ ? &h_ : nullptr; }

  /// Test hooks: sets region r's law (F [m, n], g [m]) in the online policy, its target or its
  /// reference pi_old; h's online parameters (nullptr without h).
  enum class Copy { Online, Target, Reference };
  void set_law(Copy which, int64_t r, const Eigen::MatrixXd& F, const Eigen::VectorXd& g);
  nn::Vec<float>* residual_params() { return residual_ ? &h_.params : nullptr; }

  /// Region r's current affine law (F_r [m, n], g_r [m]), for tests and diagnostics.
  Eigen::MatrixXd weight(int64_t r) const;
  Eigen::VectorXd bias(int64_t r) const;
  /// Adam steps region r has taken.
  int64_t adam_steps(int64_t r) const { return steps_[static_cast<std::size_t>(r)]; }

 private:
  using Params = nn::Mat<double>;  // column r = [vec(F_r) (column-major m x n); g_r]
  /// lin = F_r x + g_r for each column, the parameters P, regions `region`.
  void affine(const Params& P, const nn::Mat<double>& x, const std::vector<int64_t>& region,
              nn::Mat<double>& lin) const;
  /// mu from lin: lin itself without h, else base + h(s, base) with the parameters of `h`.
  void add_residual(const nn::Mlp<float>* h, const nn::Mat<float>& s, nn::Mat<double>& lin,
                    nn::Tape<float>& tape, nn::Mat<double>& mu);
  void sync_targets(const std::vector<int64_t>& regions);

  OffPolicyConfig cfg_;
  ActionBox box_;
  std::shared_ptr<const PointLocator> locator_;
  int64_t n_ = 0, m_ = 0;
  Params params_, target_, reference_, adam_m_, adam_v_;
  std::vector<int64_t> steps_, synced_at_;
  int64_t clock_ = 0;  // actor updates so far
  bool residual_ = false;
  nn::Mlp<float> h_, h_target_, h_reference_;
  nn::Adam<float> h_opt_;
  // The last mean()'s intermediates, for learn().
  nn::Mat<double> lin_, base_, mu_, mu_old_, x_;
  nn::Mat<float> s_, h_in_, dh_in_;
  std::vector<int64_t> region_;
  nn::Tape<float> tape_;          // h's forward in mean(), for learn()
  nn::Tape<float> scratch_tape_;  // h's other forwards (target, reference)
  Gradient grad_;
};

}  // namespace plcbc::rl
