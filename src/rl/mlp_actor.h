#pragma once
// The actor of DDPG, TD3 and SP+DDPG: an MLP on the observation, squashed into the env's action
// box by mid + half * tanh(z), with a target copy and one Adam state.
#include <random>

#include "rl/off_policy.h"

namespace plcbc::rl {

class MlpActor : public Actor {
 public:
  /// [n_obs, hidden, hidden, m] initialised from `init`.
  MlpActor(const OffPolicyConfig& cfg, const ActionBox& box, int n_obs, std::mt19937_64& init);

  Observation observe(const Env&, const Eigen::VectorXd& obs) override { return {obs, {}, 0}; }
  Eigen::VectorXd act(const Observation& o) override;
  void target_actions(const Batch& b, nn::Mat<double>& u2) override;
  const nn::Mat<double>& mean(const Batch& b) override;
  void learn(const nn::Mat<double>& dmu) override;
  void save(torch::serialize::OutputArchive& ar) const override;
  void load(torch::serialize::InputArchive& ar) override;

  /// The policy on observations [n, B] with the online network (SP+DDPG's pre-training); the
  /// gradient dL/dparams from dL/d(action) of that call (or of the last mean()); one Adam step.
  const nn::Mat<double>& forward(const nn::Mat<float>& obs);
  const nn::Vec<float>& gradient(const nn::Mat<double>& du);
  void step(const nn::Mat<double>& du, nn::Adam<float>& opt);
  const nn::Mlp<float>& net() const { return net_; }
  /// act() is mid + half * tanh(net(obs)), per input.
  const Eigen::VectorXd& mid() const { return mid_; }
  const Eigen::VectorXd& half() const { return half_; }
  Eigen::Index n_params() const { return net_.params.size(); }
  /// target <- online (after the pre-training).
  void sync_target() { target_ = net_; }

 private:
  void squash(const nn::Mat<float>& z, nn::Mat<double>& out) const;  // mid + half * tanh(z)

  double tau_;
  Eigen::VectorXd mid_, half_;
  nn::Mlp<float> net_, target_;
  nn::Adam<float> opt_;
  nn::Tape<float> tape_, target_tape_;
  nn::Mat<float> obs_, dz_;
  nn::Mat<double> mu_;
  nn::Vec<float> grad_;
};

}  // namespace plcbc::rl
