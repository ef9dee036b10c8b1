// The explicit law as the Python package holds it, and the helpers its methods share with
// the learning part (python/learn.cpp): the conversions of states and JSON, Ctrl-C checks.
#pragma once
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <limits>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "pwa/certify.h"
#include "pwa/kkt_certificate.h"
#include "pwa/locate.h"
#include "pwa/pwa_law.h"
#include "pwa/report_json.h"

namespace plcbc::py_pkg {

namespace py = pybind11;

// Python's json module turns a nlohmann::json into the dict the CLI prints with --json.
inline py::object to_python(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

// States of shape (k, n) as a row-major array (copied only when not already so).
inline py::array_t<double, py::array::c_style | py::array::forcecast> states_arg(const py::object& X,
                                                                          int n) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(X);
  if (!a) throw InputError("X: expected an array of numbers of shape (k, " + std::to_string(n) + ")");
  if (a.ndim() == 1 && a.shape(0) == n) a = a.reshape({py::ssize_t{1}, static_cast<py::ssize_t>(n)});
  if (a.ndim() != 2 || a.shape(1) != n)
    throw InputError("X: expected shape (k, " + std::to_string(n) + "), got " +
                     std::string(py::str(py::object(a.attr("shape")))));
  return a;
}

// Aborts a long call when Python has a pending signal (Ctrl-C): takes the GIL briefly.
inline void stop_at_signal() {
  const py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
}

class Law {
 public:
  explicit Law(PwaLaw law) : law_(std::move(law)) {}

  std::size_t size() const { return law_.regions.size(); }
  std::string status() const { return to_string(law_.info.status); }
  py::object info() const { return to_python(solve_info_json(law_.problem.name(), law_.info)); }
  const PwaLaw& law() const { return law_; }

  // (u of shape (k, m), region of shape (k,)); NaN and -1 outside (or, safe: the safe answer).
  // A C-contiguous float64 X is read in place; threads 0: every core.
  py::tuple evaluate(const py::object& X, bool safe, int threads) const {
    if (threads < 0)
      throw InputError("threads: expected >= 0 (0: every core), got " + std::to_string(threads));
    const int n = law_.nx(), m = law_.nu();
    const auto a = states_arg(X, n);
    const py::ssize_t k = a.shape(0);
    py::array_t<double> u({k, static_cast<py::ssize_t>(m)});
    py::array_t<long> region(k);
    const double* x = a.data();
    double* uo = u.mutable_data();
    long* ro = region.mutable_data();
    std::string error;
    {
      const py::gil_scoped_release release;
      const PointLocator& loc = locator();
      tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
      arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<py::ssize_t>(0, k, 256), [&](const auto& range) {
          Eigen::VectorXd xi(n);
          for (py::ssize_t i = range.begin(); i < range.end(); ++i) {
            for (int j = 0; j < n; ++j) xi(j) = x[i * n + j];
            int r = kOutside;
            Eigen::VectorXd ui;
            if (xi.hasNaN()) {
              r = kOutside;
            } else if (safe) {
              ui = safe_action(law_, loc, xi, Clip::OutsideOnly, &r);
            } else {
              r = loc.locate(xi);
              if (r != kOutside) ui = region_u0(law_, r, xi);
            }
            ro[i] = r;
            for (int j = 0; j < m; ++j)
              uo[i * m + j] = r == kOutside ? std::numeric_limits<double>::quiet_NaN() : ui(j);
          }
        });
      });
    }
    return py::make_tuple(u, region);
  }

  py::object verify(std::size_t samples, std::uint64_t seed, bool certify_kkt_too, int threads) const {
    if (samples < 1) throw InputError("samples: expected at least 1");
    CertifySettings s;
    s.samples = samples;
    s.seed = seed;
    s.threads = threads;
    KktCertificate kkt;
    Certificate c;
    {
      const py::gil_scoped_release release;
      if (certify_kkt_too) {
        KktCertifySettings ks;
        ks.threads = threads;
        kkt = certify_kkt(law_, ks);
      }
      c = certify(law_, s);
    }
    return to_python(certificate_json(law_.problem.name(), law_.regions.size(), seed, c,
                                      certify_kkt_too ? &kkt : nullptr));
  }

  py::list regions() const {
    py::list out;
    const int m = law_.nu();
    for (const CriticalRegion& cr : law_.regions) {
      py::dict d;
      d["H"] = Eigen::MatrixXd(cr.H);
      d["k"] = Eigen::VectorXd(cr.k);
      d["F"] = Eigen::MatrixXd(cr.F.topRows(m));
      d["g"] = Eigen::VectorXd(cr.g.head(m));
      d["active_set"] = cr.active_set;
      out.append(d);
    }
    return out;
  }

 private:
  const PointLocator& locator() const {
    std::call_once(*built_, [this] { locator_ = std::make_unique<PointLocator>(law_); });
    return *locator_;
  }

  PwaLaw law_;
  mutable std::unique_ptr<std::once_flag> built_ = std::make_unique<std::once_flag>();
  mutable std::unique_ptr<PointLocator> locator_;
};


/// plcbc.clone and plcbc.train (python/learn.cpp; with libtorch only).
void add_learning(py::module_& m);

}  // namespace plcbc::py_pkg
