// plcbc eval / verify / export / convert end to end, on the exact 2-D separable law (9 boxes).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_run.h"
#include "pwa/law_io.h"
#include "pwa/synthetic_laws.h"

namespace plcbc {
namespace {

namespace fs = std::filesystem;

using test::CliRun;
using test::run_cli;

class PwaCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("plcbc_pwa_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    law_ = (dir_ / "law.json").string();
    save_law(synthetic::separable_law(2), law_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string file(const std::string& name, const std::string& text) {
    const std::string p = (dir_ / name).string();
    std::ofstream(p) << text;
    return p;
  }
  fs::path dir_;
  std::string law_;
};

TEST_F(PwaCli, EvalOneState) {
  // Box (x1 in [-2,2], x2 in [2,4]) = index 1 + 2*3 = 7: u = (-x1/2, -1).
  for (const char* loc : {"auto", "bst", "sequential", "flat", "active-set"}) {
    const CliRun r = run_cli("eval " + law_ + " --x \"1.0,3.0\" --locator " + loc);
    EXPECT_EQ(r.status, 0) << r.out;
    EXPECT_EQ(r.out, "7 -0.5 -1\n");
  }
}

TEST_F(PwaCli, UnknownLocatorIsAUsageError) {
  const CliRun r = run_cli("eval " + law_ + " --x \"1.0,3.0\" --locator kd-tree");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("kd-tree"), std::string::npos) << r.out;
}

// Every explorer through the CLI: the same region count as the reference (the sets themselves
// are compared in tests/mpqp), named in the JSON summary.
TEST_F(PwaCli, SolveAlgorithmOption) {
  std::size_t reference_regions = 0;
  for (const std::string a : {"reference", "facet_ldp", "combinatorial"}) {
    const CliRun r = run_cli("solve " + std::string(PLCBC_SOURCE_DIR) +
                             "/configs/double_integrator_n10.yaml -o " +
                             (dir_ / (a + ".json")).string() + " --json --algorithm " + a);
    ASSERT_EQ(r.status, 0) << r.out;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j.at("algorithm").get<std::string>(), a);
    EXPECT_EQ(j.at("status").get<std::string>(), "solved");
    if (a == "reference") reference_regions = j.at("regions").get<std::size_t>();
    EXPECT_EQ(j.at("regions").get<std::size_t>(), reference_regions) << a;
  }
  EXPECT_EQ(reference_regions, 33u);  // docs/mpqp.md, and tests/mpqp cross-checks the sets
}

// solve -> .bin -> eval / verify --certify read it; a corrupted copy is rejected naming it.
TEST_F(PwaCli, BinaryLawEndToEnd) {
  const std::string bin = (dir_ / "di.bin").string();
  CliRun r = run_cli("solve " + std::string(PLCBC_SOURCE_DIR) +
                     "/configs/double_integrator_n5.yaml -o " + bin);
  ASSERT_EQ(r.status, 0) << r.out;
  const PwaLaw law = load_law(bin);
  const Eigen::Vector2d x = law.regions[0].chebyshev_center;
  r = run_cli("eval " + bin + " --x \"" + std::to_string(x(0)) + "," + std::to_string(x(1)) +
              "\"");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.out.substr(0, 2), "0 ") << r.out;
  r = run_cli("verify " + bin + " --certify --samples 500");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("proven: on every region"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("PASSED"), std::string::npos) << r.out;
  std::string bytes;
  {
    std::ifstream in(bin, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  bytes[bytes.size() - 100] ^= 0x01;
  const std::string bad = file("bad.bin", bytes);
  r = run_cli("eval " + bad + " --x 0,0");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find(bad), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("checksum"), std::string::npos) << r.out;
}

TEST_F(PwaCli, EvalPointsWithHeaderAndOutside) {
  const std::string pts = file("p.csv", "x1,x2\n0,0\n\n5,0\n-2,-2\n");
  const CliRun r = run_cli("eval " + law_ + " --points " + pts);
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.out, "4 0 0\noutside\n0 1 1\n");
}

TEST_F(PwaCli, EvalBadInputNamesTheLine) {
  const std::string pts = file("bad.csv", "0,0\n1,2,3\n");
  CliRun r = run_cli("eval " + law_ + " --points " + pts);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("bad.csv:2"), std::string::npos) << r.out;
  r = run_cli("eval " + law_ + " --x \"1,nan\"");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("NaN"), std::string::npos) << r.out;
  r = run_cli("eval " + law_ + " --points " + (dir_ / "missing.csv").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("missing.csv"), std::string::npos) << r.out;
  r = run_cli("eval " + (dir_ / "nolaw.json").string() + " --x 0,0");
  EXPECT_EQ(r.status, 2);
}

TEST_F(PwaCli, VerifyPassesAndFails) {
  CliRun r = run_cli("verify " + law_ + " --samples 2000 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["holes"], 0);
  EXPECT_EQ(j["overlaps"], 0);
  EXPECT_EQ(j["samples"], 2000);
  EXPECT_TRUE(j["passed"].get<bool>());
  EXPECT_LE(j["max_error"].get<double>(), 1e-12);

  PwaLaw broken = synthetic::separable_law(2);
  broken.regions.erase(broken.regions.begin() + 4);
  const std::string broken_path = (dir_ / "broken.json").string();
  save_law(broken, broken_path);
  r = run_cli("verify " + broken_path + " --samples 1000");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("FAILED"), std::string::npos) << r.out;
}

TEST_F(PwaCli, ExportWritesACompilableHeader) {
  const std::string header = (dir_ / "law.h").string();
  CliRun r = run_cli("export " + law_ + " --format c -o " + header + " --prefix ctl");
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string main_c =
      file("main.c",
           "#include <stdio.h>\n#include \"law.h\"\n"
           "int main(void) { double x[CTL_NX] = {1.0, 3.0}, u[CTL_NU];\n"
           "  int r = ctl_eval(x, u); printf(\"%d %g %g\\n\", r, u[0], u[1]);"
           " return 0; }\n");
  const std::string exe = (dir_ / "a.out").string();
  ASSERT_EQ(std::system(("cc -std=c99 -Wall -Werror -o " + exe + " " + main_c).c_str()), 0);
  FILE* pipe = popen(exe.c_str(), "r");
  char buf[128] = {0};
  ASSERT_NE(fgets(buf, sizeof buf, pipe), nullptr);
  pclose(pipe);
  EXPECT_STREQ(buf, "7 -0.5 -1\n");
  r = run_cli("export " + law_ + " --format rust -o " + header);
  EXPECT_EQ(r.status, 2);
}

TEST_F(PwaCli, ConvertGoesBothWaysAndKeepsTheLaw) {
  const std::string bin = (dir_ / "law.bin").string(), back = (dir_ / "back.json").string();
  CliRun r = run_cli("convert " + law_ + " " + bin);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("binary"), std::string::npos) << r.out;
  r = run_cli("convert " + bin + " " + back);
  ASSERT_EQ(r.status, 0) << r.out;
  // JSON -> binary -> JSON gives the same text (doubles round-trip exactly both ways).
  std::ifstream a(law_), b(back);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(a), {}),
            std::string(std::istreambuf_iterator<char>(b), {}));
  r = run_cli("eval " + bin + " --x \"1.0,3.0\"");
  EXPECT_EQ(r.out, "7 -0.5 -1\n");
  // Onto itself, or from a file that is no law: exit 2 naming the problem.
  r = run_cli("convert " + bin + " " + bin);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("the law file"), std::string::npos) << r.out;
  r = run_cli("convert " + file("junk.bin", "PLCBCLAW junk") + " " + (dir_ / "o.bin").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("junk.bin"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir_ / "o.bin"));
}

}  // namespace
}  // namespace plcbc
