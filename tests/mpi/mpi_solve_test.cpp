// `mpirun --oversubscribe -np K plcbc solve` (built with PLCBC_WITH_MPI) against one process
// solving the same file: the same region set (sets_hash), the same law region by region, the
// regions split over the ranks, and the refusals (exit 2, one message).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "../cli/cli_run.h"
#include "../mpqp/random_mpqp_problem.h"
#include "mpirun.h"
#include "pwa/law_io.h"

namespace {

using Outcome = plcbc::test::CliRun;
using plcbc::test::mpirun;
using plcbc::test::run_command;

std::string config(const std::string& name) {
  return std::string(PLCBC_SOURCE_DIR) + "/configs/" + name + ".yaml";
}

// A scratch folder per test.
class MpiSolveFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("plcbc_mpi_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::filesystem::path dir_;
};

class MpiSolve : public MpiSolveFiles, public ::testing::WithParamInterface<const char*> {};

TEST_P(MpiSolve, SameRegionSetAndLawAsOneProcessOnTwoAndThreeRanks) {
  const std::string problem = config(GetParam());
  // The reference: one process, the default explorer (facet_ldp) and the one the ranks run.
  const Outcome one = run_command(std::string(PLCBC_BINARY) + " solve " + problem + " -o " +
                                  path("one.bin") + " --json --threads 1 2>/dev/null");
  ASSERT_EQ(one.status, 0) << one.out;
  const Outcome comb =
      run_command(std::string(PLCBC_BINARY) + " solve " + problem + " -o " + path("comb.bin") +
                  " --json --threads 1 --algorithm combinatorial 2>/dev/null");
  ASSERT_EQ(comb.status, 0) << comb.out;
  const nlohmann::json j1 = nlohmann::json::parse(one.out), jc = nlohmann::json::parse(comb.out);
  ASSERT_EQ(j1["status"], "solved");
  ASSERT_EQ(jc["sets_hash"], j1["sets_hash"]);
  const plcbc::PwaLaw reference = plcbc::load_law(path("comb.bin"));
  // 2 and 3 ranks of one thread each, and 2 ranks of 2 threads.
  for (const auto& [ranks, threads] : {std::pair{2, 1}, std::pair{3, 1}, std::pair{2, 2}}) {
    SCOPED_TRACE(std::to_string(ranks) + " ranks x " + std::to_string(threads) + " threads");
    const std::string law = path("ranks" + std::to_string(ranks) + ".bin");
    const Outcome r =
        run_command(mpirun(ranks) + PLCBC_BINARY + " solve " + problem + " -o " + law +
                    " --json --threads " + std::to_string(threads) + " 2>/dev/null");
    ASSERT_EQ(r.status, 0) << r.out;
    // Printed once, by rank 0: one JSON object.
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["status"], "solved");
    EXPECT_EQ(j["algorithm"], "combinatorial");
    EXPECT_EQ(j["sets_hash"], j1["sets_hash"]);
    EXPECT_EQ(j["regions"], j1["regions"]);
    EXPECT_EQ(j["explored"], jc["explored"]);
    EXPECT_EQ(j["facets"], jc["facets"]);
    EXPECT_EQ(j["ranks"], ranks);
    ASSERT_EQ(j["regions_per_rank"].size(), static_cast<std::size_t>(ranks));
    std::size_t sum = 0;
    for (const auto& c : j["regions_per_rank"]) {
      EXPECT_GT(c.get<std::size_t>(), 0u);  // every rank owns some of the regions
      sum += c.get<std::size_t>();
    }
    EXPECT_EQ(sum, j["regions"].get<std::size_t>());
    EXPECT_EQ(j["peak_rss_mb_per_rank"].size(), static_cast<std::size_t>(ranks));
    EXPECT_GT(j["exchanged_bytes"].get<std::uint64_t>(), 0u);
    // The law itself: region by region the same numbers as one process's.
    const plcbc::PwaLaw got = plcbc::load_law(law);
    ASSERT_EQ(got.regions.size(), reference.regions.size());
    for (std::size_t i = 0; i < got.regions.size(); ++i) {
      const plcbc::CriticalRegion &a = got.regions[i], &b = reference.regions[i];
      ASSERT_EQ(a.active_set, b.active_set) << "region " << i;
      ASSERT_EQ(a.H, b.H) << "region " << i;
      ASSERT_EQ(a.k, b.k) << "region " << i;
      ASSERT_EQ(a.F, b.F) << "region " << i;
      ASSERT_EQ(a.g, b.g) << "region " << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(ShippedConfigs, MpiSolve,
                         ::testing::Values("double_integrator_n5", "pendulum_n3",
                                           "mass_spring_2m_n5"));

// A general mpQP as a problem file (kind: mpqp, docs/mpqp.md), its numbers to 17 digits: read
// back bit for bit.
void write_mpqp_file(const plcbc::MpqpProblem& p, const std::string& path) {
  std::ofstream out(path);
  out << std::setprecision(17) << "kind: mpqp\nname: " << p.name << "\n";
  auto row = [&](const Eigen::MatrixXd& m, Eigen::Index i) {
    out << "[";
    for (Eigen::Index j = 0; j < m.cols(); ++j) out << (j ? ", " : "") << m(i, j);
    out << "]";
  };
  auto matrix = [&](const char* key, const Eigen::MatrixXd& m) {
    out << key << ": [";
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      out << (i ? ", " : "");
      row(m, i);
    }
    out << "]\n";
  };
  auto vector = [&](const char* key, const Eigen::VectorXd& v) {
    out << key << ": ";
    row(v.transpose(), 0);
    out << "\n";
  };
  matrix("H", p.H);
  vector("f", p.f);
  matrix("F", p.F);
  matrix("A", p.A);
  vector("b", p.b);
  matrix("B", p.B);
  vector("theta_min", p.theta_min);
  vector("theta_max", p.theta_max);
}

TEST_F(MpiSolveFiles, FacetsSharedByTwoRegionsAcrossAreCrossedOnRanksAsInOneProcess) {
  // random_problem(2, 6, 20, 3, 1.0) (tests/mpqp/general_mpqp_random_test.cpp): 143 regions,
  // exactly the brute-force oracle's, with facets whose segment from q to the step-out point p
  // two regions across cover together, neither alone. The ranks check a facet by the same
  // rule as one process, the regions asked of their owners: solved, the same facet counts.
  const std::string problem = path("shared_facets.yaml");
  write_mpqp_file(plcbc::testing::random_problem(2, 6, 20, 3, 1.0), problem);
  const Outcome one =
      run_command(std::string(PLCBC_BINARY) + " solve " + problem + " -o " + path("one.bin") +
                  " --json --threads 1 --algorithm combinatorial 2>/dev/null");
  ASSERT_EQ(one.status, 0) << one.out;
  const nlohmann::json j1 = nlohmann::json::parse(one.out);
  ASSERT_EQ(j1["status"], "solved");
  ASSERT_EQ(j1["regions"], 143);
  for (int ranks : {2, 3}) {
    SCOPED_TRACE(std::to_string(ranks) + " ranks");
    const Outcome r = run_command(mpirun(ranks) + PLCBC_BINARY + " solve " + problem + " -o " +
                                  path("ranks.bin") + " --json --threads 1 2>/dev/null");
    ASSERT_EQ(r.status, 0) << r.out;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["status"], "solved");
    EXPECT_EQ(j["sets_hash"], j1["sets_hash"]);
    EXPECT_EQ(j["facets"], j1["facets"]);
  }
}

std::string refused_law() {
  return (std::filesystem::temp_directory_path() /
          ("plcbc_mpi_refused_" + std::to_string(::getpid()) + ".bin"))
      .string();
}

TEST(MpiSolveRefusals, AnotherExplorerOnRanksIsAUsageErrorSaidOnce) {
  const Outcome r =
      run_command(mpirun(2) + PLCBC_BINARY + " solve " + config("double_integrator_n5") + " -o " +
                  refused_law() + " --algorithm facet_ldp 2>&1");
  EXPECT_EQ(r.status, 2) << r.out;
  const std::string said = "under mpirun only 'combinatorial'";
  ASSERT_NE(r.out.find(said), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find(said), r.out.rfind(said)) << "printed by more than one rank:\n" << r.out;
  EXPECT_FALSE(std::filesystem::exists(refused_law()));
}

TEST(MpiSolveRefusals, AMissingProblemFileIsBadInputSaidOnceByRankZero) {
  const Outcome r = run_command(mpirun(2) + PLCBC_BINARY + " solve /nonexistent/problem.yaml -o " +
                                "/tmp/plcbc_mpi_missing.bin 2>&1");
  EXPECT_EQ(r.status, 2) << r.out;
  const std::string said = "/nonexistent/problem.yaml";
  ASSERT_NE(r.out.find(said), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("error:"), r.out.rfind("error:")) << r.out;
}

TEST(MpiSolveRefusals, OtherCommandsDoNotRunUnderMpirun) {
  const Outcome r = run_command(mpirun(2) + PLCBC_BINARY + " verify law.bin 2>&1");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("only 'plcbc solve' and 'plcbc reproduce' run"), std::string::npos)
      << r.out;
}

TEST(MpiSolveRefusals, AProgramBuiltWithoutMpiSaysSoUnderMpirun) {
  // The serial side of apps/mpi_launch.h, which plcbc is in a build without MPI.
  const Outcome r = run_command(mpirun(2) + PLCBC_SERIAL_PROBE + " 2>&1");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("built without MPI"), std::string::npos) << r.out;
  // Not under mpirun it runs.
  EXPECT_EQ(run_command(std::string(PLCBC_SERIAL_PROBE) + " 2>&1").status, 0);
}

}  // namespace
