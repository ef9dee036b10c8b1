#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace plcbc::rl {

/// One row of DIR/progress.csv: training episode `episode` (0-based) and, when it was due, the
/// deterministic evaluation of the policy BEFORE that episode's training (row 0: untrained).
struct ProgressRow {
  int64_t episode = 0;
  int64_t steps = 0;                      // env steps of the training episode
  double ret = 0.0;                       // its undiscounted return (with exploration)
  std::optional<double> eval_return;      // mean return of the evaluation episodes, if due
  int64_t violations = 0;                 // constraint violations during the training episode
  double seconds = 0.0;                   // wall-clock seconds of the run up to this row's end
  std::optional<double> eval_violations;  // mean violations per evaluation episode, if due
  int64_t updates = 0;                    // gradient updates so far
  int64_t violations_infeasible = 0;      // of the violations: from outside the MPC's feasible set
  int64_t interventions = 0;              // safety filter: actions replaced in the episode
  int64_t outside = 0;                    // safety filter: steps outside the MPC's feasible set
};

/// Header line (no newline): episode,steps,return,eval_return,violations,seconds,...
std::string progress_header();
/// The whole CSV (header + rows); doubles with 17 significant digits, empty when not due.
std::string progress_csv(const std::vector<ProgressRow>& rows);
/// Parses progress_csv() output (a run's DIR/progress.csv, or the copy kept in checkpoints);
/// an InputError names `origin` and the line of a bad header or row.
std::vector<ProgressRow> parse_progress_csv(const std::string& text,
                                            const std::string& origin = "progress");
/// parse_progress_csv of the file at `path` (InputError if it cannot be read).
std::vector<ProgressRow> read_progress_csv(const std::string& path);

/// Progress display: a bar redrawn in place on a terminal, one plain line per episode otherwise.
struct ProgressDisplay {
  bool enabled = true;
  bool terminal = false;
  int64_t total = 0;
};
ProgressDisplay make_display(bool enabled, int64_t total);
void show(const ProgressDisplay& d, const ProgressRow& row, std::optional<double> last_eval);
void finish(const ProgressDisplay& d);

}  // namespace plcbc::rl
