#pragma once
#include <Eigen/Dense>
#include <vector>

namespace plcbc {

/// The 5-junction, 11-link, 9-stage store-and-forward network of
/// reference/traffic-5-junctions/ (Pedroso, Batista, Papageorgiou, Kosmatopoulos 2021), the
/// tables copied verbatim. Stages are numbered junction by junction (A: 1-2, B: 3, C: 4-5,
/// D: 6-7, E: 8-9; 0-based in code).
struct TrafficNetwork {
  double cycle = 100.0;   // C, s (one control step)
  double sim_step = 5.0;  // T, s (simulation step inside a cycle)
  double jam = 0.85;      // upstream gating threshold, fraction of x_max
  // Junctions
  Eigen::VectorXd lost_time;            // L_j, s
  std::vector<int> stages_of_junction;  // number of stages of junction j
  Eigen::VectorXd min_green;            // g_min per stage of junction j, s
  // Links
  Eigen::VectorXd x_max;          // capacity, vehicles
  Eigen::VectorXd saturation;     // S_z, veh/s
  Eigen::VectorXd lanes;          // lanes of link z
  Eigen::VectorXd x0;             // initial vehicles
  Eigen::VectorXd demand;         // d_z, veh/s
  Eigen::VectorXi stage_of_link;  // the stage that gives link z right of way
  /// split(r, c): share of link c's outflow that turns into link r. This is the turning-rate
  /// table as stored (row r, column c): read this way each link's shares sum to <= 1 (the
  /// table's column sums: 0.3 .. 1.0), the rest leaving the network at the junction. Read the
  /// other way (row = from), links 5, 6, 8 would send 1.5, 1.2, 1.8 vehicles per vehicle.
  Eigen::MatrixXd split;
  /// exit(z): share of the vehicles turning into link z that leave the network inside it.
  Eigen::VectorXd exit;

  int n_junctions() const { return static_cast<int>(lost_time.size()); }
  int n_links() const { return static_cast<int>(x_max.size()); }
  int n_stages() const { return static_cast<int>(stage_of_link.maxCoeff()) + 1; }
  /// First stage index of junction j.
  int first_stage(int j) const;
  /// Junction of stage s.
  int junction_of_stage(int s) const;
  /// The SFM input matrix per cycle, B = (diag(1 - exit) split - I) diag(S) StageMatrix
  /// (L x stg): x(k+1) = x(k) + B g(k) + C d.
  Eigen::MatrixXd sfm_B() const;
  /// The safety count of the traffic envs: links holding more than jam * x_max vehicles.
  int links_above_jam(const Eigen::VectorXd& x) const;
};

const TrafficNetwork& five_junction_network();

}  // namespace plcbc
