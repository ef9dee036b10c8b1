#pragma once
#include <map>
#include <string>
#include <vector>

#include "rl/progress.h"

namespace plcbc::exp {

/// Mean and 95 % confidence half-width (Student t, n - 1 degrees of freedom) of finite values;
/// half-width NaN for n < 2, both NaN for n = 0.
struct MeanCi {
  double mean = 0.0, half_width = 0.0;
  int n = 0;
};
MeanCi mean_ci95(const std::vector<double>& xs);
double student_t95(int dof);  // two-sided 97.5 % quantile

/// All seeds of one series (e.g. "plcbc" or "mpc@0.4") in one study.
struct SeriesRuns {
  std::string series;
  std::vector<std::vector<rl::ProgressRow>> seeds;  // each seed's DIR/progress.csv
};

/// Per-episode mean and CI across seeds of `return` and `eval_return`, written as
/// series,episode,n,return_mean,return_ci95,eval_return_mean,eval_return_ci95 (atomic write).
void write_summary_csv(const std::vector<SeriesRuns>& series, const std::string& path);

/// Figures of one series for the report table.
struct SeriesStats {
  std::string series;
  int seeds = 0;
  MeanCi first_return;           // return of the first training episode
  MeanCi first_eval;             // deterministic evaluation before any training (episode 0)
  MeanCi last_eval;              // the last deterministic evaluation of the run
  MeanCi final_return;           // mean return over the last 10 % of episodes (at least 1)
  MeanCi episodes_to_threshold;  // over the seeds that reached it
  int seeds_reaching = 0;
  MeanCi violations;  // total constraint violations during training, per run
  MeanCi seconds;     // wall time per run
  MeanCi early_terminations;  // training episodes that ended before the time limit (crashes)
  MeanCi last_eval_violations;   // violations per episode of the last (noise-free) evaluation
  MeanCi violations_infeasible;  // of the violations: from outside the MPC's feasible set
  MeanCi interventions;       // safety filter: actions replaced during training, per run
  std::map<int, MeanCi> eval_at;  // deterministic evaluation before episode e, by e
};

/// Episodes to threshold: the first episode whose trailing mean return over `window`
/// episodes is >= threshold.
SeriesStats series_stats(const SeriesRuns& runs, double threshold, int window = 10);

}  // namespace plcbc::exp
