// The learning part of the Python package (libtorch): the exact PLCBC network of a law
// (plcbc.clone) and the trainer of `plcbc train` on any Python object with Gymnasium's API
// (plcbc.train), through PyEnv, the C++ Env that calls back into Python.
#include <pybind11/stl.h>
#include <torch/torch.h>

#include <cmath>
#include <filesystem>
#include <optional>

#include "clone/build_clone.h"
#include "clone/clone_io.h"
#include "common/tolerances.h"
#include "envs/action_check.h"
#include "law.h"
#include "pwa/law_identity.h"
#include "pwa/law_io.h"
#include "rl/progress.h"
#include "rl/train.h"

namespace plcbc::py_pkg {

namespace {

namespace fs = std::filesystem;

// --- plcbc.clone ---

class Clone {
 public:
  explicit Clone(PlcbcNetwork net) : net_(std::move(net)) {}

  // (u of shape (k, m), region of shape (k,)): the network's action and region; outside the
  // law's domain the safe answer (law.safe_evaluate's), as the network computes it.
  py::tuple forward(const py::object& X) {
    const int n = static_cast<int>(net_->n_inputs()), m = static_cast<int>(net_->n_outputs());
    const auto a = states_arg(X, n);
    const py::ssize_t k = a.shape(0);
    py::array_t<double> u({k, static_cast<py::ssize_t>(m)});
    py::array_t<long> region(k);
    {
      const py::gil_scoped_release release;
      const torch::NoGradGuard no_grad;
      const torch::Tensor x =
          torch::from_blob(const_cast<double*>(a.data()), {k, n}, torch::kDouble);
      if (torch::isnan(x).any().item<bool>())
        throw InputError("X: a state holds NaN (the network has no answer for it)");
      const CloneOutput out = net_->evaluate(x);
      const torch::Tensor act = out.action.to(torch::kDouble).contiguous();
      const torch::Tensor reg = out.region.to(torch::kLong).contiguous();
      std::copy_n(act.data_ptr<double>(), k * m, u.mutable_data());
      std::copy_n(reg.data_ptr<int64_t>(), k, region.mutable_data());
    }
    return py::make_tuple(u, region);
  }

  void save(const std::string& path) const { save_clone(net_, path); }
  const PlcbcNetwork& net() const { return net_; }

 private:
  PlcbcNetwork net_;
};

// --- plcbc.train: a Python env as a C++ Env ---

/// Thrown by PyEnv when a Python call raised: the Python exception itself waits in
/// PyEnvShared::error and is raised again by train() once the trainer has unwound.
struct PythonRaised : std::runtime_error {
  PythonRaised() : std::runtime_error("a Python callback raised an exception") {}
};

/// What every copy of a PyEnv shares: the Python objects (used with the GIL only), the boxes
/// and the problem read once, and the first exception a Python call raised.
struct PyEnvShared {
  py::object env, to_mpc_state;
  bool copy_per_clone = false;  // dppo: every clone() drives its own copy.deepcopy(env)
  std::string name;
  Eigen::VectorXd obs_low, obs_high, act_low, act_high;
  int max_steps = 0;
  MpcProblem problem;
  std::optional<py::error_already_set> error;

  ~PyEnvShared() {
    const py::gil_scoped_acquire gil;
    error.reset();
    env = py::object();
    to_mpc_state = py::object();
  }
};

// A 1-D float64 array of `size` finite numbers from a Python value (the value itself when it
// is one already); InputError naming `what` (and `detail`, when given).
py::array_t<double, py::array::c_style | py::array::forcecast> finite_array(
    const py::handle& value, Eigen::Index size, const char* what, const char* detail = "") {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a || a.size() != size)
    throw InputError(std::string(what) + detail + ": expected " + std::to_string(size) +
                     " numbers, got " + std::string(py::repr(value)));
  const double* d = a.data();
  for (Eigen::Index i = 0; i < size; ++i)
    if (std::isnan(d[i]))
      throw InputError(std::string(what) + detail + ": component " + std::to_string(i) +
                       " is NaN");
  return a;
}

// finite_array's numbers as a vector.
Eigen::VectorXd finite_vector(const py::handle& value, Eigen::Index size, const char* what,
                              const char* detail = "") {
  const auto a = finite_array(value, size, what, detail);
  return Eigen::Map<const Eigen::VectorXd>(a.data(), size);
}

/// The Env the trainer drives, calling the Python env's reset and step (with the GIL, per
/// call). Copies share the one Python object: the trainer resets it at the start of every
/// episode and evaluation, and uses one copy at a time; except for DPPO, whose workers run
/// their episodes in parallel threads: there every copy drives its own copy.deepcopy(env).
/// mpc_parameter = to_mpc_state(observation) (default: the observation), computed once per
/// step; the action is the MPC's input (identity maps); state() is the observation. A step's
/// violations are the env's info["violations"] when it reports them, else the problem's bounds
/// that the MPC state and the applied action leave.
class PyEnv : public Env {
 public:
  // Before the first reset the observation and the MPC state are zeros (their sizes are read).
  // Constructed with the GIL held.
  explicit PyEnv(std::shared_ptr<PyEnvShared> s)
      : s_(std::move(s)),
        obj_(hold(s_->env)),
        obs_(Eigen::VectorXd::Zero(s_->obs_low.size())),
        x_(Eigen::VectorXd::Zero(s_->problem.nx())) {}

  std::string name() const override { return s_->name; }

  Eigen::VectorXd reset(std::uint64_t seed) override {
    python([&] {
      const py::object r = obj_->attr("reset")(py::arg("seed") = seed);
      if (!py::isinstance<py::tuple>(r) || py::len(r) != 2)
        throw InputError("env.reset: expected a tuple (obs, info), got " +
                         std::string(py::repr(r)));
      observe(py::tuple(r)[0], "env.reset: observation");
    });
    violations_ = 0;
    return obs_;
  }

  StepResult step(const Eigen::VectorXd& action) override {
    const Eigen::VectorXd a = checked_clipped_action(s_->name, action, s_->act_low, s_->act_high);
    StepResult res;
    std::optional<int> reported;  // the env's own count, info["violations"]
    python([&] {
      const py::object r = obj_->attr("step")(py::array_t<double>(a.size(), a.data()));
      if (!py::isinstance<py::tuple>(r) || py::len(r) != 5)
        throw InputError("env.step: expected a tuple of 5 (obs, reward, terminated, truncated, "
                         "info), got " +
                         (py::isinstance<py::tuple>(r) ? std::to_string(py::len(r)) + " values"
                                                       : std::string(py::repr(r))));
      const py::tuple t(r);
      observe(t[0], "env.step: observation");
      res.reward = py::float_(t[1]);
      if (!std::isfinite(res.reward))
        throw InputError("env.step: reward is " + std::to_string(res.reward));
      res.terminated = py::bool_(t[2]);
      res.truncated = py::bool_(t[3]);
      reported.reset();
      if (py::isinstance<py::dict>(t[4]) && py::dict(t[4]).contains("violations")) {
        const py::object v = py::dict(t[4])["violations"];
        if (!py::isinstance<py::int_>(v) || v.cast<long long>() < 0)
          throw InputError("env.step: info['violations'] must be an integer >= 0, got " +
                           std::string(py::repr(v)));
        reported = v.cast<int>();
      }
    });
    res.observation = obs_;
    violations_ = reported ? *reported : count_violations(a);
    return res;
  }

  Eigen::VectorXd observation_low() const override { return s_->obs_low; }
  Eigen::VectorXd observation_high() const override { return s_->obs_high; }
  Eigen::VectorXd action_low() const override { return s_->act_low; }
  Eigen::VectorXd action_high() const override { return s_->act_high; }
  int max_steps() const override { return s_->max_steps; }
  Eigen::VectorXd state() const override { return obs_; }
  Eigen::VectorXd mpc_parameter() const override { return x_; }
  Eigen::VectorXd action_from_mpc(const Eigen::VectorXd& u0) const override { return u0; }
  Eigen::VectorXd action_to_mpc(const Eigen::VectorXd& a) const override { return a; }
  MpcProblem mpc_problem() const override { return s_->problem; }
  int last_step_violations() const override { return violations_; }
  std::unique_ptr<Env> clone() const override {
    auto copy = std::make_unique<PyEnv>(*this);
    if (s_->copy_per_clone)
      python([&] { copy->obj_ = hold(py::module_::import("copy").attr("deepcopy")(*obj_)); });
    return copy;
  }

 private:
  // A Python object that copies of the adapter share without the GIL (released with it).
  static std::shared_ptr<py::object> hold(py::object o) {
    return std::shared_ptr<py::object>(new py::object(std::move(o)), [](py::object* p) {
      const py::gil_scoped_acquire gil;
      delete p;
    });
  }

  // Runs f with the GIL; a Python exception (or a pending Ctrl-C) is kept for train() and
  // stops the trainer as PythonRaised.
  template <class F>
  void python(F&& f) const {
    const py::gil_scoped_acquire gil;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      f();
    } catch (py::error_already_set& e) {
      if (!s_->error) s_->error = e;
      throw PythonRaised();
    }
  }

  // The observation and its MPC state (GIL held). to_mpc_state gets the observation as a
  // float64 array (the env's own when it is one).
  void observe(const py::handle& value, const char* what) {
    const auto obs = finite_array(value, s_->obs_low.size(), what);
    obs_ = Eigen::Map<const Eigen::VectorXd>(obs.data(), obs.size());
    const int nx = s_->problem.nx();
    if (s_->to_mpc_state.is_none()) {
      x_ = finite_vector(obs, nx, what, " (the MPC state without to_mpc_state)");
    } else {
      x_ = finite_vector(s_->to_mpc_state(obs), nx, "to_mpc_state (the problem's state)");
    }
  }

  // One per bound of the problem the step left by more than tol::kViolation (the built-in
  // envs' rule): the state's after the step, the applied input's.
  int count_violations(const Eigen::VectorXd& u) const {
    const MpcProblem& p = s_->problem;
    int v = 0;
    for (Eigen::Index i = 0; i < x_.size(); ++i)
      v += x_(i) > p.x_max(i) + tol::kViolation || x_(i) < p.x_min(i) - tol::kViolation;
    for (Eigen::Index i = 0; i < u.size(); ++i)
      v += u(i) > p.u_max(i) + tol::kViolation || u(i) < p.u_min(i) - tol::kViolation;
    return v;
  }

  std::shared_ptr<PyEnvShared> s_;
  std::shared_ptr<py::object> obj_;  // the env this copy drives
  Eigen::VectorXd obs_, x_;
  int violations_ = 0;
};

// A space's bound (env.observation_space.low, ...), as a finite-or-infinite vector.
Eigen::VectorXd space_bound(const py::object& env, const char* space, const char* bound) {
  const std::string what = std::string("env.") + space + "." + bound;
  if (!py::hasattr(env, space)) throw InputError("env: has no " + std::string(space));
  const py::object b = env.attr(space).attr(bound);
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(b);
  if (!a || a.ndim() != 1 || a.size() == 0)
    throw InputError(what + ": expected a 1-D array, got " + std::string(py::repr(b)));
  Eigen::VectorXd v(a.size());
  for (Eigen::Index i = 0; i < v.size(); ++i) v(i) = a.data()[i];
  if (v.hasNaN()) throw InputError(what + ": holds NaN");
  return v;
}

int episode_limit(const py::object& env) {
  py::object limit = py::none();
  if (py::hasattr(env, "max_episode_steps")) limit = env.attr("max_episode_steps");
  if (limit.is_none() && py::hasattr(env, "spec") && !env.attr("spec").is_none() &&
      py::hasattr(env.attr("spec"), "max_episode_steps"))
    limit = env.attr("spec").attr("max_episode_steps");
  if (limit.is_none())
    throw InputError("env: no max_episode_steps (nor spec.max_episode_steps): the trainer needs "
                     "the longest episode");
  const int n = limit.cast<int>();
  if (n < 1) throw InputError("env.max_episode_steps: expected >= 1, got " + std::to_string(n));
  return n;
}

std::vector<std::string> config_files(const py::object& config) {
  if (config.is_none()) return {};
  if (py::isinstance<py::str>(config) || py::hasattr(config, "__fspath__"))
    return {py::str(config).cast<std::string>()};
  std::vector<std::string> files;
  for (const py::handle f : config) files.push_back(py::str(f).cast<std::string>());
  return files;
}

py::list rows_to_python(const std::vector<rl::ProgressRow>& rows) {
  py::list out;
  const auto opt = [](const std::optional<double>& v) {
    return v ? py::object(py::float_(*v)) : py::object(py::none());
  };
  for (const rl::ProgressRow& r : rows) {
    py::dict d;
    d["episode"] = r.episode;
    d["steps"] = r.steps;
    d["return"] = r.ret;
    d["eval_return"] = opt(r.eval_return);
    d["violations"] = r.violations;
    d["seconds"] = r.seconds;
    d["eval_violations"] = opt(r.eval_violations);
    d["updates"] = r.updates;
    d["interventions"] = r.interventions;
    d["outside"] = r.outside;
    d["violations_infeasible"] = r.violations_infeasible;
    out.append(d);
  }
  return out;
}

py::list train(const py::object& env, const std::string& algo, int64_t episodes,
               std::uint64_t seed, const std::string& out, const py::object& problem,
               const py::object& law, const py::object& to_mpc_state, const py::object& config,
               bool resume, bool progress) {
  rl::TrainOptions opts;
  opts.algo = rl::parse_algo(algo);
  if (episodes < 0) throw InputError("episodes: expected >= 0, got " + std::to_string(episodes));
  if (out.empty()) throw InputError("out: expected a run directory");
  opts.episodes = episodes;
  opts.seed = seed;
  opts.out_dir = out;
  opts.resume = resume;
  opts.show_progress = progress;
  opts.config_files = config_files(config);

  std::optional<PwaLaw> given_law;
  if (!law.is_none()) {
    if (!py::isinstance<Law>(law)) throw InputError("law: expected a plcbc.Law (plcbc.solve's)");
    given_law = law.cast<const Law&>().law();
  }
  auto s = std::make_shared<PyEnvShared>();
  if (!problem.is_none()) {
    if (!py::isinstance<MpcProblem>(problem)) throw InputError("problem: expected a plcbc.Problem");
    s->problem = problem.cast<MpcProblem>();
    if (given_law) {
      const std::string field = first_problem_difference(
          given_law->problem.require_mpc("law"), s->problem);
      if (!field.empty())
        throw InputError("law: field 'problem." + field + "' differs from problem's");
    }
  } else if (given_law) {
    s->problem = given_law->problem.require_mpc("law");
  } else {
    throw InputError("problem: the MPC problem of the env's linear model is needed (give "
                     "problem= or a solved law=)");
  }
  s->env = env;
  s->to_mpc_state = to_mpc_state;
  s->copy_per_clone = opts.algo == rl::Algo::Dppo;
  if (!to_mpc_state.is_none() && !PyCallable_Check(to_mpc_state.ptr()))
    throw InputError("to_mpc_state: expected a function of the observation");
  s->name = py::hasattr(env, "name") && py::isinstance<py::str>(env.attr("name"))
                ? env.attr("name").cast<std::string>()
                : py::type::of(env).attr("__name__").cast<std::string>();
  s->obs_low = space_bound(env, "observation_space", "low");
  s->obs_high = space_bound(env, "observation_space", "high");
  s->act_low = space_bound(env, "action_space", "low");
  s->act_high = space_bound(env, "action_space", "high");
  if (s->obs_high.size() != s->obs_low.size() || s->act_high.size() != s->act_low.size())
    throw InputError("env: a space's low and high differ in size");
  if (s->act_low.size() != s->problem.nu())
    throw InputError("problem: its input has " + std::to_string(s->problem.nu()) +
                     " components but env.action_space " + std::to_string(s->act_low.size()) +
                     " (the env's action is the MPC's input)");
  s->max_steps = episode_limit(env);

  // A given law is the run's DIR/law.json (as `plcbc train --law` records it).
  if (given_law && rl::needs_law(opts.algo)) {
    fs::create_directories(out);
    const std::string cached = (fs::path(out) / "law.json").string();
    if (fs::exists(cached)) {
      if (law_content_hex(load_law(cached)) != law_content_hex(*given_law))
        throw InputError("law: differs from the law of the run in " + cached);
    } else {
      save_law(*given_law, cached);
    }
  }

  const PyEnv adapter(s);
  rl::TrainResult result;
  bool raised = false;
  {
    const py::gil_scoped_release release;
    try {
      result = rl::run_training(adapter, opts);
    } catch (const PythonRaised&) {
      raised = true;
    }
  }
  if (raised) {
    py::error_already_set e = *s->error;
    s->error.reset();
    throw e;
  }
  return rows_to_python(result.rows);
}

}  // namespace

void add_learning(py::module_& m) {
  py::class_<Clone>(m, "Clone", "The exact PLCBC network of an explicit law (`plcbc clone`)")
      .def("forward", &Clone::forward, py::arg("X"),
           "(u, region) for states X (k, n): the law's inside its domain, the safe answer outside")
      .def("save", &Clone::save, py::arg("path"), "NET.pt, as `plcbc clone LAW -o NET.pt` writes")
      .def_static("load", [](const std::string& path) { return Clone(load_clone(path)); },
                  py::arg("path"))
      .def_property_readonly("regions", [](const Clone& c) { return c.net()->n_regions(); })
      .def_property_readonly("parameters",
                             [](const Clone& c) { return c.net()->parameter_count().total; });
  m.def("clone", [](const Law& law) { return Clone(build_clone(law.law())); }, py::arg("law"),
        "The exact PLCBC network of the law (no training)");
  m.def("progress_header", &rl::progress_header, "progress.csv's header line");
  m.def("read_progress", [](const std::string& path) { return rows_to_python(rl::read_progress_csv(path)); },
        py::arg("path"), "The rows of a progress.csv, as plcbc.train returns them");
  m.def("train", &train, py::arg("env"), py::arg("algo"), py::arg("episodes"), py::arg("seed"),
        py::arg("out"), py::arg("problem") = py::none(), py::arg("law") = py::none(),
        py::arg("to_mpc_state") = py::none(), py::arg("config") = py::none(),
        py::arg("resume") = false, py::arg("progress") = false,
        "The trainer of `plcbc train` on a Python env; returns the progress rows");
}

}  // namespace plcbc::py_pkg
