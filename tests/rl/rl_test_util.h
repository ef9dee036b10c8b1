#pragma once
#include <filesystem>
#include <random>
#include <string>

#include "common/atomic_file.h"
#include "envs/env.h"
#include "rl/off_policy.h"
#include "rl/progress.h"

namespace plcbc::rl::testing {

/// A fresh directory under the system temp dir, removed at scope exit.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& tag) {
    std::random_device rd;
    path =
        std::filesystem::temp_directory_path() / ("plcbc_rl_" + tag + "_" + std::to_string(rd()));
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string str() const { return path.string(); }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

/// Writes a YAML override file into dir and returns its path.
inline std::string write_config(const TempDir& dir, const std::string& name,
                                const std::string& yaml) {
  const std::string p = dir.file(name);
  write_file_atomic(p, yaml);
  return p;
}

/// One exploring step of the learner on env from o, stored in the buffer of o's region (no
/// safety filter, no update): the collection half of the agents' loop. Returns the next
/// observation, or a fresh episode's first when the episode ended (reset to `next_seed`).
inline Observation explore_step(OffPolicy& a, Env& env, const Observation& o,
                                std::uint64_t next_seed = 0) {
  const Eigen::VectorXd u = explore(a, a.actor->act(o));
  const StepResult res = env.step(a.actor->to_env(env, u));
  const Observation o2 = a.actor->observe(env, res.observation);
  store(a, o, u, res.reward, o2, res.terminated);
  if (res.terminated || res.truncated) return a.actor->observe(env, env.reset(next_seed));
  return o2;
}

}  // namespace plcbc::rl::testing
