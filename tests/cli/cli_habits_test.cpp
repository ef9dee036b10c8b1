// The command line's habits: --version, unknown commands, the learning commands behind plcbc,
// eval's output formats, and progress on stderr that never mixes into --json on stdout.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_run.h"
#include "pwa/law_io.h"
#include "pwa/synthetic_laws.h"

namespace plcbc {
namespace {

namespace fs = std::filesystem;
using test::CliRun;
using test::run_cli;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

class CliHabits : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("plcbc_cli_habits_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    law_ = (dir_ / "law.json").string();
    save_law(synthetic::separable_law(2), law_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  std::string law_;
};

TEST_F(CliHabits, VersionAndHelpExitZero) {
  CliRun r = run_cli("--version");
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out.rfind("plcbc ", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("libtorch"), std::string::npos) << "the build says whether it has libtorch";
  r = run_cli("--help");
  EXPECT_EQ(r.status, 0);
  for (const char* cmd : {"solve", "verify", "eval", "export", "convert", "rollout", "reproduce",
                          "clone", "train", "verify-clone", "bench"})
    EXPECT_NE(r.out.find(cmd), std::string::npos) << cmd << " missing from --help";
}

TEST_F(CliHabits, AnUnknownCommandListsTheCommands) {
  const CliRun r = run_cli("sovle x.yaml");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("unknown subcommand 'sovle'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("solve, "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("train"), std::string::npos) << r.out;
}

TEST_F(CliHabits, LearningCommandsRunBehindPlcbc) {
#ifdef PLCBC_WITH_TORCH
  // `plcbc train` is plcbc-learn's train: its own options, its own usage errors.
  CliRun r = run_cli("train --help");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("--algo"), std::string::npos) << r.out;
  r = run_cli("train --no-such-option");
  EXPECT_EQ(r.status, 2) << r.out;
#else
  const CliRun r = run_cli("train --help");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("needs libtorch"), std::string::npos) << r.out;
#endif
}

// Only --policy run:DIR goes to plcbc-learn; a file named run:... for another option does not.
TEST_F(CliHabits, AFileNamedRunColonIsNotTakenForARunPolicy) {
  const CliRun r = test::run_command("cd '" + dir_.string() + "' && " + PLCBC_BINARY +
                                      " rollout --env pendulum --policy zero --steps 3"
                                      " --out run:trajectory.csv 2>&1");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(fs::exists(dir_ / "run:trajectory.csv")) << r.out;
}

#ifdef PLCBC_WITH_TORCH
TEST_F(CliHabits, ReproduceJsonIsOneObjectWithTheStudy) {
  // The pendulum study at 1 seed and 2 episodes: every learner's run, then one JSON object.
  const CliRun r = run_cli("reproduce pendulum --seeds 1 --episodes 2 --json --out " +
                               (dir_ / "study").string(),
                           false);
  ASSERT_EQ(r.status, 0) << r.out;
  ASSERT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["finished"], j["runs"]);
  ASSERT_EQ(j["studies"].size(), 1u);
  std::vector<std::string> series;
  for (const auto& s : j["studies"][0]["series"]) series.push_back(s["series"]);
  for (const char* learner : {"ddpg", "td3", "mpc", "sp-ddpg", "plcbc", "dppo"})
    EXPECT_NE(std::find(series.begin(), series.end(), learner), series.end()) << learner;
  EXPECT_TRUE(fs::exists(j["report"].get<std::string>()));
}
#endif

TEST_F(CliHabits, EvalWritesTextCsvAndJsonLinesAlike) {
  // separable_law(2): region index s_1 + 3 s_2; (0, 0) is region 4 with u = (0, 0), (-3, -3)
  // region 0 with u = (1, 1), (9, 0) beyond the box [-4, 4]^2: outside.
  const std::string pts = (dir_ / "p.csv").string();
  std::ofstream(pts) << "x1,x2\n0,0\n9,0\n-3,-3\n";
  CliRun r = run_cli("eval " + law_ + " --points " + pts, false);
  EXPECT_EQ(r.out, "4 0 0\noutside\n0 1 1\n");
  r = run_cli("eval " + law_ + " --points " + pts + " --format csv", false);
  EXPECT_EQ(r.out, "region,u1,u2\n4,0,0\n-1,,\n0,1,1\n");
  r = run_cli("eval " + law_ + " --points " + pts + " --format jsonl", false);
  std::istringstream lines(r.out);
  std::string line;
  std::vector<nlohmann::json> rows;
  while (std::getline(lines, line)) rows.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(rows.size(), 3u) << r.out;
  EXPECT_EQ(rows[0]["region"], 4);
  EXPECT_EQ(rows[1]["region"], -1);
  EXPECT_TRUE(rows[1]["u"].is_null());
  EXPECT_EQ(rows[2]["u"], nlohmann::json::array({1.0, 1.0}));
  EXPECT_EQ(run_cli("eval " + law_ + " --x 0,0 --format xml").status, 2);
}

TEST_F(CliHabits, ProgressGoesToStderrAndJsonStaysOneObject) {
  // A solved law (21 regions), so that the KKT certificate holds; its solve shows progress too.
  const std::string law = (dir_ / "di5.json").string(), err = (dir_ / "err.txt").string();
  CliRun r = test::run_cli_stderr_to("solve " + std::string(PLCBC_SOURCE_DIR) +
                                    "/configs/double_integrator_n5.yaml --json --progress -o " + law,
                                err);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out)["regions"], 21);
  EXPECT_NE(slurp(err).find("solve: "), std::string::npos) << slurp(err);
  r = test::run_cli_stderr_to("verify " + law + " --samples 3000 --certify --json --progress", err);
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_TRUE(nlohmann::json::parse(r.out)["passed"].get<bool>());
  EXPECT_NE(slurp(err).find("sampled check: 3000/3000 samples"), std::string::npos) << slurp(err);
  EXPECT_NE(slurp(err).find("KKT certificate: 21/21 regions certified"), std::string::npos)
      << slurp(err);
  // Not a terminal and no --progress: nothing on stderr; --quiet with --progress is refused.
  r = test::run_cli_stderr_to("verify " + law + " --samples 100 --json", err);
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(fs::file_size(err), 0u) << slurp(err);
  EXPECT_EQ(run_cli("verify " + law + " --quiet --progress").status, 2);
}

}  // namespace
}  // namespace plcbc
