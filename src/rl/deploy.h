#pragma once
// What `plcbc deploy` takes out of a finished PLCBC run: the fine-tuned per-region affine laws as
// an ordinary law, the actor's clip box, its residual network h, and the C99 header that applies
// them as the trainer's evaluation policy does, with the safety filter in explicit form when the
// run applies one.
#include <optional>
#include <string>

#include "pwa/explicit_filter.h"
#include "pwa/pwa_law.h"
#include "pwa/retuned_law_report.h"
#include "rl/interval_bound.h"
#include "rl/finished_run.h"
#include "rl/nn.h"
#include "rl/off_policy.h"

namespace plcbc::rl {

struct DeployedPolicy {
  std::string env_name;
  std::string algo;  // plcbc, ddpg or td3
  /// ddpg, td3: the MLP actor on the observation, u = mid + half * tanh(actor(obs))
  /// (MlpActor::act); the header then has no law, residual or clip (tanh stays in the box).
  std::optional<nn::Mlp<float>> actor;
  Eigen::VectorXd mid, half;
  int x_dim = 0;  // the MPC state's size
  PwaLaw law;     // plcbc: the MPC law's regions, each with u0 = F_r x + g_r of the trained actor
  ActionBox box;  // the actor's clip, in the MPC's input coordinates
  std::optional<nn::Mlp<float>> residual;  // h, when the run has one
  ResidualBase residual_base = ResidualBase::Applied;
  CriticInput critic_input = CriticInput::MpcParameter;  // what h sees besides the base action
  int obs_dim = 0;
  bool safety_filter = false;  // the run's evaluation passes every action through the filter
  /// That filter in the header (rl/deploy_filter.h), filter_qp the run's own: in explicit form
  /// (solve_run_filter) when filter_laws is set too (the dense QP beyond their box), else as
  /// its dense QP; without filter_qp the header says the filter is not included.
  std::optional<ExplicitFilterLaws> filter_laws;
  std::optional<SafetyFilter> filter_qp;
};

/// The trained actor of `run` (plcbc: the region actor; ddpg, td3: the MLP actor). InputError
/// naming run.yaml for another algorithm, and for an env whose observation-to-MPC-state map the
/// header does not have (pendulum, quadcopter).
DeployedPolicy deployed_policy(const FinishedRun& run);

/// The run's own safety filter (the trainer's object, Agent::safety_filter) in explicit form,
/// solved by the mpQP engine under `settings` (its time limit): check both laws' info.status.
/// InputError for a run without a filter and as solve_explicit_filter.
ExplicitFilterLaws solve_run_filter(const FinishedRun& run, const MpqpSettings& settings);

/// The bound on h over the box its inputs take in the header (interval_bound): the state part over
/// the law's parameter box (critic_input mpc_parameter) or the env's observation box
/// (observation), the base action over the clip box (residual_base applied) or over the range of
/// the unclipped laws in `report` (affine); nullopt when that box is not finite (an unbounded
/// observation). std::logic_error for a policy without h.
std::optional<OutputInterval> residual_bound(const DeployedPolicy& p, const Env& env,
                              const RetunedLawReport& report);

/// The self-contained C99 header (see docs/rl.md, "Deploying a run"): tables of the law (the
/// C export's, prefix `prefix`_law), the clip box, h in float (or the MLP actor, `prefix`_actor), the safety filter when p holds it
/// (explicit: the laws' exports, prefixes `prefix`_faccept and `prefix`_fproj; dense QP: prefix
/// `prefix`_fqp), and
///   int PREFIX_filter(const double *x, double *u);
///   int PREFIX_control(const double *obs, double *u);
///   int PREFIX_control_state(const double *obs, const double *x, double *u);
/// InputError for a prefix that is not a C identifier.
std::string deploy_header(const DeployedPolicy& p, const std::string& prefix,
                          const std::string& origin);

}  // namespace plcbc::rl
