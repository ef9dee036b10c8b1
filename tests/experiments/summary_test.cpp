#include "experiments/summary.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "common/atomic_file.h"
#include "common/errors.h"

namespace plcbc::exp {
namespace {

ProgressTable table(const std::vector<double>& returns, double violations_per_episode = 0) {
  ProgressTable t;
  t.columns = {"episode", "steps", "return", "eval_return", "violations", "seconds"};
  for (std::size_t i = 0; i < returns.size(); ++i) {
    t.values["episode"].push_back(static_cast<double>(i + 1));
    t.values["steps"].push_back(200);
    t.values["return"].push_back(returns[i]);
    t.values["eval_return"].push_back(std::nan(""));
    t.values["violations"].push_back(violations_per_episode);
    t.values["seconds"].push_back(static_cast<double>(i + 1));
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

TEST(ProgressCsv, MalformedRowsNameFileAndLine) {
  const auto dir = std::filesystem::temp_directory_path() / "plcbc_progress_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "progress.csv").string();
  write_file_atomic(path, "episode,return\n1,-5\n2,abc\n");
  try {
    read_progress_csv(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("progress.csv:3"), std::string::npos) << e.what();
  }
  write_file_atomic(path, "episode,return\n1\n");
  EXPECT_THROW(read_progress_csv(path), InputError);
  EXPECT_THROW(read_progress_csv((dir / "missing.csv").string()), InputError);
}

}  // namespace
}  // namespace plcbc::exp
