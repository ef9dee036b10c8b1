#include "rl/progress.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "common/atomic_file.h"
#include "common/errors.h"

namespace plcbc::rl {
namespace {

std::string error_of(const std::string& text, const std::string& origin) {
  try {
    parse_progress_csv(text, origin);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ProgressCsv, RoundTripsEveryFieldExactly) {
  ProgressRow a;
  a.episode = 0;
  a.steps = 200;
  a.ret = -1234.5678901234567;
  a.eval_return = -0.1;
  a.violations = 3;
  a.seconds = 1.0 / 3.0;
  a.eval_violations = 0.25;
  a.updates = 137;
  a.violations_infeasible = 2;
  a.interventions = 5;
  a.outside = 7;
  ProgressRow b;  // no evaluation due: empty cells
  b.episode = 1;
  b.ret = 4.0;
  const auto back = parse_progress_csv(progress_csv({a, b}));
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].episode, 0);
  EXPECT_EQ(back[0].steps, 200);
  EXPECT_EQ(back[0].ret, a.ret);
  EXPECT_EQ(back[0].eval_return, a.eval_return);
  EXPECT_EQ(back[0].violations, 3);
  EXPECT_EQ(back[0].seconds, a.seconds);
  EXPECT_EQ(back[0].eval_violations, a.eval_violations);
  EXPECT_EQ(back[0].updates, 137);
  EXPECT_EQ(back[0].violations_infeasible, 2);
  EXPECT_EQ(back[0].interventions, 5);
  EXPECT_EQ(back[0].outside, 7);
  EXPECT_EQ(back[1].episode, 1);
  EXPECT_FALSE(back[1].eval_return.has_value());
  EXPECT_FALSE(back[1].eval_violations.has_value());
  EXPECT_EQ(progress_csv(back), progress_csv({a, b}));
}

TEST(ProgressCsv, MalformedFilesNameTheOriginAndLine) {
  const std::string good = progress_csv({ProgressRow{}});
  EXPECT_NE(error_of("episode,return\n1,-5\n", "p.csv").find("p.csv:1: unexpected header"),
            std::string::npos);
  const std::string short_row = good + "1,200\n";
  EXPECT_NE(error_of(short_row, "p.csv").find("p.csv:3: expected 11 cells, got 2"),
            std::string::npos)
      << error_of(short_row, "p.csv");
  const std::string bad_number = progress_header() + "\n0,200,abc,,0,1,,0,0,0,0\n";
  EXPECT_NE(error_of(bad_number, "p.csv").find("p.csv:2: bad number"), std::string::npos)
      << error_of(bad_number, "p.csv");
}

TEST(ProgressCsv, ReadsAFileAndRefusesAMissingOne) {
  const auto dir = std::filesystem::temp_directory_path() / "plcbc_progress_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "progress.csv").string();
  ProgressRow r;
  r.ret = -7.5;
  write_file_atomic(path, progress_csv({r, r}));
  const auto rows = read_progress_csv(path);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].ret, -7.5);
  EXPECT_THROW(read_progress_csv((dir / "missing.csv").string()), InputError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace plcbc::rl
