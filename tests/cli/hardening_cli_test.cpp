// Adversarial use of the explicit-MPC commands through the binary: usage errors exit
// 2 naming the option, output paths never replace a device, a FIFO or an input, absurd sizes
// are bounded, --time-limit covers the set-up.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cli_run.h"
#include "law_dir_test.h"
#include "pwa/law_io.h"
#include "pwa/synthetic_laws.h"

namespace plcbc {
namespace {

namespace fs = std::filesystem;
using test::CliRun;
using test::run_cli;

const std::string& kProblem = test::kDoubleIntegrator;
using test::slurp;

class HardeningCli : public test::LawDirTest {
 protected:
  HardeningCli() : LawDirTest("hardening_cli") {}
  /// The double integrator with another horizon.
  std::string problem_with_horizon(int n) const {
    std::string text = slurp(kProblem);
    text.replace(text.find("horizon: 5"), 10, "horizon: " + std::to_string(n));
    return file("di_n" + std::to_string(n) + ".yaml", text);
  }
  static void expect_failure(const CliRun& r, int status, const std::string& fragment) {
    EXPECT_EQ(r.status, status) << r.out;
    EXPECT_NE(r.out.find(fragment), std::string::npos) << r.out;
  }
};

TEST_F(HardeningCli, EveryParseErrorExitsTwo) {
  // CLI11's own codes were 105 (conversion), 106 (validation), 109 (extras) and others.
  expect_failure(run_cli("solve " + kProblem + " -o " + path("x.json") + " --no-such-flag"), 2,
                 "--no-such-flag");
  expect_failure(run_cli("solve " + kProblem + " -o " + path("x.json") + " --threads two"), 2,
                 "--threads");
  expect_failure(run_cli("solve " + kProblem + " -o " + path("x.json") + " --algorithm daqp"), 2,
                 "--algorithm");
  expect_failure(run_cli("verify " + law_ + " --samples 0"), 2, "--samples");
  expect_failure(run_cli("verify " + law_ + " --samples -1"), 2, "--samples");
  expect_failure(run_cli("verify " + law_ + " --samples 1e20"), 2, "--samples");
  expect_failure(run_cli("verify " + law_ + " --samples 10000001"), 2,
                 "not in range 1 to 10000000");
  expect_failure(run_cli("verify " + law_ + " extra_argument"), 2, "extra_argument");
  expect_failure(run_cli("eval"), 2, "law");
  expect_failure(run_cli("nonsense"), 2, "subcommand");
  expect_failure(run_cli(""), 2, "subcommand");
  expect_failure(run_cli("solve " + kProblem + " -o " + path("x.json") + " --time-limit nan"), 2,
                 "--time-limit");
  expect_failure(run_cli("solve " + kProblem + " -o " + path("x.json") + " --time-limit -1"), 2,
                 "--time-limit");
  EXPECT_EQ(run_cli("solve --help").status, 0);
  EXPECT_FALSE(fs::exists(path("x.json")));
}

TEST_F(HardeningCli, EveryNumericOptionRefusesANegativeNumber) {
  // No count, seed, size, time or rate of any command is negative: -1 is exit 2 naming it
  // (never read as "default", never wrapped to a huge unsigned number).
  const std::string out = " --out " + path("never");
  std::vector<std::pair<std::string, std::string>> cases = {
      {"solve " + kProblem + " -o " + path("x.json") + " --threads -1", "--threads"},
      {"solve " + kProblem + " -o " + path("x.json") + " --time-limit -1", "--time-limit"},
      {"solve " + kProblem + " -o " + path("x.json") + " --region-limit -1", "--region-limit"},
      {"verify " + law_ + " --samples -1", "--samples"},
      {"verify " + law_ + " --seed -1", "--seed"},
      {"verify " + law_ + " --threads -1", "--threads"},
      {"eval " + law_ + " --x 0,0 --threads -1", "--threads"},
      {"rollout --env pendulum --policy zero --seed -1", "--seed"},
      {"rollout --env pendulum --policy zero --steps -1", "--steps"},
      {"rollout --env pendulum --policy zero --steps 0", "--steps"},
      {"rollout --env quadcopter --policy zero --mass-error -1", "mass error"},
      {"rollout --env traffic --policy zero --demand-noise -1", "demand noise"},
  };
#ifdef PLCBC_WITH_TORCH
  for (const auto& c : std::vector<std::pair<std::string, std::string>>{
           {"train --env pendulum --algo mpc --seed 0 --episodes -1" + out, "--episodes"},
           {"train --env pendulum --algo mpc --episodes 1 --seed -1" + out, "--seed"},
           {"train --env quadcopter --algo mpc --episodes 1 --seed 0 --mass-error -1" + out,
            "mass error"},
           {"reproduce pendulum --seeds -1" + out, "--seeds"},
           {"reproduce pendulum --episodes -1" + out, "--episodes"},
           {"reproduce pendulum --jobs -1" + out, "--jobs"},
           {"bench rl --episodes -1", "--episodes"},
           {"bench rl --matched-seeds -1", "--matched-seeds"},
           {"bench rl --law-time-limit -1", "--law-time-limit"},
           {"verify-clone net.pt " + law_ + " --samples -1", "--samples"},
           {"verify-clone net.pt " + law_ + " --tolerance -1", "--tolerance"}})
    cases.push_back(c);
#endif
  for (const auto& [command, option] : cases) {
    SCOPED_TRACE(command);
    expect_failure(run_cli(command), 2, option);
  }
  EXPECT_FALSE(fs::exists(path("never")));
}

TEST_F(HardeningCli, ADeviceOrAFifoIsNeverReplaced) {
  expect_failure(run_cli("solve " + kProblem + " -o /dev/null"), 2, "character device");
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  const std::string fifo = path("pipe");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  expect_failure(run_cli("solve " + kProblem + " -o " + fifo), 2, "FIFO");
  expect_failure(run_cli("export " + law_ + " -o " + fifo), 2, "FIFO");
  EXPECT_TRUE(fs::is_fifo(fifo));
  expect_failure(run_cli("export " + law_ + " -o " + dir_.string()), 2, "directory");
}

TEST_F(HardeningCli, AnOutputEqualToAnInputIsRefused) {
  const std::string problem = file("p.yaml", slurp(kProblem));
  expect_failure(run_cli("solve " + problem + " -o " + problem), 2, "the problem file");
  EXPECT_EQ(slurp(problem), slurp(kProblem));
  const std::string before = slurp(law_);
  expect_failure(run_cli("export " + law_ + " -o " + law_), 2, "the law file");
  fs::create_symlink(law_, path("alias.h"));
  expect_failure(run_cli("export " + law_ + " -o " + path("alias.h")), 2, "the law file");
  EXPECT_EQ(slurp(law_), before);
}

TEST_F(HardeningCli, ASymlinkedOutputIsWrittenThroughTheLink) {
  fs::create_directories(dir_ / "real");
  fs::create_symlink(path("real/law.json"), path("link.json"));
  const CliRun r = run_cli("solve " + kProblem + " -o " + path("link.json"));
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(fs::is_symlink(path("link.json")));
  EXPECT_EQ(load_law(path("real/law.json")).regions.size(), 21u);  // README: N = 5 has 21
}

TEST_F(HardeningCli, AnAbsurdHorizonIsAnInputErrorNamingTheField) {
  const CliRun r = run_cli("solve " + problem_with_horizon(10000) + " -o " + path("x.json"));
  expect_failure(r, 2, "field 'horizon'");
  EXPECT_NE(r.out.find("di_n10000.yaml"), std::string::npos) << r.out;
}

double seconds_of(const std::string& args, CliRun* out = nullptr) {
  const auto t0 = std::chrono::steady_clock::now();
  const CliRun r = run_cli(args);
  if (out) *out = r;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

TEST_F(HardeningCli, TheTimeLimitCoversTheSetUp) {
  // N = 1000 spends tens of seconds before its first region exists, where the solver does not
  // look at the clock; the command must stop at the limit, exit 3 and write nothing. The
  // process start (loading libtorch) is timed apart: on a loaded machine it alone takes seconds.
  const std::string problem = problem_with_horizon(1000);
  const double start_up = seconds_of("--help");
  CliRun r{};
  const double s = seconds_of("solve " + problem + " -o " + path("x.json") + " --time-limit 1", &r);
  expect_failure(r, 3, "time limit");
  EXPECT_FALSE(fs::exists(path("x.json")));
  EXPECT_LT(s - start_up, 10.0) << "limit 1 s, watchdog at 2 s; start-up took " << start_up << " s";
}

TEST_F(HardeningCli, MessagesNameTheFileAndField) {
  std::string text = slurp(kProblem);
  text.replace(text.find("name: double_integrator_n5"), 26, "name: [1, 2]");
  expect_failure(run_cli("solve " + file("named.yaml", text) + " -o " + path("x.json")), 2,
                 "field 'name'");
  expect_failure(run_cli("solve " + file("dup.yaml", slurp(kProblem) + "horizon: 7\n") + " -o " +
                         path("x.json")),
                 2, "duplicate key 'horizon'");
  expect_failure(run_cli("eval " + law_ + " --points " + dir_.string()), 2, "is a directory");
}

}  // namespace
}  // namespace plcbc
