#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "control/safety_filter.h"

namespace plcbc::rl {

/// The training algorithms of `plcbc train --algo`.
enum class Algo { Plcbc, Ddpg, Td3, SpDdpg, Dppo, Mpc };
Algo parse_algo(const std::string& name);  // InputError naming the accepted names
const char* to_string(Algo a);
std::vector<std::string> algo_names();
/// True for the algorithms that need the explicit law (plcbc, sp-ddpg, mpc).
bool needs_law(Algo algo);

/// pi_old of PLCBC's KL term.
enum class KlReference {
  Initial,   // the MPC clone, frozen
  Previous,  // the policy at the start of the current episode (Algorithm 1's previous iterate)
};
/// What PLCBC's critic (and its residual) see as the state.
enum class CriticInput {
  Observation,   // the env's observation, as DDPG's critic (e.g. the pendulum's cos, sin, thdot)
  MpcParameter,  // the actor's input, the MPC parameter (e.g. the angle wrapped into [-pi, pi))
};
/// How PLCBC's actor loss differentiates through the clip of its action into the box.
enum class ClipGradient {
  Zero,    // the clip's own derivative: none where the action is saturated, so a region whose
           // affine law saturates (most of the state space outside the MPC's domain) never
           // learns there from the critic
  Inward,  // where saturated, the gradient passes when its step would move the action back
           // into the box (off_policy.h, clip_backward); the forward value is the clip
};
/// What PLCBC's residual h corrects (off_policy.residual_base).
enum class ResidualBase {
  Affine,   // pi = clip(lin + h(s, lin)), lin = F_r x + g_r unclipped: the paper's remark as
            // written. Outside the MPC's domain lin is extrapolated far beyond the input box, so
            // h there sees huge inputs and lin + h stays saturated (no gradient reaches h)
  Applied,  // pi = clip(a + h(s, a)), a = clip(lin): h corrects the action the MPC applies,
            // within the box, so it can learn wherever the affine law saturates
};
const char* to_string(ClipGradient g);
const char* to_string(ResidualBase b);
const char* to_string(KlReference r);
const char* to_string(CriticInput c);

/// The off-policy core (TD3-style). DDPG = ddpg_defaults(): one critic, no policy delay, no
/// target smoothing; TD3 = td3_defaults(). PLCBC-DDPG uses the same core with the PLCBC actor
/// and the fields marked PLCBC.
struct OffPolicyConfig {
  int hidden = 64;             // width of both hidden layers of the MLP actor and of the critic
  int batch_size = 64;         // transitions per gradient update
  int buffer_size = 100000;    // capacity of a replay buffer (per region for PLCBC), FIFO
  double gamma = 0.99;         // discount
  double tau = 0.005;          // soft target update rate: target <- tau online + (1 - tau) target
  double actor_lr = 1e-3;      // Adam step size of the actor
  double critic_lr = 1e-3;     // Adam step size of the critic(s)
  double noise_std = 0.1;      // Gaussian exploration std, as a fraction of the half action range
  int random_steps = 1000;     // first steps act uniformly at random (0 for plcbc and sp-ddpg)
  int learning_starts = 1000;  // updates start once the buffer(s) hold this many transitions
  int updates_per_step = 1;    // gradient updates per environment step
  int n_critics = 1;           // 1 = DDPG, 2 = TD3's clipped double Q
  int policy_delay = 1;        // actor and target updates every this many critic updates
  double target_noise = 0.0;   // TD3 target-policy smoothing std (fraction of half range)
  double target_noise_clip = 0.0;  // its clip (fraction of half range)
  // --- PLCBC-DDPG only ---
  double kl_lambda = 10.0;  // weight of the KL(pi_old || pi) term of the actor loss
  double kl_sigma = 0.1;    // std of the Gaussian reading of the policies in the KL term, as a
                            // fraction of the half action range (independent of noise_std)
  KlReference kl_reference = KlReference::Initial;  // pi_old of the KL term
  CriticInput critic_input = CriticInput::Observation;  // the critic's state
  ClipGradient clip_gradient = ClipGradient::Zero;      // the actor loss through the clip
  int residual_hidden = 0;     // width of the residual network h's two hidden layers; 0 = off
  double residual_lr = 1e-3;   // Adam step size of h
  ResidualBase residual_base = ResidualBase::Affine;  // what h corrects (see the enum)
  int residual_start = 0;      // h stays zero (frozen) for the first this many actor updates,
                               // while the critic learns the MPC's values; 0 = from the first
};
OffPolicyConfig ddpg_defaults();
OffPolicyConfig td3_defaults();
OffPolicyConfig plcbc_defaults();  // ddpg_defaults() with no random steps, learning from 64

/// Supervised pre-training of SP+DDPG: regress the DDPG actor on MPC (observation, action) pairs.
struct SupervisedConfig {
  int rollout_episodes = 10;  // MPC rollouts (explicit law, noise-free) on seeds 2'000'000 + i
  int sampled_states = 2000;  // extra start states from env.reset(3'000'000 + i), labelled by MPC
  int epochs = 200;           // passes over the data set
  int batch_size = 256;       // minibatch of the regression
  double lr = 1e-3;           // Adam step size
};

/// DPPO (Heess et al. 2017): synchronous PPO with parallel worker threads.
struct PpoConfig {
  int workers = 4;             // threads; each collects one episode per iteration
  int hidden = 64;             // width of the two hidden layers of the policy and value MLPs
  double lr = 3e-4;            // Adam step size (policy and value)
  double gamma = 0.99;         // discount
  double gae_lambda = 0.95;    // GAE lambda
  double clip = 0.2;           // PPO ratio clip epsilon
  int epochs = 10;             // passes over an iteration's data
  int minibatch = 64;          // minibatch size
  double value_coef = 0.5;     // weight of the value loss
  double entropy_coef = 0.0;   // weight of the entropy bonus
  double max_grad_norm = 0.5;  // global gradient-norm clip (0 = off)
  double init_log_std = -0.5;  // initial log std of the Gaussian (state independent), in
                               // units of the half action range
};

/// Everything `plcbc train` resolves: loop settings plus the per-algorithm sections.
struct TrainConfig {
  Algo algo = Algo::Ddpg;
  int eval_every = 10;                // E: evaluate before episodes 0, E, 2E, ...
  int eval_episodes = 5;              // deterministic evaluation episodes per evaluation
  std::uint64_t eval_seed = 1000000;  // evaluation episode i uses env seed eval_seed + i
  int checkpoint_every = 10;          // K: checkpoint after every K-th episode (and at the end)
  bool safety_filter = false;         // act through the MPC safety filter (control/safety_filter.h)
  bool filter_box = false;            // the filter also keeps the predicted states in the law's
                                      // parameter box (FilterBounds::AndBox)
  FilterOutside filter_outside = FilterOutside::Pass;  // what the filter applies outside the
                                      // MPC's feasible set: pass | least_violation
  double violation_cost = 0.0;        // learners see r - this * (MPC constraint violations of the
                                      // step): a fixed Lagrangian weight (rl/learning_reward.h)
  OffPolicyConfig off_policy;
  SupervisedConfig supervised;
  PpoConfig ppo;
};

/// Defaults of an algorithm (off_policy = ddpg_defaults(), td3_defaults() or plcbc_defaults()).
TrainConfig default_config(Algo algo);
/// Applies a YAML override document: sections train, off_policy, supervised, ppo. An unknown
/// section or key, or a value of the wrong type, is an InputError naming origin and key.
void apply_yaml(TrainConfig& cfg, const std::string& yaml_text, const std::string& origin);
/// Checks ranges (positive sizes, 0 <= tau <= 1, ...); InputError naming the key.
void validate(const TrainConfig& cfg);
/// The resolved config as YAML (every key, so a run is reproducible from it).
std::string to_yaml(const TrainConfig& cfg);

}  // namespace plcbc::rl
