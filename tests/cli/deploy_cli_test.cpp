// plcbc deploy and plcbc rollout --policy header:/run: end to end through the binary, on short
// pendulum PLCBC runs with a residual h, without and with the safety filter.
#ifdef PLCBC_WITH_TORCH
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "cli_run.h"

namespace plcbc {
namespace {

namespace fs = std::filesystem;
using test::run_cli;

struct Dir {
  fs::path path;
  Dir() {
    std::random_device rd;
    path = fs::temp_directory_path() / ("plcbc_deploy_cli_" + std::to_string(rd()));
    fs::create_directories(path);
  }
  ~Dir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string operator/(const std::string& name) const { return (path / name).string(); }
};

/// A 2-episode pendulum run of `algo` in d/run.
void train(const Dir& d, const std::string& algo, bool filter = false) {
  std::ofstream(d / "c.yaml")
      << "train: {eval_every: 100, eval_episodes: 1, safety_filter: "
      << (filter ? "true" : "false") << "}\n"
      << (algo == "plcbc"
              ? "off_policy: {residual_hidden: 16, residual_start: 0, learning_starts: 64}\n"
              : "");
  const auto r = run_cli("train --env pendulum --algo " + algo +
                         " --episodes 2 --seed 1 --quiet --config " + (d / "c.yaml") + " --out " +
                         (d / "run"));
  ASSERT_EQ(r.status, 0) << r.out;
}

/// rollout --policy header: and --policy run: on the same seeds: the same steps, the same
/// return within `rel` (relative), and the `filter` fields given.
void expect_same_returns(const Dir& d, const std::string& header, double rel,
                         const std::string& header_filter, const std::string& run_filter) {
  for (const char* seed : {"0", "7"}) {
    const auto h = run_cli("rollout --env pendulum --policy header:" + header + " --seed " +
                               seed + " --json",
                           false);
    const auto r = run_cli(
        "rollout --env pendulum --policy run:" + (d / "run") + " --seed " + seed + " --json",
        false);
    ASSERT_EQ(h.status, 0) << h.out;
    ASSERT_EQ(r.status, 0) << r.out;
    const auto jh = nlohmann::json::parse(h.out), jr = nlohmann::json::parse(r.out);
    EXPECT_EQ(jh["steps"], jr["steps"]);
    const double rh = jh["return"], rr = jr["return"];
    EXPECT_NEAR(rh, rr, rel * std::fabs(rr)) << "seed " << seed;
    EXPECT_EQ(jh["filter"], header_filter);
    EXPECT_EQ(jr["filter"], run_filter);
  }
}

TEST(DeployCli, HeaderAndRunGiveTheSameReturnAndTheLawFileIsAnOrdinaryLaw) {
  Dir d;
  train(d, "plcbc");
  const auto dep = run_cli("deploy " + (d / "run") + " -o " + (d / "pend.h") +
                               " --prefix pend --json",
                           false);
  ASSERT_EQ(dep.status, 0) << dep.out;
  const auto j = nlohmann::json::parse(dep.out);
  EXPECT_EQ(j["regions"], 15);  // the pendulum MPC law's regions
  EXPECT_EQ(j["filter"], "none");
  EXPECT_EQ(j["law_file"], d / "pend.law.json");
  EXPECT_EQ(j["residual"], nlohmann::json::array({3, 16, 16, 1}));  // (x, base) -> 16 -> 16 -> h
  EXPECT_EQ(j["bytes"], fs::file_size(d / "pend.h"));
  // The per-region report: its summary in --json, every region beside the header.
  EXPECT_EQ(j["report"]["regions"], 15);
  EXPECT_EQ(j["report"]["lp_failures"], 0);
  std::ifstream report_file(d / "pend.report.json");
  const auto report = nlohmann::json::parse(report_file);
  ASSERT_EQ(report["per_region"].size(), 15u);
  EXPECT_EQ(report["u_within"], j["report"]["u_within"]);
  EXPECT_EQ(report["max_facet_jump"], j["report"]["max_facet_jump"]);
  EXPECT_GT(report["facet_jumps"].size(), 0u);  // the 15 regions share facets
  EXPECT_EQ(j["report"]["h_bound"].size(), 1u);
  EXPECT_GT(j["report"]["h_bound"][0].get<double>(), 0.0);

  // Every law command accepts the fine-tuned law file (verify judges it against the MPC: it
  // is not the MPC's optimum, so verify may fail it, but it reads and checks it).
  const auto v = run_cli("verify " + (d / "pend.law.json") + " --samples 200 --json", false);
  EXPECT_TRUE(v.status == 0 || v.status == 1) << v.out;
  EXPECT_EQ(nlohmann::json::parse(v.out)["regions"], 15);
  EXPECT_EQ(run_cli("eval " + (d / "pend.law.json") + " --x 0.1,0.2 --json").status, 0);
  EXPECT_EQ(run_cli("export " + (d / "pend.law.json") + " --format c -o " + (d / "l.h")).status,
            0);

  expect_same_returns(d, d / "pend.h", 1e-9, "none", "none");
}

TEST(DeployCli, TheRunsFilterGoesIntoTheHeaderCertifiedOrAsItsDenseQp) {
  Dir d;
  train(d, "plcbc", true);
  const auto dep = run_cli("deploy " + (d / "run") + " -o " + (d / "pend.h") +
                               " --prefix pend --json",
                           false);
  ASSERT_EQ(dep.status, 0) << dep.out;
  const auto j = nlohmann::json::parse(dep.out);
  EXPECT_EQ(j["filter"], "explicit");
  for (const char* law : {"accept", "projection"}) {
    const auto& rec = j["filter_report"]["laws"][law];
    EXPECT_EQ(rec["status"], "solved") << law;
    EXPECT_EQ(rec["certificate"]["holes"], 0) << law;
    EXPECT_EQ(rec["certificate"]["passed"], true) << law;
    // The law file beside the header is certified by verify --certify like any law.
    const auto v = run_cli("verify " + rec["output"].get<std::string>() + " --certify --json",
                           false);
    EXPECT_EQ(v.status, 0) << v.out;
    EXPECT_EQ(nlohmann::json::parse(v.out)["kkt"]["passed"], true) << law;
  }
  std::ifstream report_file(d / "pend.report.json");
  EXPECT_EQ(nlohmann::json::parse(report_file)["filter"]["route"], "explicit");
  expect_same_returns(d, d / "pend.h", 1e-6, "in the header", "applied");

  const auto dense = run_cli("deploy " + (d / "run") + " -o " + (d / "dense.h") +
                                 " --prefix pend --filter-route dense --no-facet-jumps --json",
                             false);
  ASSERT_EQ(dense.status, 0) << dense.out;
  const auto jd = nlohmann::json::parse(dense.out);
  EXPECT_EQ(jd["filter"], "dense qp");
  EXPECT_FALSE(jd["report"].contains("max_facet_jump"));
  EXPECT_TRUE(j["report"].contains("max_facet_jump"));
  EXPECT_FALSE(fs::exists(d / "dense.filter_accept.law.json"));
  expect_same_returns(d, d / "dense.h", 1e-6, "in the header", "applied");
}

TEST(DeployCli, BadRunsAreExitTwoNamingTheFile) {
  Dir d;
  const auto none = run_cli("deploy " + (d / "missing") + " -o " + (d / "x.h"));
  EXPECT_EQ(none.status, 2) << none.out;
  EXPECT_NE(none.out.find(d / "missing"), std::string::npos) << none.out;
  train(d, "mpc");
  const auto mpc = run_cli("deploy " + (d / "run") + " -o " + (d / "x.h"));
  EXPECT_EQ(mpc.status, 2) << mpc.out;
  EXPECT_NE(mpc.out.find("run.yaml: field 'algo' is mpc"), std::string::npos) << mpc.out;
  EXPECT_FALSE(fs::exists(d / "x.h"));
  std::ofstream(d / "not_a_header.h") << "int f(void);\n";
  const auto bad = run_cli("rollout --env pendulum --policy header:" + (d / "not_a_header.h"));
  EXPECT_EQ(bad.status, 2) << bad.out;
  EXPECT_NE(bad.out.find("not_a_header.h: not a plcbc deploy header"), std::string::npos)
      << bad.out;
  const auto wrong_env =
      run_cli("rollout --env quadcopter --policy run:" + (d / "run") + " --seed 0");
  EXPECT_EQ(wrong_env.status, 2) << wrong_env.out;
  EXPECT_NE(wrong_env.out.find("field 'env' is pendulum"), std::string::npos) << wrong_env.out;
}

}  // namespace
}  // namespace plcbc
#endif
