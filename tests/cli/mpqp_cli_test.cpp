// General mpQP files end to end: solve, verify --certify, eval, convert, export, and bad input.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_run.h"
#include "law_dir_test.h"
#include "pwa/law_io.h"

namespace plcbc {
namespace {

namespace fs = std::filesystem;

using test::CliRun;
using test::run_cli;

const std::string kFixtures = std::string(PLCBC_SOURCE_DIR) + "/tests/mpqp/fixtures/mpqp/";

class MpqpCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("plcbc_mpqp_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string file(const std::string& name, const std::string& text) const {
    std::ofstream(path(name)) << text;
    return path(name);
  }
  fs::path dir_;
};

TEST_F(MpqpCli, PeerFixturesSolveAndPassTheCertificate) {
  for (const std::string name :
       {"ppopt_factory", "ppopt_simple", "ppopt_portfolio", "ppopt_nnls", "bemporad2002_7_1"}) {
    SCOPED_TRACE(name);
    const std::string law = path(name + ".json");
    const CliRun s = run_cli("solve " + kFixtures + name + ".yaml -o " + law);
    ASSERT_EQ(s.status, 0) << s.out;
    const CliRun v = run_cli("verify " + law + " --certify --samples 5000 --json", false);
    EXPECT_EQ(v.status, 0) << v.out;
    const nlohmann::json j = nlohmann::json::parse(v.out);
    EXPECT_TRUE(j["passed"].get<bool>());
    EXPECT_EQ(j["holes"], 0);
    EXPECT_EQ(j["kkt"]["failed_regions"], 0);
  }
}

TEST_F(MpqpCli, EvalPrintsTheRegionAndTheOutputsAndConvertKeepsTheLaw) {
  // The factory problem at theta = (300, 200): the two demand rows active, both capacities
  // slack. Closed form: min 153 z1^2 + 162 z3^2 s.t. z1 + z3 = 300 gives 306 z1 = 324 z3,
  // z1 = 162 * 300 / 315; min 162 z2^2 + 126 z4^2 s.t. z2 + z4 = 200 gives z2 = 126 * 200 / 288.
  const std::string law = path("factory.json"), bin = path("factory.bin");
  ASSERT_EQ(run_cli("solve " + kFixtures + "ppopt_factory.yaml -o " + law).status, 0);
  const CliRun e = run_cli("eval " + law + " --x 300,200", false);
  ASSERT_EQ(e.status, 0) << e.out;
  std::istringstream is(e.out);
  int region = -1;
  double z[4];
  is >> region >> z[0] >> z[1] >> z[2] >> z[3];
  EXPECT_GE(region, 0);
  EXPECT_NEAR(z[0], 162.0 * 300 / 315, 1e-9);
  EXPECT_NEAR(z[2], 300 - 162.0 * 300 / 315, 1e-9);
  EXPECT_NEAR(z[1], 126.0 * 200 / 288, 1e-9);
  EXPECT_NEAR(z[3], 200 - 126.0 * 200 / 288, 1e-9);
  ASSERT_EQ(run_cli("convert " + law + " " + bin).status, 0);
  EXPECT_EQ(run_cli("eval " + bin + " --x 300,200", false).out, e.out);
  const PwaLaw back = load_law(bin);
  ASSERT_NE(back.problem.general(), nullptr);
  EXPECT_EQ(back.problem.general()->B, load_law(law).problem.general()->B);
  EXPECT_EQ(run_cli("export " + law + " --format c -o " + path("factory.h")).status, 0);
}

TEST_F(MpqpCli, OutputSelectsTheFirstEntriesOfZ) {
  const std::string p = file("two.yaml", R"(kind: mpqp
name: two
H: [1, 1]
F: [[-1], [1]]
A: [[1, 0], [-1, 0], [0, 1], [0, -1]]
b: [1, 1, 1, 1]
theta_min: [-2]
theta_max: [2]
output: 1
)");
  // z* = clip(theta, -1, 1), clip(-theta, -1, 1); only the first is the law's output.
  ASSERT_EQ(run_cli("solve " + p + " -o " + path("two.json")).status, 0);
  const CliRun e = run_cli("eval " + path("two.json") + " --x 0.5", false);
  std::istringstream is(e.out);
  int region = -1;
  double z0 = 0, extra = 0;
  is >> region >> z0;
  EXPECT_NEAR(z0, 0.5, 1e-12);
  EXPECT_FALSE(is >> extra) << e.out;
}

TEST_F(MpqpCli, InfeasibleEverywhereGivesALawOfNoRegions) {
  const std::string p = file("none.yaml", R"(kind: mpqp
name: none
H: [[1]]
A: [[1], [-1]]
b: [-1, -1]
B: [[0], [0]]
theta_min: [0]
theta_max: [1]
)");
  const std::string law = path("none.json");
  const CliRun s = run_cli("solve " + p + " -o " + law + " --json", false);
  ASSERT_EQ(s.status, 0);
  EXPECT_EQ(nlohmann::json::parse(s.out)["regions"], 0);
  EXPECT_EQ(load_law(law).regions.size(), 0u);
  EXPECT_EQ(run_cli("eval " + law + " --x 0.5", false).out, "outside\n");
  EXPECT_EQ(run_cli("verify " + law + " --certify").status, 0);  // infeasible, not a hole
}

TEST_F(MpqpCli, BadFilesExitTwoNamingTheField) {
  const std::string good = R"(kind: mpqp
H: [[2, 0], [0, 2]]
A: [[1, 1]]
b: [1]
B: [[1, 0]]
theta_min: [0, 0]
theta_max: [1, 1]
)";
  for (const auto& [text, field] : std::vector<std::pair<std::string, std::string>>{
           {good + "horizon: 3\n", "'horizon'"},
           {good + "output: 3\n", "'output'"},
           {good + "output: 0\n", "'output'"},
           {std::string(good).replace(good.find("B: [[1, 0]]"), 11, "B: [[1]]"), "'B'"},
           {std::string(good).replace(good.find("[[2, 0], [0, 2]]"), 16, "[[1, 2], [2, 1]]"),
            "'H'"},
           {std::string(good).replace(good.find("theta_max: [1, 1]"), 17, "theta_max: [1, 0]"),
            "'theta_min'"},
           {std::string(good).replace(good.find("b: [1]"), 6, "b: [.nan]"), "'b'"}}) {
    const std::string p = file("bad.yaml", text);
    const CliRun r = run_cli("solve " + p + " -o " + path("bad.json"));
    EXPECT_EQ(r.status, 2) << text << r.out;
    EXPECT_NE(r.out.find(field), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("bad.yaml"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(path("bad.json")));
  }
}

// configs/double_integrator_n5.yaml with its parameter box replaced by +-w (and, with
// `state_bounds` false, no state bounds, so the feasible set is the whole box).
std::string wide_double_integrator(double w, bool state_bounds) {
  std::ifstream in(std::string(PLCBC_SOURCE_DIR) + "/configs/double_integrator_n5.yaml");
  std::ostringstream out;
  std::string line;
  while (std::getline(in, line)) {
    if (!state_bounds && line.rfind("x_min:", 0) == 0) line = "x_min: [-.inf, -.inf]";
    if (!state_bounds && line.rfind("x_max:", 0) == 0) line = "x_max: [.inf, .inf]";
    out << line << "\n";
  }
  std::ostringstream box;
  box.precision(17);
  box << "parameter_box: {min: [" << -w << ", " << -w << "], max: [" << w << ", " << w << "]}\n";
  return out.str() + box.str();
}

TEST_F(MpqpCli, WideBoxAroundABoundedFeasibleSetGivesTheLawOfANarrowBox) {
  // With state bounds +-5 the feasible states lie within about +-15; a box +-50 holds them all,
  // so its law (solved and certified here) is the reference. Normalised on such a box 1e9..1e12
  // wide, the solver's tolerances make one region, status solved, that verify --certify fails.
  const std::string ref = path("ref.json");
  ASSERT_EQ(run_cli("solve " + file("ref.yaml", wide_double_integrator(50, true)) + " -o " + ref)
                .status,
            0);
  const std::size_t ref_regions = load_law(ref).regions.size();
  ASSERT_GT(ref_regions, 1u);
  for (double w : {1e9, 1e11, 1e12}) {
    SCOPED_TRACE(w);
    const std::string law = path("wide.json");
    const CliRun s = run_cli("solve " + file("wide.yaml", wide_double_integrator(w, true)) +
                             " -o " + law);
    ASSERT_EQ(s.status, 0) << s.out;
    EXPECT_EQ(load_law(law).regions.size(), ref_regions);
    const CliRun v = run_cli("verify " + law + " --certify --samples 2000");
    EXPECT_EQ(v.status, 0) << v.out;
    for (const char* x : {"0.5,-0.3", "4,-2", "-6,3"}) {
      EXPECT_EQ(run_cli("eval " + law + " --x " + x, false).out,
                run_cli("eval " + ref + " --x " + x, false).out)
          << x;
    }
  }
}

TEST_F(MpqpCli, BoxTooWideForTheLawsDetailIsNeverCalledSolved) {
  // Without state bounds the regions near the origin stay about 0.003 wide while the box grows;
  // from +-1e6 on they are finer than the solver's tolerances resolve (tol::kFineRegionRadius)
  // and facets are lost (verify --certify fails such a law). Such a solve must end incomplete
  // (exit 3, no law) or write a law that passes the certificate.
  for (double w : {1e4, 1e6, 1e9, 1e12}) {
    SCOPED_TRACE(w);
    const std::string law = path("wide.json");
    fs::remove(law);
    const CliRun s = run_cli("solve " + file("wide.yaml", wide_double_integrator(w, false)) +
                             " -o " + law);
    if (s.status == 3) {
      EXPECT_NE(s.out.find("fail the KKT certificate"), std::string::npos) << s.out;
      EXPECT_FALSE(fs::exists(law));
      continue;
    }
    ASSERT_EQ(s.status, 0) << s.out;
    const CliRun v = run_cli("verify " + law + " --certify --samples 2000");
    EXPECT_EQ(v.status, 0) << v.out;
  }
  // The narrowest box is within the solver's resolution: it is solved, not refused.
  EXPECT_EQ(run_cli("solve " + file("w4.yaml", wide_double_integrator(1e4, false)) + " -o " +
                    path("w4.json"))
                .status,
            0);
}

TEST_F(MpqpCli, ABadlyScaledProblemIsNeverCalledSolved) {
  // The double integrator with B scaled by s and the input bounds by 1/s: the same reachable
  // set, but the condensed rows' right-hand sides grow as 1/s (tol::kLargeRowRhs). At s = 1e-12
  // the solver's law failed 8 of 17 regions of verify --certify while reporting `solved`. Each
  // solve must end incomplete (exit 3, naming the scale) or write a law that passes the
  // certificate; s = 1e-3 is well within double and must be solved.
  const std::string base = test::slurp(test::kDoubleIntegrator);
  auto scaled = [&](double s) {
    std::string text = base;
    auto put = [&](const std::string& from, const std::string& to) {
      text.replace(text.find(from), from.size(), to);
    };
    std::ostringstream b, lo, hi;
    b << "B: [[" << s << "], [" << 0.5 * s << "]]";
    lo << "u_min: [" << -1 / s << "]";
    hi << "u_max: [" << 1 / s << "]";
    put("B: [[1], [0.5]]", b.str());
    put("u_min: [-1]", lo.str());
    put("u_max: [1]", hi.str());
    return text;
  };
  for (double s : {1e-3, 1e-9, 1e-12}) {
    SCOPED_TRACE(s);
    const std::string law = path("scaled.json");
    fs::remove(law);
    const CliRun r = run_cli("solve " + file("scaled.yaml", scaled(s)) + " -o " + law);
    if (s == 1e-3) EXPECT_EQ(r.status, 0) << r.out;
    if (r.status == 3) {
      EXPECT_NE(r.out.find("tol::kLargeRowRhs"), std::string::npos) << r.out;
      EXPECT_FALSE(fs::exists(law));
      continue;
    }
    ASSERT_EQ(r.status, 0) << r.out;
    const CliRun v = run_cli("verify " + law + " --certify --samples 2000");
    EXPECT_EQ(v.status, 0) << v.out;
  }
}

}  // namespace
}  // namespace plcbc
