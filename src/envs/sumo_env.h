#pragma once
// `traffic-sumo`: the 5-junction network simulated by SUMO (libsumo, in this process), with
// the interface of `traffic` and its store-and-forward MPC problem. Built only when CMake
// finds libsumo (PLCBC_WITH_SUMO); make_env says so otherwise.
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "envs/sumo_network.h"
#include "envs/traffic_env.h"

namespace plcbc {

/// SUMO's step, s.
inline constexpr double kSumoStepLength = 1.0;

/// The network of sumo_network.h in SUMO's mesoscopic model (--mesosim, with traffic lights and
/// right of way at the junctions: --meso-junction-control; each edge a queue per turn, so a
/// full link holds up only the vehicles bound for it, as in `traffic`), no teleporting (a
/// gridlock stays one, and every vehicle is always on an edge, in an entry queue or gone). The
/// microscopic model locked the short links of the loop 2 -> 4 -> 6 -> 8 -> 2 (50 m, 6 to 10
/// vehicles a lane) at every demand from 0.5 of the table's (docs/envs.md).
/// One control step = one cycle of C = 100 s (100 SUMO steps); per step the action's greens
/// become each junction's programme for the cycle (sumo_phases), shown second by second.
/// Each second every entry link z with demand receives a vehicle with probability d_z (the
/// env's seeded draw; InputError at construction when d_z > 1 veh/s); it waits in the entry
/// queue until SUMO can insert it on the link (at most one vehicle per lane handed to SUMO at a
/// time), on a route drawn by the route probabilities (sumo_routes). SUMO's --seed is the
/// episode's seed. reset(seed) also places x_z(0) = table value * U(1 - s, 1 + s) vehicles
/// (rounded) on each link, as `traffic` does.
/// Observation and MPC parameter: the vehicles on each link's edges (SUMO's count at the end of
/// the cycle). Reward: minus the vehicle-hours in the links and entry queues (each second).
/// Violations: links above jam * x_max. info: per-link occupancy x / x_max, then the entry
/// queues' total. The MPC problem is `traffic`'s (the store-and-forward model) at this env's
/// demand factor.
///
/// libsumo runs one simulation per process. An env holds it from reset until its episode is
/// truncated (or the env is destroyed); another env's reset waits for it on another thread
/// (DPPO's workers run their traffic-sumo episodes one at a time) and is an InputError on the
/// same thread, which would otherwise wait for itself. clone() copies the settings and the
/// network but not a running simulation: the copy must be reset before it steps.
class SumoTrafficEnv : public TrafficEnv {
 public:
  explicit SumoTrafficEnv(TrafficParams params = sumo_traffic_params());
  SumoTrafficEnv(const SumoTrafficEnv& other);
  SumoTrafficEnv& operator=(const SumoTrafficEnv&) = delete;
  ~SumoTrafficEnv() override;

  std::string name() const override { return "traffic-sumo"; }
  Eigen::VectorXd reset(std::uint64_t seed) override;
  Eigen::VectorXd reset_to(const Eigen::VectorXd& state) override;
  StepResult step(const Eigen::VectorXd& action) override;
  Eigen::VectorXd state() const override;
  Eigen::VectorXd mpc_parameter() const override { return x_; }
  int last_step_violations() const override { return last_violations_; }
  /// A copy with the settings and the generated network; it has no simulation (reset it).
  std::unique_ptr<Env> clone() const override { return std::make_unique<SumoTrafficEnv>(*this); }
  Eigen::VectorXd info() const override;
  const TrafficCounters& counters() const override { return counters_; }

  /// Vehicles on the junctions' exit edges (left the links, not yet out of SUMO).
  double on_exit_edges() const;
  const SumoFiles& files() const { return *files_; }

 private:
  void start(std::uint64_t seed);  // takes the simulation and loads the network
  void release();                  // ends the simulation and gives it back
  /// One SUMO second: arrivals, insertions, the step, departures and arrivals counted, x read;
  /// adds its vehicle-hours.
  void second(const Eigen::VectorXd& demand, double& vehicle_hours);
  /// Hands SUMO a vehicle on link z: initial (anywhere on the link) or from the entry queue.
  void add_vehicle(int z, bool initial);
  void place(const Eigen::VectorXd& vehicles);  // the initial vehicles, then one second

  std::shared_ptr<const SumoFiles> files_;  // removed with the last copy
  SumoLayout layout_;
  std::vector<std::vector<SumoRoute>> routes_;  // per link, the routes file's "L<z>_<k>"
  SeededRng rng_;
  Eigen::VectorXd x_, queued_, handed_;  // per link: vehicles; waiting; given to SUMO, not in
  std::unordered_map<std::string, int> entry_of_;     // vehicle -> entry link, until it departs
  std::unordered_map<std::string, bool> leaves_by_exit_;  // vehicle -> its route ends on an exit
  std::vector<std::string> signal_;  // per junction: the state SUMO shows
  TrafficCounters counters_;
  long next_vehicle_ = 0;
  std::uint64_t seed_ = 0;  // of the last reset (reset_to loads SUMO with it)
  int steps_ = 0, last_violations_ = 0;
  bool running_ = false;
};

}  // namespace plcbc
