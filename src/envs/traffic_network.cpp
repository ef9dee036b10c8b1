#include "envs/traffic_network.h"

namespace plcbc {

int TrafficNetwork::first_stage(int j) const {
  int s = 0;
  for (int i = 0; i < j; ++i) s += stages_of_junction[static_cast<std::size_t>(i)];
  return s;
}

int TrafficNetwork::junction_of_stage(int s) const {
  for (int j = 0; j < n_junctions(); ++j) {
    if (s < first_stage(j) + stages_of_junction[static_cast<std::size_t>(j)]) return j;
  }
  return -1;
}

Eigen::MatrixXd TrafficNetwork::sfm_B() const {
  const int L = n_links();
  Eigen::MatrixXd stage_matrix = Eigen::MatrixXd::Zero(L, n_stages());
  for (int z = 0; z < L; ++z) stage_matrix(z, stage_of_link[z]) = 1.0;
  const Eigen::MatrixXd routing =
      (Eigen::VectorXd::Ones(L) - exit).asDiagonal() * split - Eigen::MatrixXd::Identity(L, L);
  return routing * saturation.asDiagonal() * stage_matrix;
}

int TrafficNetwork::links_above_jam(const Eigen::VectorXd& x) const {
  return static_cast<int>((x.array() > jam * x_max.array()).count());
}

namespace {
TrafficNetwork build() {
  TrafficNetwork n;
  // junctions_table.txt: lost time, stages, minimum green
  n.lost_time = Eigen::VectorXd::Constant(5, 20.0);
  n.stages_of_junction = {2, 1, 2, 2, 2};
  n.min_green = Eigen::VectorXd::Constant(5, 5.0);
  // links_table.txt: capacity, saturation flow (veh/h), lanes, x(0), demand (veh/h)
  const double links[11][5] = {
      {60, 3000, 2, 10, 1500}, {20, 3000, 3, 10, 0},  {60, 3000, 2, 10, 1500}, {20, 3000, 3, 10, 0},
      {40, 2100, 2, 10, 100},  {20, 3000, 3, 10, 0},  {40, 3000, 2, 10, 2000}, {20, 3000, 3, 10, 0},
      {60, 3300, 2, 10, 100},  {40, 600, 2, 10, 300}, {60, 3600, 2, 10, 200}};
  n.x_max.resize(11);
  n.saturation.resize(11);
  n.lanes.resize(11);
  n.x0.resize(11);
  n.demand.resize(11);
  for (int z = 0; z < 11; ++z) {
    n.x_max[z] = links[z][0];
    n.saturation[z] = links[z][1] / 3600.0;
    n.lanes[z] = links[z][2];
    n.x0[z] = links[z][3];
    n.demand[z] = links[z][4] / 3600.0;
  }
  // stage_matrix.txt, one stage per link
  n.stage_of_link.resize(11);
  n.stage_of_link << 0, 1, 2, 3, 4, 4, 5, 6, 7, 8, 7;
  // turning_rates_table.txt: 11 columns, then the exit column
  const double t[11][12] = {
      {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.05},    {0, 0, 0, 0, 0, 0, 0.3, 0.4, 0, 0, 0, 0},
      {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.04},    {0.6, 0.4, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
      {0, 0, 0, 0, 0, 0, 0, 0, 0, 0.6, 0.9, 0.1}, {0, 0, 0.7, 0.5, 0, 0, 0, 0, 0, 0, 0, 0},
      {0, 0, 0.3, 0, 0, 0, 0, 0, 0, 0, 0, 0.02},  {0, 0, 0, 0, 0.8, 1, 0, 0, 0, 0, 0, 0},
      {0, 0, 0, 0.5, 0, 0, 0, 0, 0, 0, 0, 0.05},  {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.03},
      {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.01}};
  n.split.resize(11, 11);
  n.exit.resize(11);
  for (int r = 0; r < 11; ++r) {
    for (int c = 0; c < 11; ++c) n.split(r, c) = t[r][c];
    n.exit[r] = t[r][11];
  }
  return n;
}
}  // namespace

const TrafficNetwork& five_junction_network() {
  static const TrafficNetwork n = build();
  return n;
}

}  // namespace plcbc
