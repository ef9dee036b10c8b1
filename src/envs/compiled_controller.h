#pragma once
// A `plcbc deploy` header compiled by the system's C compiler into a shared object and loaded
// with dlopen: what `plcbc rollout --policy header:FILE` drives the env with.
#include <string>

namespace plcbc {

class CompiledController {
 public:
  /// Compiles `header` with `cc -std=c99 -O2 -Wall -Wextra -Werror -fPIC -shared` (and -lm) in
  /// a fresh temporary directory, through a wrapper that exports PREFIX_control and
  /// PREFIX_control_state, and loads it. InputError naming the header when it is not a deploy
  /// header (no `PREFIX_control(const double *obs, double *u)`) or does not compile (the
  /// compiler's first lines in the message).
  explicit CompiledController(const std::string& header);
  ~CompiledController();
  CompiledController(const CompiledController&) = delete;
  CompiledController& operator=(const CompiledController&) = delete;

  /// PREFIX_control and PREFIX_control_state of the header.
  int control(const double* obs, double* u) const { return control_(obs, u); }
  int control_state(const double* obs, const double* x, double* u) const {
    return control_state_(obs, x, u);
  }
  const std::string& prefix() const { return prefix_; }
  int obs_dim() const { return obs_dim_; }
  int x_dim() const { return x_dim_; }
  int u_dim() const { return u_dim_; }
  /// The run the header comes from applied a safety filter that the header does not contain.
  bool filter_missing() const { return filter_missing_; }
  /// The header applies the run's safety filter (PREFIX_filter, in explicit form).
  bool has_filter() const { return has_filter_; }

 private:
  std::string prefix_, dir_;
  void* handle_ = nullptr;
  int (*control_)(const double*, double*) = nullptr;
  int (*control_state_)(const double*, const double*, double*) = nullptr;
  int obs_dim_ = 0, x_dim_ = 0, u_dim_ = 0;
  bool filter_missing_ = false, has_filter_ = false;
};

}  // namespace plcbc
