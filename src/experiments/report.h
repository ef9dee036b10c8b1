#pragma once
#include <string>
#include <vector>

#include "experiments/study.h"
#include "experiments/summary.h"

namespace plcbc::exp {

/// One paper claim checked against the measured numbers.
struct ClaimCheck {
  std::string claim;     // the paper's words, paraphrased
  std::string verdict;   // "supported", "not supported", "not testable here"
  std::string evidence;  // the numbers behind the verdict
};

/// Everything the report says about one study.
struct StudyResult {
  StudySpec spec;
  double threshold = 0.0;
  std::string threshold_rule;
  std::vector<SeriesStats> stats;
  std::vector<ClaimCheck> claims;
  std::vector<std::string> baselines_beating_plcbc;  // plain statements
  std::vector<std::string> figures;                  // paths relative to DIR
  std::vector<std::string> missing_runs;             // runs without progress.csv
  /// Runs left out of the summary because they have not done the study's budget M (no DONE:
  /// interrupted or still running; or another count of episodes), as "NAME (k of M episodes)".
  std::vector<std::string> partial_runs;
};

/// Reads the study's runs from runs_dir (only those that are DONE with exactly the study's
/// episode count; the others are listed in partial_runs), writes DIR/<study>/summary.csv and the figures
/// (matplotlib via /usr/bin/python3 scripts/plot_study.py), and returns what the report needs.
StudyResult analyse_study(const StudySpec& spec, const std::string& out_dir,
                          const std::string& runs_dir, const std::string& source_dir);

/// The paper's claims for this study, judged from the series figures.
std::vector<ClaimCheck> judge_claims(const StudySpec& spec, const std::vector<SeriesStats>& st);

/// DIR/<study>/report_section.md for each study, then DIR/REPORT.md: the sections of every
/// study present in DIR, in the paper's order (atomic writes).
void write_report(const std::vector<StudyResult>& studies, const std::string& out_dir,
                  const std::string& command_line);

}  // namespace plcbc::exp
