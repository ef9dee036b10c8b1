// Every shipped configs/*.yaml (except the big ones) is solved with `plcbc solve` and certified
// with `plcbc verify --samples 2000`, through the binary: a config or solver change that
// leaves holes or overlaps in a shipped law fails here.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "cli_run.h"

namespace plcbc {
namespace {

namespace fs = std::filesystem;

// Too slow for CI (figures in docs/mpqp.md): 12-D quadcopter (tens of thousands of regions,
// minutes), the 4,817-region mass-spring N = 5 (over 10 s) and the 27,047-region N = 10 (23 s
// on one core). The 2,437-region mass_spring_2m_n4 stays in.
const std::set<std::string> kTooBig = {"quadcopter_n3", "mass_spring_2m_n5", "mass_spring_2m_n10"};

using test::CliRun;
using test::run_cli;

// The last line of `out` that is a JSON object.
nlohmann::json last_json(const std::string& out) {
  std::size_t end = out.size();
  while (end > 0) {
    const std::size_t start = out.rfind('\n', end - 1);
    const std::size_t from = start == std::string::npos ? 0 : start + 1;
    const std::string line = out.substr(from, end - from);
    if (!line.empty() && line.front() == '{') return nlohmann::json::parse(line);
    if (start == std::string::npos) break;
    end = start;
  }
  return nlohmann::json();
}

std::vector<fs::path> shipped_configs() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(fs::path(PLCBC_SOURCE_DIR) / "configs")) {
    if (e.is_regular_file() && e.path().extension() == ".yaml" &&
        !kTooBig.count(e.path().stem().string())) {
      out.push_back(e.path());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(ShippedLaws, EverySmallConfigSolvesAndVerifies) {
  const std::vector<fs::path> configs = shipped_configs();
  ASSERT_GE(configs.size(), 4u) << "expected the shipped configs in " << PLCBC_SOURCE_DIR;
  const fs::path dir =
      fs::temp_directory_path() / ("plcbc_shipped_laws_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const fs::path& config : configs) {
    SCOPED_TRACE(config.string());
    const std::string law = (dir / (config.stem().string() + ".json")).string();
    const CliRun solve = run_cli("solve " + config.string() + " -o " + law + " --threads 1 --json");
    ASSERT_EQ(solve.status, 0) << solve.out;
    const nlohmann::json s = last_json(solve.out);
    ASSERT_TRUE(s.is_object()) << solve.out;
    EXPECT_EQ(s.value("status", ""), "solved");
    EXPECT_GT(s.value("regions", 0), 0);

    const CliRun verify = run_cli("verify " + law + " --samples 2000 --threads 1 --json");
    EXPECT_EQ(verify.status, 0) << verify.out;
    const nlohmann::json v = last_json(verify.out);
    ASSERT_TRUE(v.is_object()) << verify.out;
    EXPECT_EQ(v.value("holes", -1), 0);
    EXPECT_EQ(v.value("overlaps", -1), 0);
    EXPECT_TRUE(v.value("passed", false));
    EXPECT_EQ(v.value("regions", -1), s.value("regions", -2));
    std::printf("%s: %d regions, %d holes, %d overlaps, max error %.2e\n", config.stem().c_str(),
                s.value("regions", 0), v.value("holes", -1), v.value("overlaps", -1),
                v.value("max_error", -1.0));
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace plcbc
