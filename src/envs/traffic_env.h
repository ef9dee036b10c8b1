#pragma once
#include "envs/env.h"
#include "envs/seeded_rng.h"
#include "envs/traffic_network.h"

namespace plcbc {

/// Settings of the traffic simulation.
struct TrafficParams {
  /// Every entry's demand is the table's times this factor (docs/envs.md, "Demand factor").
  double demand_factor = 1.0;
  /// Relative std of the demand: each cycle, each entry link's demand is multiplied by
  /// max(0, 1 + demand_noise * N(0, 1)). 0 = deterministic demand (the default).
  double demand_noise = 0.0;
  /// reset(seed): x_z(0) = table value * U(1 - s, 1 + s).
  double initial_spread = 0.5;
  int max_steps = 200;  // control cycles (100 s each)
  /// Gating by turn (false, default): a link above jam * x_max accepts nothing, and only the
  /// vehicles bound for it wait (turning lanes). true: the literal whole-link rule, the feeding
  /// link discharges nothing; with links 3 and 7 feeding each other this deadlocks both for
  /// good once they jam (cycle 2 under MPC), so it is not the default.
  bool whole_link_gating = false;
};

/// The settings of traffic-sumo (SumoTrafficEnv): TrafficParams' with its own demand factor
/// and episode length (docs/envs.md).
TrafficParams sumo_traffic_params();

/// Cumulative vehicle counts since reset (for the conservation check and reports).
struct TrafficCounters {
  double arrived = 0;          // demand that arrived at the entries
  double entered = 0;          // vehicles that entered a link from outside
  double exited_junction = 0;  // left the network at a junction (share not turning anywhere)
  double exited_inside = 0;    // left inside a link (its exit rate)
  double initial = 0;          // on the links at reset
  double max_waiting = 0;      // the largest total of the entry queues at the end of a cycle
  double exited() const { return exited_junction + exited_inside; }
};

/// The 5-junction network (reference/traffic-5-junctions/) simulated in 5 s steps inside each
/// 100 s cycle with the SFM's matrices and the nonlinear effects the reference names:
/// - each link discharges at the cycle-averaged rate S_z g_s / C, at most what it holds;
/// - upstream gating: a link above jam * x_max accepts no vehicles (see whole_link_gating);
/// - capacity: flows into a link that would exceed its free space are scaled down to fit, so
///   0 <= x <= x_max always;
/// - demand that cannot enter (link full) waits at the entry, is counted in the time spent,
///   and enters later.
/// Action: the green of the first stage of each two-stage junction (A, C, D, E), in s, clipped
/// to [g_min, C - L_j - g_min] = [5, 75]; the second stage gets C - L_j - g1, the single-stage
/// junction B always C - L_B = 80 s. So per-junction sums and minimum greens always hold.
/// Observation and MPC parameter: the vehicles x in the 11 links. Reward: minus the total time
/// spent in the cycle, vehicle-hours (links and entry queues, sampled after each 5 s step).
/// state() = [x (11); entry queues (11)]. Never terminates; truncated after max_steps cycles.
class TrafficEnv : public Env {
 public:
  explicit TrafficEnv(TrafficParams params = {});

  std::string name() const override { return "traffic"; }
  Eigen::VectorXd reset(std::uint64_t seed) override;
  Eigen::VectorXd reset_to(const Eigen::VectorXd& state) override;
  StepResult step(const Eigen::VectorXd& action) override;

  Eigen::VectorXd observation_low() const override;
  Eigen::VectorXd observation_high() const override;
  Eigen::VectorXd action_low() const override;
  Eigen::VectorXd action_high() const override;
  int max_steps() const override { return params_.max_steps; }

  Eigen::VectorXd state() const override;
  Eigen::VectorXd mpc_parameter() const override { return x_; }
  /// The MPC's input is the deviation of each free green from the equal split (C - L_j) / 2.
  Eigen::VectorXd action_from_mpc(const Eigen::VectorXd& u0) const override;
  Eigen::VectorXd action_to_mpc(const Eigen::VectorXd& action) const override;
  MpcProblem mpc_problem() const override;
  int last_step_violations() const override { return last_violations_; }
  std::unique_ptr<Env> clone() const override { return std::make_unique<TrafficEnv>(*this); }

  std::vector<std::string> state_names() const override;
  std::vector<std::string> action_names() const override;
  std::vector<std::string> info_names() const override;
  /// Per-link occupancy x / x_max, then the vehicles waiting at the entries.
  Eigen::VectorXd info() const override;

  /// All 9 stage greens (s) for an action (after clipping).
  Eigen::VectorXd stage_greens(const Eigen::VectorXd& action) const;
  Eigen::VectorXd occupancy() const { return x_.cwiseQuotient(net_.x_max); }
  virtual const TrafficCounters& counters() const { return counters_; }
  /// The network with the demand times params.demand_factor (what the MPC's model uses).
  const TrafficNetwork& network() const { return net_; }
  const TrafficParams& params() const { return params_; }

 protected:
  /// This cycle's demand (veh/s): the network's, each entry times max(0, 1 + demand_noise *
  /// N(0, 1)) when params.demand_noise > 0.
  Eigen::VectorXd cycle_demand(SeededRng& rng) const;

 private:
  void substep(const Eigen::VectorXd& greens, const Eigen::VectorXd& demand);

  TrafficParams params_;
  TrafficNetwork net_;
  std::vector<int> free_stages_;  // first stage of each two-stage junction
  SeededRng rng_;
  Eigen::VectorXd x_, waiting_;
  TrafficCounters counters_;
  int steps_ = 0;
  int last_violations_ = 0;
};

}  // namespace plcbc
