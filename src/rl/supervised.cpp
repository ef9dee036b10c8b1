#include "rl/supervised.h"

#include <torch/torch.h>

#include <vector>

#include "rl/agent.h"
#include "rl/tensor_net.h"

namespace plcbc::rl {

SupervisedData mpc_dataset(const Env& proto, const PwaLaw& law, const SupervisedConfig& cfg) {
  auto env = proto.clone();
  std::vector<Eigen::VectorXd> obs, act;
  const PointLocator locator(law);
  auto label = [&](const Eigen::VectorXd& o) {
    obs.push_back(o);
    act.push_back(env->action_from_mpc(mpc_u0(law, locator, env->mpc_parameter())));
  };
  for (int i = 0; i < cfg.rollout_episodes; ++i) {
    Eigen::VectorXd o = env->reset(2'000'000ULL + static_cast<std::uint64_t>(i));
    for (int t = 0; t < env->max_steps(); ++t) {
      label(o);
      const StepResult r = env->step(act.back());
      o = r.observation;
      if (r.terminated || r.truncated) break;
    }
  }
  for (int i = 0; i < cfg.sampled_states; ++i)
    label(env->reset(3'000'000ULL + static_cast<std::uint64_t>(i)));
  SupervisedData d;
  d.observations.resize(static_cast<Eigen::Index>(obs.size()), proto.observation_low().size());
  d.actions.resize(static_cast<Eigen::Index>(act.size()), proto.action_low().size());
  for (std::size_t i = 0; i < obs.size(); ++i) {
    d.observations.row(static_cast<Eigen::Index>(i)) = obs[i].transpose();
    d.actions.row(static_cast<Eigen::Index>(i)) = act[i].transpose();
  }
  return d;
}

namespace {

torch::Tensor to_tensor(const Eigen::MatrixXd& m) {
  // Eigen is column-major: build the row-major tensor from the transpose's storage.
  const Eigen::MatrixXd t = m.transpose();
  return torch::from_blob(const_cast<double*>(t.data()), {m.rows(), m.cols()}, torch::kDouble)
      .clone()
      .to(torch::kFloat);
}

}  // namespace

double pretrain_actor(MlpLearner& l, const Env& env, const PwaLaw& law,
                      const SupervisedConfig& cfg, std::uint64_t) {
  const SupervisedData d = mpc_dataset(env, law, cfg);
  const auto X = to_tensor(d.observations), U = to_tensor(d.actions);
  auto predict = [&](const torch::Tensor& x) { return mlp_policy(l, l.actor, x); };
  auto& s = l.core;
  AdamState opt = make_adam({l.actor.flat}, cfg.lr);
  const int64_t N = X.size(0), B = std::min<int64_t>(cfg.batch_size, N);
  const int64_t steps_per_epoch = std::max<int64_t>(1, N / B);
  for (int e = 0; e < cfg.epochs; ++e) {
    for (int64_t k = 0; k < steps_per_epoch; ++k) {
      auto idx = torch::empty({B}, torch::kLong);
      for (int64_t i = 0; i < B; ++i)
        idx.data_ptr<int64_t>()[i] = static_cast<int64_t>(s.rng() % static_cast<uint64_t>(N));
      const auto loss =
          (predict(X.index_select(0, idx)) - U.index_select(0, idx)).square().sum(1).mean();
      adam_step(opt, {l.actor.flat}, torch::autograd::grad({loss}, {l.actor.flat}));
    }
  }
  torch::NoGradGuard no_grad;
  l.actor_target.flat.copy_(l.actor.flat);
  return (predict(X) - U).square().sum(1).mean().item<double>();
}

}  // namespace plcbc::rl
