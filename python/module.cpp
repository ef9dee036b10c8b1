// The compiled part of the Python package plcbc (pybind11): MPC problems from numpy, the
// explicit solver, the law (evaluate, verify, save, export) and the built-in environments; with
// libtorch also the exact network and the trainer (python/learn.cpp).
// Long calls release the GIL and stop at Ctrl-C; InputError becomes ValueError, same message.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <yaml-cpp/yaml.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "control/mpc_formulation.h"
#include "control/mpc_formulation_yaml.h"
#include "control/mpc_problem.h"
#include "control/mpqp_problem.h"
#include "control/problem_file.h"
#include "control/problem_yaml.h"
#include "envs/make_env.h"
#include "envs/problem_yaml_export.h"
#include "pwa/certify.h"
#include "pwa/export_c.h"
#include "pwa/kkt_certificate.h"
#include "pwa/law_io.h"
#include "pwa/locate.h"
#include "pwa/report_json.h"
#include "law.h"

namespace py = pybind11;
using namespace plcbc;
using namespace plcbc::py_pkg;

namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// A matrix argument: a list of lists, a 2-D array, or (diagonal) a 1-D array or a scalar.
Eigen::MatrixXd matrix_arg(const py::object& value, const std::string& name, bool diagonal) {
  const py::array_t<double, py::array::c_style | py::array::forcecast> a =
      py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a) throw InputError("field '" + name + "': expected numbers");
  if (a.ndim() == 2) {
    Eigen::MatrixXd m(a.shape(0), a.shape(1));
    for (py::ssize_t i = 0; i < a.shape(0); ++i)
      for (py::ssize_t j = 0; j < a.shape(1); ++j) m(i, j) = a.at(i, j);
    return m;
  }
  if (diagonal && a.ndim() <= 1) {
    const Eigen::Index n = a.ndim() == 0 ? 1 : a.shape(0);
    Eigen::VectorXd d(n);
    for (Eigen::Index i = 0; i < n; ++i) d(i) = a.data()[i];
    return d.asDiagonal();
  }
  throw InputError("field '" + name + "': expected a 2-D array" +
                   std::string(diagonal ? " (or a 1-D array: the diagonal)" : ""));
}

Eigen::VectorXd vector_arg(const py::object& value, const std::string& name) {
  const py::array_t<double, py::array::c_style | py::array::forcecast> a =
      py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a || a.ndim() > 1) throw InputError("field '" + name + "': expected a 1-D array of numbers");
  Eigen::VectorXd v(a.ndim() == 0 ? 1 : a.shape(0));
  for (Eigen::Index i = 0; i < v.size(); ++i) v(i) = a.data()[i];
  return v;
}

MpcProblem make_problem(const py::object& A, const py::object& B, const py::object& Q,
                        const py::object& R, int horizon, const py::object& x_min,
                        const py::object& x_max, const py::object& u_min,
                        const py::object& u_max, const py::object& terminal,
                        const py::object& parameter_box, const py::object& c,
                        const std::string& name) {
  MpcProblem p;
  p.name = name;
  p.A = matrix_arg(A, "A", false);
  p.B = matrix_arg(B, "B", false);
  p.Q = matrix_arg(Q, "Q", true);
  p.R = matrix_arg(R, "R", true);
  p.horizon = horizon;
  p.x_min = vector_arg(x_min, "x_min");
  p.x_max = vector_arg(x_max, "x_max");
  p.u_min = vector_arg(u_min, "u_min");
  p.u_max = vector_arg(u_max, "u_max");
  p.c = c.is_none() ? Eigen::VectorXd::Zero(p.A.rows()) : vector_arg(c, "c");
  if (py::isinstance<py::str>(terminal)) {
    const std::string t = terminal.cast<std::string>();
    if (t == "none") {
      p.terminal = TerminalKind::None;
    } else if (t == "lqr") {
      p.terminal = TerminalKind::Lqr;
    } else {
      throw InputError("field 'terminal': expected \"none\", \"lqr\" or a matrix, got '" + t + "'");
    }
  } else {
    p.terminal = TerminalKind::Matrix;
    p.P = matrix_arg(terminal, "terminal", true);
  }
  if (parameter_box.is_none()) {
    p.theta_min = p.x_min;
    p.theta_max = p.x_max;
  } else {
    const auto box = parameter_box.cast<std::pair<py::object, py::object>>();
    p.theta_min = vector_arg(box.first, "parameter_box.min");
    p.theta_max = vector_arg(box.second, "parameter_box.max");
  }
  complete_and_validate(p);
  return p;
}

// A general mpQP from numpy: f, F, B default to zero, output to every variable (as the file).
MpqpProblem make_mpqp(const py::object& H, const py::object& A, const py::object& b,
                      const py::object& theta_min, const py::object& theta_max,
                      const py::object& f, const py::object& F, const py::object& B,
                      const py::object& output, const std::string& name) {
  MpqpProblem p;
  p.name = name;
  p.H = matrix_arg(H, "H", true);
  p.A = matrix_arg(A, "A", false);
  p.b = vector_arg(b, "b");
  p.theta_min = vector_arg(theta_min, "theta_min");
  p.theta_max = vector_arg(theta_max, "theta_max");
  const Eigen::Index nz = p.H.rows(), nt = p.theta_min.size(), m = p.A.rows();
  p.f = f.is_none() ? Eigen::VectorXd::Zero(nz) : vector_arg(f, "f");
  p.F = F.is_none() ? Eigen::MatrixXd::Zero(nz, nt) : matrix_arg(F, "F", false);
  p.B = B.is_none() ? Eigen::MatrixXd::Zero(m, nt) : matrix_arg(B, "B", false);
  p.output = static_cast<int>(nz);
  if (!output.is_none()) {
    if (!py::isinstance<py::int_>(output) || py::isinstance<py::bool_>(output))
      throw InputError("field 'output': expected an integer in 1..nz, got " +
                       std::string(py::repr(output)));
    p.output = output.cast<int>();
  }
  validate(p);
  return p;
}

// A Python value (dicts, lists, arrays, numbers) as the YAML node the problem file would hold;
// numbers keep 17 significant digits, infinities are .inf / -.inf.
YAML::Node yaml_node(const py::handle& value, const std::string& field) {
  if (py::isinstance<py::dict>(value)) {
    YAML::Node node(YAML::NodeType::Map);
    for (const auto& kv : py::reinterpret_borrow<py::dict>(value)) {
      const std::string key = py::str(kv.first).cast<std::string>();
      node[key] = yaml_node(kv.second, field + "." + key);
    }
    return node;
  }
  py::object v = py::reinterpret_borrow<py::object>(value);
  if (py::isinstance<py::array>(v)) v = v.attr("tolist")();
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    YAML::Node node(YAML::NodeType::Sequence);
    for (const py::handle item : v) node.push_back(yaml_node(item, field));
    return node;
  }
  if (py::isinstance<py::bool_>(v) || !PyNumber_Check(v.ptr()) || py::isinstance<py::str>(v))
    throw InputError("field '" + field + "': expected a number, a list or a dict, got " +
                     std::string(py::repr(v)));
  const double d = py::float_(v);
  if (std::isinf(d)) return YAML::Node(d > 0 ? ".inf" : "-.inf");
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", d);
  return YAML::Node(std::string(text));
}

// The MPC problem with the formulation keys of its file (docs/mpqp.md), compiled into a general
// mpQP as load_problem_file does for a file holding them.
MpqpProblem formulate(const MpcProblem& p, const py::object& tracking, const py::object& rate,
                      const py::object& soft_states) {
  YAML::Node root(YAML::NodeType::Map);
  const std::pair<const char*, const py::object*> keys[] = {
      {"tracking", &tracking}, {"rate", &rate}, {"soft_states", &soft_states}};
  for (const auto& [key, value] : keys)
    if (!value->is_none()) {
      if (!py::isinstance<py::dict>(*value))
        throw InputError(std::string("field '") + key + "': expected a dict of its keys (docs/mpqp.md)");
      root[key] = yaml_node(*value, key);
    }
  if (root.size() == 0)
    throw InputError("Problem.formulate: give tracking, rate or soft_states (docs/mpqp.md)");
  const MpcFormulation form = parse_formulation(root, p, "Problem.formulate");
  return compile_mpc(p, form);
}

// The problem as Python sees it: a Problem (MPC) or an MpqpProblem (general mpQP).
py::object problem_of(const ParametricProblem& p) {
  if (const MpcProblem* mpc = p.mpc()) return py::cast(*mpc);
  return py::cast(*p.general());
}

Law solve(const ParametricProblem& problem, int threads, double time_limit) {
  if (!(time_limit > 0) || !std::isfinite(time_limit))
    throw InputError("time_limit: expected a finite number of seconds > 0");
  MpqpSettings s;
  s.threads = threads;
  s.time_limit_s = time_limit;
  s.on_level = [](std::size_t, double) { stop_at_signal(); };
  PwaLaw law;
  {
    const py::gil_scoped_release release;
    law = solve_law(problem, s);
  }
  return Law(std::move(law));
}

// The built-in environments, step by step (plcbc/__init__.py wraps them in Gymnasium's API).
class EnvHandle {
 public:
  EnvHandle(const std::string& name, double mass_error, double demand_noise) {
    EnvOptions o;
    o.mass_error = mass_error;
    o.demand_noise = demand_noise;
    env_ = make_env(name, o);
  }
  Eigen::VectorXd reset(std::uint64_t seed) { return env_->reset(seed); }
  py::tuple step(const Eigen::VectorXd& action) {
    const StepResult r = env_->step(action);
    py::dict info;
    info["violations"] = env_->last_step_violations();
    info["state"] = env_->state();
    info["mpc_parameter"] = env_->mpc_parameter();
    const std::vector<std::string> names = env_->info_names();
    const Eigen::VectorXd values = env_->info();
    for (std::size_t i = 0; i < names.size() && static_cast<Eigen::Index>(i) < values.size(); ++i)
      info[py::str(names[i])] = values(static_cast<Eigen::Index>(i));
    return py::make_tuple(r.observation, r.reward, r.terminated, r.truncated, info);
  }
  const Env& env() const { return *env_; }

 private:
  std::unique_ptr<Env> env_;
};

}  // namespace

PYBIND11_MODULE(_plcbc, m) {
  m.doc() = "plcbc: explicit MPC, its exact neural clone, and RL fine-tuning (compiled part)";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  py::class_<MpcProblem>(m, "Problem", "A linear MPC problem with box constraints (docs/envs.md)")
      .def(py::init(&make_problem), py::arg("A"), py::arg("B"), py::arg("Q"), py::arg("R"),
           py::arg("horizon"), py::arg("x_min"), py::arg("x_max"), py::arg("u_min"),
           py::arg("u_max"), py::arg("terminal") = "none", py::arg("parameter_box") = py::none(),
           py::arg("c") = py::none(), py::arg("name") = "problem")
      .def_static("from_yaml", &load_problem, py::arg("path"), "Read a problem file (validated)")
      .def("to_yaml",
           [](const MpcProblem& p, const std::string& path) {
             write_file_atomic(path, problem_to_yaml(p));
           },
           py::arg("path"))
      .def_readonly("name", &MpcProblem::name)
      .def_readonly("A", &MpcProblem::A)
      .def_readonly("B", &MpcProblem::B)
      .def_readonly("Q", &MpcProblem::Q)
      .def_readonly("R", &MpcProblem::R)
      .def_readonly("P", &MpcProblem::P)
      .def_readonly("horizon", &MpcProblem::horizon)
      .def_readonly("x_min", &MpcProblem::x_min)
      .def_readonly("x_max", &MpcProblem::x_max)
      .def_readonly("u_min", &MpcProblem::u_min)
      .def_readonly("u_max", &MpcProblem::u_max)
      .def_readonly("theta_min", &MpcProblem::theta_min)
      .def_readonly("theta_max", &MpcProblem::theta_max)
      .def_property_readonly("nx", &MpcProblem::nx)
      .def_property_readonly("nu", &MpcProblem::nu)
      .def_property_readonly("kind", [](const MpcProblem&) { return "mpc"; })
      .def("formulate", &formulate, py::kw_only(), py::arg("tracking") = py::none(),
           py::arg("rate") = py::none(), py::arg("soft_states") = py::none(),
           "The MPC with the problem file's formulation keys (dicts of their fields, "
           "docs/mpqp.md), compiled into a general mpQP (an MpqpProblem)");

  py::class_<MpqpProblem>(
      m, "MpqpProblem",
      "A general mpQP: min 1/2 z'Hz + (f + F th)'z s.t. A z <= b + B th, theta_min <= th <= "
      "theta_max; the law gives the first `output` entries of z*(th) (docs/mpqp.md)")
      .def(py::init(&make_mpqp), py::arg("H"), py::arg("A"), py::arg("b"), py::arg("theta_min"),
           py::arg("theta_max"), py::arg("f") = py::none(), py::arg("F") = py::none(),
           py::arg("B") = py::none(), py::arg("output") = py::none(),
           py::arg("name") = "problem")
      .def_static("from_yaml",
                  [](const std::string& path) {
                    ParametricProblem p = load_problem_file(path);
                    if (!p.general())
                      throw InputError(path + ": an MPC problem file (kind: mpc, no tracking, "
                                              "rate or soft_states): read it with "
                                              "plcbc.Problem.from_yaml or plcbc.load_problem");
                    return *p.general();
                  },
                  py::arg("path"),
                  "Read a general mpQP file, or an MPC file with formulation keys (compiled)")
      .def_readonly("name", &MpqpProblem::name)
      .def_readonly("H", &MpqpProblem::H)
      .def_readonly("f", &MpqpProblem::f)
      .def_readonly("F", &MpqpProblem::F)
      .def_readonly("A", &MpqpProblem::A)
      .def_readonly("b", &MpqpProblem::b)
      .def_readonly("B", &MpqpProblem::B)
      .def_readonly("theta_min", &MpqpProblem::theta_min)
      .def_readonly("theta_max", &MpqpProblem::theta_max)
      .def_readonly("output", &MpqpProblem::output)
      .def_property_readonly("n_vars", &MpqpProblem::n_vars)
      .def_property_readonly("n_parameters", &MpqpProblem::n_parameters)
      .def_property_readonly("n_constraints", &MpqpProblem::n_constraints)
      .def_property_readonly("kind", [](const MpqpProblem&) { return "mpqp"; });

  m.def("load_problem", [](const std::string& path) { return problem_of(load_problem_file(path)); },
        py::arg("path"),
        "Read a problem file of either kind: a Problem (kind: mpc) or an MpqpProblem (kind: "
        "mpqp, or an MPC file with tracking, rate or soft_states, compiled)");

  py::class_<Law>(m, "Law", "An explicit law: critical regions with an affine input each")
      .def("__len__", &Law::size)
      .def_property_readonly("status", &Law::status)
      .def_property_readonly("info", &Law::info)
      .def_property_readonly("problem", [](const Law& l) { return problem_of(l.law().problem); },
                             "The Problem or MpqpProblem the law solves")
      .def("evaluate",
           [](const Law& l, const py::object& X, int threads) { return l.evaluate(X, false, threads); },
           py::arg("X"), py::arg("threads") = 0,
           "(u, region) for states X (k, n); NaN and -1 outside every region")
      .def("safe_evaluate",
           [](const Law& l, const py::object& X, int threads) { return l.evaluate(X, true, threads); },
           py::arg("X"), py::arg("threads") = 0,
           "(u, region) with the safe answer outside the domain (docs/pwa.md)")
      .def("verify", &Law::verify, py::arg("samples") = 10000, py::arg("seed") = 1,
           py::arg("certify") = false, py::arg("threads") = 0,
           "The dict of `plcbc verify --json`")
      .def("save", [](const Law& l, const std::string& path) { save_law(l.law(), path); },
           py::arg("path"), "JSON, or binary when the name ends in .bin")
      .def_static("load", [](const std::string& path) { return Law(load_law(path)); },
                  py::arg("path"))
      .def("export_c",
           [](const Law& l, const std::string& path, const std::string& prefix) {
             CExportSettings s;
             s.prefix = prefix;
             s.locator = default_locator(l.law()) == Locator::Bst ? Locator::Bst : Locator::Sequential;
             write_file_atomic(path, export_c(l.law(), s));
           },
           py::arg("path"), py::arg("prefix") = "plcbc")
      .def("regions", &Law::regions, "Each region's H, k (H x <= k), F, g (u0 = F x + g)");

  const char* solve_doc = "Solve the problem explicitly (the GIL is released; Ctrl-C stops it)";
  m.def("solve",
        [](const MpcProblem& p, int threads, double time_limit) { return solve(p, threads, time_limit); },
        py::arg("problem"), py::arg("threads") = 0, py::arg("time_limit") = 600.0, solve_doc);
  m.def("solve",
        [](const MpqpProblem& p, int threads, double time_limit) { return solve(p, threads, time_limit); },
        py::arg("problem"), py::arg("threads") = 0, py::arg("time_limit") = 600.0, solve_doc);

  py::class_<EnvHandle>(m, "_Env")
      .def(py::init<const std::string&, double, double>())
      .def("reset", &EnvHandle::reset)
      .def("step", &EnvHandle::step)
      .def_property_readonly("name", [](const EnvHandle& e) { return e.env().name(); })
      .def_property_readonly("observation_low", [](const EnvHandle& e) { return e.env().observation_low(); })
      .def_property_readonly("observation_high", [](const EnvHandle& e) { return e.env().observation_high(); })
      .def_property_readonly("action_low", [](const EnvHandle& e) { return e.env().action_low(); })
      .def_property_readonly("action_high", [](const EnvHandle& e) { return e.env().action_high(); })
      .def_property_readonly("max_steps", [](const EnvHandle& e) { return e.env().max_steps(); })
      .def("mpc_problem", [](const EnvHandle& e) { return e.env().mpc_problem(); })
      .def("action_from_mpc", [](const EnvHandle& e, const Eigen::VectorXd& u) { return e.env().action_from_mpc(u); });
  m.def("env_names", &env_names);
  m.attr("source_dir") = PLCBC_SOURCE_DIR;
#if PLCBC_WITH_TORCH
  add_learning(m);
#endif
}
