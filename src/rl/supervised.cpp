#include "rl/supervised.h"

#include <algorithm>
#include <vector>

#include "rl/agent.h"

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
    const Eigen::VectorXd first = env->reset(2'000'000ULL + static_cast<std::uint64_t>(i));
    run_episode(*env, first, [&](const Env&, const Eigen::VectorXd& o) {
      label(o);
      return act.back();
    }, {}, false);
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

double pretrain_actor(MlpActor& actor, std::mt19937_64& rng, const Env& env, const PwaLaw& law,
                      const SupervisedConfig& cfg) {
  const SupervisedData d = mpc_dataset(env, law, cfg);
  const nn::Mat<float> X = d.observations.transpose().cast<float>();  // [n, N]
  const nn::Mat<double> U = d.actions.transpose();                    // [m, N]
  nn::Adam<float> opt = nn::make_adam<float>(actor.n_params(), cfg.lr);
  const Eigen::Index N = X.cols(), B = std::min<Eigen::Index>(cfg.batch_size, N);
  const Eigen::Index steps_per_epoch = std::max<Eigen::Index>(1, N / B);
  nn::Mat<float> xb(X.rows(), B);
  nn::Mat<double> ub(U.rows(), B);
  for (int e = 0; e < cfg.epochs; ++e) {
    for (Eigen::Index k = 0; k < steps_per_epoch; ++k) {
      for (Eigen::Index i = 0; i < B; ++i) {
        const auto j = static_cast<Eigen::Index>(rng() % static_cast<std::uint64_t>(N));
        xb.col(i) = X.col(j);
        ub.col(i) = U.col(j);
      }
      // Loss mean_i ||pi(o_i) - u_i||^2, so dL/dpi = 2 (pi - u) / B.
      actor.step((actor.forward(xb) - ub) * (2.0 / static_cast<double>(B)), opt);
    }
  }
  actor.sync_target();
  return (actor.forward(X) - U).colwise().squaredNorm().mean();
}

}  // namespace plcbc::rl
