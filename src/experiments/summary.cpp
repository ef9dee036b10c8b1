#include "experiments/summary.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>

#include "common/atomic_file.h"

namespace plcbc::exp {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string num(double v) {
  if (!std::isfinite(v)) return "";
  std::ostringstream os;
  os << std::setprecision(10) << v;
  return os.str();
}

}  // namespace

double student_t95(int dof) {
  static const double t[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                             2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                             2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof < 1) return kNaN;
  return dof <= 30 ? t[dof - 1] : 1.960;
}

MeanCi mean_ci95(const std::vector<double>& xs) {
  MeanCi r;
  double sum = 0;
  for (double x : xs)
    if (std::isfinite(x)) {
      sum += x;
      ++r.n;
    }
  if (r.n == 0) return {kNaN, kNaN, 0};
  r.mean = sum / r.n;
  if (r.n < 2) {
    r.half_width = kNaN;
    return r;
  }
  double ss = 0;
  for (double x : xs)
    if (std::isfinite(x)) ss += (x - r.mean) * (x - r.mean);
  r.half_width = student_t95(r.n - 1) * std::sqrt(ss / (r.n - 1) / r.n);
  return r;
}

void write_summary_csv(const std::vector<SeriesRuns>& series, const std::string& path) {
  std::ostringstream os;
  os << "series,episode,n,return_mean,return_ci95,eval_return_mean,eval_return_ci95\n";
  for (const SeriesRuns& s : series) {
    std::size_t rows = 0;
    for (const auto& t : s.seeds) rows = std::max(rows, t.size());
    for (std::size_t i = 0; i < rows; ++i) {
      std::vector<double> ret, ev;
      double episode = kNaN;
      for (const auto& t : s.seeds) {
        if (i >= t.size()) continue;
        episode = static_cast<double>(t[i].episode);
        ret.push_back(t[i].ret);
        ev.push_back(t[i].eval_return.value_or(kNaN));
      }
      const MeanCi r = mean_ci95(ret), e = mean_ci95(ev);
      os << s.series << ',' << num(episode) << ',' << r.n << ',' << num(r.mean) << ','
         << num(r.half_width) << ',' << num(e.mean) << ',' << num(e.half_width) << '\n';
    }
  }
  write_file_atomic(path, os.str());
}

SeriesStats series_stats(const SeriesRuns& runs, double threshold, int window) {
  SeriesStats st;
  st.series = runs.series;
  st.seeds = static_cast<int>(runs.seeds.size());
  std::vector<double> first, final_, reach, viol, secs, eval0, eval_last, early, interv, infeas,
      eval_viol_last;
  std::map<int, std::vector<double>> evals_at;
  for (const auto& t : runs.seeds) {
    if (t.empty()) continue;
    std::vector<double> ret, evals;
    int64_t longest = 0;
    double v = 0, iv = 0, n_infeasible = 0;
    std::optional<double> last_eval_violations;
    for (const rl::ProgressRow& r : t) {
      ret.push_back(r.ret);
      if (r.eval_return) {
        evals.push_back(*r.eval_return);
        evals_at[static_cast<int>(r.episode)].push_back(*r.eval_return);
      }
      if (r.eval_violations) last_eval_violations = r.eval_violations;
      longest = std::max(longest, r.steps);
      v += static_cast<double>(r.violations);
      iv += static_cast<double>(r.interventions);
      n_infeasible += static_cast<double>(r.violations_infeasible);
    }
    // An episode shorter than the longest one ended early (a crash: a true termination).
    early.push_back(static_cast<double>(
        std::count_if(t.begin(), t.end(), [&](const rl::ProgressRow& r) { return r.steps < longest; })));
    interv.push_back(iv);
    infeas.push_back(n_infeasible);
    if (last_eval_violations) eval_viol_last.push_back(*last_eval_violations);
    first.push_back(ret.front());
    if (!evals.empty()) {
      eval0.push_back(evals.front());
      eval_last.push_back(evals.back());
    }
    const std::size_t tail = std::max<std::size_t>(1, ret.size() / 10);
    double s = 0;
    for (std::size_t i = ret.size() - tail; i < ret.size(); ++i) s += ret[i];
    final_.push_back(s / static_cast<double>(tail));
    double run = 0;
    for (std::size_t i = 0; i < ret.size(); ++i) {
      run += ret[i];
      if (i >= static_cast<std::size_t>(window)) run -= ret[i - window];
      const double w = static_cast<double>(std::min<std::size_t>(i + 1, window));
      if (i + 1 >= static_cast<std::size_t>(window) && run / w >= threshold) {
        reach.push_back(static_cast<double>(i + 1));
        break;
      }
    }
    viol.push_back(v);
    secs.push_back(t.back().seconds);
  }
  st.first_return = mean_ci95(first);
  st.first_eval = mean_ci95(eval0);
  st.last_eval = mean_ci95(eval_last);
  st.final_return = mean_ci95(final_);
  st.episodes_to_threshold = mean_ci95(reach);
  st.seeds_reaching = static_cast<int>(reach.size());
  st.violations = mean_ci95(viol);
  st.seconds = mean_ci95(secs);
  st.early_terminations = mean_ci95(early);
  st.interventions = mean_ci95(interv);
  st.violations_infeasible = mean_ci95(infeas);
  st.last_eval_violations = mean_ci95(eval_viol_last);
  for (const auto& [e, v] : evals_at) st.eval_at[e] = mean_ci95(v);
  return st;
}

}  // namespace plcbc::exp
