#pragma once
// What `plcbc deploy` takes out of a finished PLCBC run: the fine-tuned per-region affine laws as
// an ordinary law, the actor's clip box, its residual network h, and the C99 header that applies
// them as the trainer's evaluation policy does (before the safety filter).
#include <optional>
#include <string>

#include "pwa/pwa_law.h"
#include "rl/finished_run.h"
#include "rl/nn.h"
#include "rl/off_policy.h"

namespace plcbc::rl {

struct DeployedPolicy {
  std::string env_name;
  PwaLaw law;     // the MPC law's regions, each with u0 = F_r x + g_r of the trained actor
  ActionBox box;  // the actor's clip, in the MPC's input coordinates
  std::optional<nn::Mlp<float>> residual;  // h, when the run has one
  ResidualBase residual_base = ResidualBase::Applied;
  CriticInput critic_input = CriticInput::MpcParameter;  // what h sees besides the base action
  int obs_dim = 0;
  bool safety_filter = false;  // the run's evaluation passes every action through the filter
};

/// The trained PLCBC actor of `run`. InputError naming run.yaml for another algorithm, and for
/// an env whose observation-to-MPC-state map the header does not have (pendulum, quadcopter).
DeployedPolicy deployed_policy(const FinishedRun& run);

/// The self-contained C99 header (see docs/rl.md, "Deploying a run"): tables of the law (the
/// C export's, prefix `prefix`_law), the clip box, h in float, and
///   int PREFIX_control(const double *obs, double *u);
///   int PREFIX_control_state(const double *obs, const double *x, double *u);
/// InputError for a prefix that is not a C identifier.
std::string deploy_header(const DeployedPolicy& p, const std::string& prefix,
                          const std::string& origin);

}  // namespace plcbc::rl
