#pragma once
#include <torch/serialize/archive.h>
#include <torch/types.h>

#include <Eigen/Dense>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "rl/nn.h"

namespace plcbc::rl {

/// One stored transition (s_t, u_t, r_t, s_{t+1}) with the regions of x_t and x_{t+1}
/// (0 for plain DDPG, whose buffer has one region). `state` is what the critic sees (the
/// observation); `x` is the actor's own input when it differs (PLCBC: the MPC parameter), empty
/// for a buffer without an actor block (the actor then sees `state`).
struct Transition {
  Eigen::VectorXd state, action;
  double reward = 0.0;
  Eigen::VectorXd next_state;
  bool terminal = false;  // true termination (no bootstrap); time-limit truncation is not
  int64_t region = 0, next_region = 0;
  Eigen::VectorXd x, next_x;
};

/// A minibatch, one column per transition: the critic's inputs in float (the critics compute in
/// float), the actor's inputs and the stored actions in double (PLCBC's affine laws are double).
struct Batch {
  nn::Mat<float> state_action;    // [n + m, B]: s above u, the critic's input as stored
  nn::Mat<float> next_state;      // [n, B]
  nn::Vec<float> reward, not_done;  // [B]; not_done = 0 at a true termination
  nn::Mat<double> action;         // [m, B]
  nn::Mat<double> x, next_x;      // [n_x, B]: the actor's inputs; empty without an actor block
  std::vector<int64_t> region, next_region;
  Eigen::Index size() const { return state_action.cols(); }
};

/// One FIFO replay buffer per region (PLCBC-DDPG: a transition goes to the buffer of x_t's
/// region; DDPG: one region). All regions' rows share one storage pool that grows by doubling,
/// so a minibatch drawn uniformly from the union of the buffers is one index_select.
/// Row layout: [s (n) | u (m) | r | s' (n) | not_done | region | next_region | x (n_x) | x' (n_x)].
struct ReplayBuffer {
  int64_t n = 0, m = 0;                    // (critic) state and action sizes
  int64_t n_x = 0;                         // actor-input size; 0 = the actor sees the state
  int64_t capacity_per_region = 0;         // FIFO capacity of each region's buffer
  torch::Tensor pool;                      // float64 [pool capacity, row width]
  int64_t used = 0;                        // pool rows in use (each in exactly one region)
  std::vector<std::vector<int64_t>> rows;  // pool rows of each region, in insertion order ring
  std::vector<int64_t> next_overwrite;     // per region: ring position replaced when full

  int64_t width() const { return 2 * n + m + 4 + 2 * n_x; }
  int64_t size() const { return used; }
  int64_t region_size(int64_t r) const { return static_cast<int64_t>(rows[r].size()); }
};

ReplayBuffer make_replay_buffer(int64_t n, int64_t m, int64_t n_regions,
                                int64_t capacity_per_region, int64_t n_x = 0);
/// Stores t in the buffer of t.region; a full region buffer replaces its oldest transition.
void add(ReplayBuffer& buf, const Transition& t);
/// `count` rows uniformly (with replacement) from the union of all region buffers, into `out`
/// (its storage is reused from one call to the next).
void sample(const ReplayBuffer& buf, int64_t count, std::mt19937_64& rng, Batch& out);
/// The stored transitions of one region, in pool order (for tests and diagnostics).
Batch region_contents(const ReplayBuffer& buf, int64_t region);

void save_buffer(torch::serialize::OutputArchive& ar, const std::string& key,
                 const ReplayBuffer& buf);
void load_buffer(torch::serialize::InputArchive& ar, const std::string& key, ReplayBuffer& buf);

}  // namespace plcbc::rl
