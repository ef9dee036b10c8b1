#include "experiments/summary.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "common/atomic_file.h"

namespace plcbc::exp {
namespace {

std::vector<rl::ProgressRow> table(const std::vector<double>& returns,
                                   int64_t violations_per_episode = 0) {
  std::vector<rl::ProgressRow> t;
  for (std::size_t i = 0; i < returns.size(); ++i) {
    rl::ProgressRow r;
    r.episode = static_cast<int64_t>(i + 1);
    r.steps = 200;
    r.ret = returns[i];
    r.violations = violations_per_episode;
    r.seconds = static_cast<double>(i + 1);
    t.push_back(r);
  }
  return t;
}

TEST(Summary, MeanCiMatchesScipy) {
  // scipy: mean 3.5, t.ppf(0.975, 3) * s / sqrt(4) = 4.20998
  const MeanCi m = mean_ci95({1, 2, 4, 7});
  EXPECT_EQ(m.n, 4);
  EXPECT_DOUBLE_EQ(m.mean, 3.5);
  EXPECT_NEAR(m.half_width, 4.20998, 1e-3);
  EXPECT_TRUE(std::isnan(mean_ci95({5}).half_width));
  EXPECT_EQ(mean_ci95({std::nan(""), 2.0}).n, 1);  // NaN cells are skipped
}

TEST(Summary, SeriesStatsFirstFinalThresholdViolations) {
  std::vector<double> rising(100), flat(100, -50.0);
  for (int i = 0; i < 100; ++i) rising[i] = -100.0 + i;  // reaches -20 at episode 81
  SeriesRuns runs{"x", {table(rising, 1), table(flat, 0)}};
  const SeriesStats st = series_stats(runs, -20.0);
  EXPECT_EQ(st.seeds, 2);
  EXPECT_DOUBLE_EQ(st.first_return.mean, (-100.0 - 50.0) / 2);
  // Last 10 % of the rising run: -10..-1, mean -5.5.
  EXPECT_DOUBLE_EQ(st.final_return.mean, (-5.5 + -50.0) / 2);
  // Trailing 10-episode mean of the rising run is -104.5 + i at 0-based i: >= -20 at episode 86.
  EXPECT_EQ(st.seeds_reaching, 1);
  EXPECT_DOUBLE_EQ(st.episodes_to_threshold.mean, 86.0);
  EXPECT_DOUBLE_EQ(st.violations.mean, 50.0);
  EXPECT_DOUBLE_EQ(st.seconds.mean, 100.0);
}

// The per-run counts come from progress.csv's columns: an episode shorter than the run's longest
// ended early; interventions and violations from outside the feasible set are summed; the
// evaluations are those of the rows where one was due.
TEST(Summary, SeriesStatsCountsEarlyEndsInterventionsAndEvaluations) {
  auto t = table({-3, -2, -1, 0});
  t[1].steps = 17;  // a crash
  t[0].eval_return = -10.0;
  t[0].eval_violations = 2.0;
  t[2].eval_return = -4.0;
  t[2].eval_violations = 1.0;
  for (auto& r : t) {
    r.interventions = 3;
    r.violations_infeasible = 1;
  }
  const SeriesStats st = series_stats(SeriesRuns{"x", {t}}, 0.0);
  EXPECT_DOUBLE_EQ(st.early_terminations.mean, 1.0);
  EXPECT_DOUBLE_EQ(st.interventions.mean, 12.0);
  EXPECT_DOUBLE_EQ(st.violations_infeasible.mean, 4.0);
  EXPECT_DOUBLE_EQ(st.first_eval.mean, -10.0);
  EXPECT_DOUBLE_EQ(st.last_eval.mean, -4.0);
  EXPECT_DOUBLE_EQ(st.last_eval_violations.mean, 1.0);
  ASSERT_EQ(st.eval_at.size(), 2u);  // rows 1 and 3 (episodes count from 1 here)
  EXPECT_DOUBLE_EQ(st.eval_at.at(3).mean, -4.0);
}

TEST(Summary, WritesPerEpisodeMeanAndCi) {
  const auto dir = std::filesystem::temp_directory_path() / "plcbc_summary_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "summary.csv").string();
  write_summary_csv({{"a", {table({1, 2}), table({3, 4})}}}, path);
  EXPECT_EQ(read_file(path),
            "series,episode,n,return_mean,return_ci95,eval_return_mean,eval_return_ci95\n"
            "a,1,2,2,12.706,,\n"  // s = sqrt(2), half-width t * s / sqrt(2) = t
            "a,2,2,3,12.706,,\n");
}

}  // namespace
}  // namespace plcbc::exp
