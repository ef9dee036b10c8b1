#include "envs/traffic_env.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/errors.h"
#include "envs/action_check.h"

namespace plcbc {

TrafficParams sumo_traffic_params() {
  TrafficParams p;
  // The measured sweep of docs/envs.md ("Demand factor"): at 0.62 the MPC keeps the entry
  // queues bounded on seeds 0-9 while the equal split lets them grow.
  p.demand_factor = 0.62;
  return p;
}

TrafficEnv::TrafficEnv(TrafficParams params) : params_(params), net_(five_junction_network()) {
  if (!(params_.demand_noise >= 0.0) || !std::isfinite(params_.demand_noise)) {
    throw InputError("traffic: demand noise must be a finite number >= 0");
  }
  if (!(params_.demand_factor >= 0.0) || !std::isfinite(params_.demand_factor)) {
    throw InputError("traffic: demand factor must be a finite number >= 0");
  }
  net_.demand *= params_.demand_factor;
  if (!(params_.initial_spread >= 0.0 && params_.initial_spread <= 1.0)) {
    throw InputError("traffic: initial spread must be in [0, 1]");
  }
  for (int j = 0; j < net_.n_junctions(); ++j) {
    if (net_.stages_of_junction[static_cast<std::size_t>(j)] == 2) {
      free_stages_.push_back(net_.first_stage(j));
    }
  }
  x_ = net_.x0;
  waiting_ = Eigen::VectorXd::Zero(net_.n_links());
}

Eigen::VectorXd TrafficEnv::reset(std::uint64_t seed) {
  rng_.seed(seed);
  x_ = net_.x0;
  const double s = params_.initial_spread;
  for (int z = 0; z < net_.n_links(); ++z) {
    x_[z] = std::min(net_.x_max[z], net_.x0[z] * rng_.uniform(1 - s, 1 + s));
  }
  waiting_.setZero();
  counters_ = {};
  counters_.initial = x_.sum();
  steps_ = 0;
  last_violations_ = 0;
  return x_;
}

Eigen::VectorXd TrafficEnv::reset_to(const Eigen::VectorXd& state) {
  const int L = net_.n_links();
  if (state.size() != L) check_state(name(), state, 2 * L);
  check_state(name(), state, static_cast<int>(state.size()));
  for (int z = 0; z < L; ++z) {
    if (state[z] < 0 || state[z] > net_.x_max[z]) {
      throw InputError("traffic: initial vehicles in link " + std::to_string(z + 1) +
                       " must be in [0, " + std::to_string(net_.x_max[z]) + "]");
    }
  }
  x_ = state.head(L);
  waiting_ = state.size() == 2 * L ? Eigen::VectorXd(state.tail(L).cwiseMax(0.0))
                                   : Eigen::VectorXd::Zero(L);
  counters_ = {};
  counters_.initial = x_.sum();
  steps_ = 0;
  last_violations_ = 0;
  return x_;
}

Eigen::VectorXd TrafficEnv::stage_greens(const Eigen::VectorXd& action) const {
  const Eigen::VectorXd a = checked_clipped_action(name(), action, action_low(), action_high());
  Eigen::VectorXd g(net_.n_stages());
  std::size_t free_index = 0;
  for (int j = 0; j < net_.n_junctions(); ++j) {
    const int s = net_.first_stage(j);
    const double total = net_.cycle - net_.lost_time[j];
    if (net_.stages_of_junction[static_cast<std::size_t>(j)] == 1) {
      g[s] = total;
    } else {
      g[s] = a[static_cast<Eigen::Index>(free_index++)];
      g[s + 1] = total - g[s];
    }
  }
  return g;
}

void TrafficEnv::substep(const Eigen::VectorXd& greens, const Eigen::VectorXd& demand) {
  const int L = net_.n_links();
  const double T = net_.sim_step;
  // Queue-limited discharge at the cycle-averaged rate S_z g_s / C.
  Eigen::VectorXd out(L);
  for (int z = 0; z < L; ++z) {
    out[z] = std::min(net_.saturation[z] * greens[net_.stage_of_link[z]] / net_.cycle * T, x_[z]);
  }
  // Upstream gating: a jammed link accepts nothing. Per turn (default) only the vehicles bound
  // for it are held; with whole_link_gating the feeding link discharges nothing at all.
  std::vector<bool> jammed(static_cast<std::size_t>(L));
  for (int r = 0; r < L; ++r)
    jammed[static_cast<std::size_t>(r)] = x_[r] > net_.jam * net_.x_max[r];
  if (params_.whole_link_gating) {
    for (int c = 0; c < L; ++c) {
      for (int r = 0; r < L; ++r) {
        if (net_.split(r, c) > 0 && jammed[static_cast<std::size_t>(r)]) out[c] = 0;
      }
    }
  }
  Eigen::MatrixXd flow = net_.split * out.asDiagonal();  // flow(r, c): from link c into link r
  for (int r = 0; r < L; ++r) {
    if (jammed[static_cast<std::size_t>(r)]) flow.row(r).setZero();
  }
  // Capacity: flows into a link whose free space they would exceed are scaled down to fit.
  const Eigen::VectorXd keep = Eigen::VectorXd::Ones(L) - net_.exit;
  for (int r = 0; r < L; ++r) {
    const double into = keep[r] * flow.row(r).sum();
    const double space = std::max(0.0, net_.x_max[r] - x_[r]);
    if (into > space) flow.row(r) *= space / into;
  }
  // What leaves each link: its turning flows plus the share that leaves at the junction.
  const Eigen::VectorXd leave_share =
      Eigen::VectorXd::Ones(L) - net_.split.colwise().sum().transpose();
  const Eigen::VectorXd to_exit = leave_share.cwiseProduct(out);
  const Eigen::VectorXd discharged = flow.colwise().sum().transpose() + to_exit;
  const Eigen::VectorXd arriving = flow.rowwise().sum();
  counters_.exited_junction += to_exit.sum();
  counters_.exited_inside += net_.exit.dot(arriving);
  x_ += keep.cwiseProduct(arriving) - discharged;
  x_ = x_.cwiseMax(0.0);  // guards rounding only: discharged <= x and the inflow fits
  // Demand joins the entry queue, which drains into the link's free space.
  for (int z = 0; z < L; ++z) {
    const double arrivals = demand[z] * T;
    waiting_[z] += arrivals;
    const double enter = std::min(waiting_[z], std::max(0.0, net_.x_max[z] - x_[z]));
    x_[z] += enter;
    waiting_[z] -= enter;
    counters_.arrived += arrivals;
    counters_.entered += enter;
  }
}

Eigen::VectorXd TrafficEnv::cycle_demand(SeededRng& rng) const {
  Eigen::VectorXd demand = net_.demand;
  if (params_.demand_noise > 0) {
    for (int z = 0; z < net_.n_links(); ++z) {
      if (demand[z] > 0) demand[z] *= std::max(0.0, 1.0 + params_.demand_noise * rng.normal());
    }
  }
  return demand;
}

StepResult TrafficEnv::step(const Eigen::VectorXd& action) {
  const Eigen::VectorXd greens = stage_greens(action);
  const Eigen::VectorXd demand = cycle_demand(rng_);
  double vehicle_hours = 0;
  const int substeps = static_cast<int>(std::lround(net_.cycle / net_.sim_step));
  for (int i = 0; i < substeps; ++i) {
    substep(greens, demand);
    vehicle_hours += net_.sim_step * (x_.sum() + waiting_.sum()) / 3600.0;
  }
  ++steps_;
  counters_.max_waiting = std::max(counters_.max_waiting, waiting_.sum());
  last_violations_ = net_.links_above_jam(x_);
  StepResult r;
  r.observation = x_;
  r.reward = -vehicle_hours;
  r.terminated = false;
  r.truncated = steps_ >= params_.max_steps;
  return r;
}

Eigen::VectorXd TrafficEnv::observation_low() const {
  return Eigen::VectorXd::Zero(net_.n_links());
}
Eigen::VectorXd TrafficEnv::observation_high() const { return net_.x_max; }

Eigen::VectorXd TrafficEnv::action_low() const {
  Eigen::VectorXd lo(static_cast<Eigen::Index>(free_stages_.size()));
  for (std::size_t i = 0; i < free_stages_.size(); ++i) {
    lo[static_cast<Eigen::Index>(i)] = net_.min_green[net_.junction_of_stage(free_stages_[i])];
  }
  return lo;
}

Eigen::VectorXd TrafficEnv::action_high() const {
  Eigen::VectorXd hi(static_cast<Eigen::Index>(free_stages_.size()));
  for (std::size_t i = 0; i < free_stages_.size(); ++i) {
    const int j = net_.junction_of_stage(free_stages_[i]);
    hi[static_cast<Eigen::Index>(i)] = net_.cycle - net_.lost_time[j] - net_.min_green[j];
  }
  return hi;
}

Eigen::VectorXd TrafficEnv::state() const {
  Eigen::VectorXd s(2 * net_.n_links());
  s << x_, waiting_;
  return s;
}

Eigen::VectorXd TrafficEnv::action_from_mpc(const Eigen::VectorXd& u0) const {
  return u0 + 0.5 * (action_low() + action_high());
}

Eigen::VectorXd TrafficEnv::action_to_mpc(const Eigen::VectorXd& action) const {
  return action - 0.5 * (action_low() + action_high());
}

std::vector<std::string> TrafficEnv::state_names() const {
  std::vector<std::string> n;
  for (int z = 1; z <= net_.n_links(); ++z) n.push_back("x" + std::to_string(z));
  for (int z = 1; z <= net_.n_links(); ++z) n.push_back("wait" + std::to_string(z));
  return n;
}

std::vector<std::string> TrafficEnv::action_names() const { return {"g_A", "g_C", "g_D", "g_E"}; }

std::vector<std::string> TrafficEnv::info_names() const {
  std::vector<std::string> n;
  for (int z = 1; z <= net_.n_links(); ++z) n.push_back("occ" + std::to_string(z));
  n.push_back("waiting");
  return n;
}

Eigen::VectorXd TrafficEnv::info() const {
  Eigen::VectorXd v(net_.n_links() + 1);
  v << occupancy(), waiting_.sum();
  return v;
}

MpcProblem TrafficEnv::mpc_problem() const {
  // SFM per cycle: x+ = x + B g + C d. Eliminating the equality constraints: the second stage of
  // a two-stage junction is C - L_j - g1 and the single stage is C - L_j, so with
  // g1 = g_nom + u (g_nom the equal split), x+ = x + B_f u + c with
  // B_f = B(:, s1) - B(:, s2) and c = B g_nom(full) + C d.
  const Eigen::MatrixXd B = net_.sfm_B();
  const Eigen::VectorXd g_nom_free = 0.5 * (action_low() + action_high());
  const Eigen::VectorXd g_nom = stage_greens(g_nom_free);
  const int L = net_.n_links();
  const int m = static_cast<int>(free_stages_.size());
  const double inf = std::numeric_limits<double>::infinity();
  MpcProblem p;
  p.name = name() + "_n3";  // traffic_n3, traffic-sumo_n3
  p.A = Eigen::MatrixXd::Identity(L, L);
  p.B.resize(L, m);
  for (int i = 0; i < m; ++i) {
    const int s = free_stages_[static_cast<std::size_t>(i)];
    p.B.col(i) = B.col(s) - B.col(s + 1);
  }
  p.c = B * g_nom + net_.cycle * net_.demand;
  p.Q = net_.x_max.cwiseInverse().asDiagonal();
  p.R = 1e-4 * Eigen::MatrixXd::Identity(m, m);
  p.horizon = 3;
  p.terminal = TerminalKind::Matrix;
  p.P = p.Q;
  // Hard 0 <= x <= x_max makes the oversaturated linear model infeasible (reference README);
  // the simulator enforces capacity instead.
  p.x_min = Eigen::VectorXd::Constant(L, -inf);
  p.x_max = Eigen::VectorXd::Constant(L, inf);
  p.u_min = action_low() - g_nom_free;
  p.u_max = action_high() - g_nom_free;
  p.theta_min = Eigen::VectorXd::Zero(L);
  p.theta_max = net_.x_max;
  return p;
}

}  // namespace plcbc
