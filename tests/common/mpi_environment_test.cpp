#include "common/mpi_environment.h"

#include <gtest/gtest.h>

#include <map>
#include <string>

namespace {

// A stand-in environment holding exactly `vars`.
std::function<const char*(const char*)> env(const std::map<std::string, std::string>& vars) {
  return [vars](const char* name) -> const char* {
    const auto it = vars.find(name);
    return it == vars.end() ? nullptr : it->second.c_str();
  };
}

TEST(MpiEnvironment, EachLaunchersVariableMeansStartedByMpirun) {
  EXPECT_FALSE(plcbc::started_by_mpirun(env({})));
  EXPECT_FALSE(plcbc::started_by_mpirun(env({{"OMPI_MCA_foo", "1"}, {"PATH", "/usr/bin"}})));
  EXPECT_TRUE(plcbc::started_by_mpirun(env({{"OMPI_COMM_WORLD_SIZE", "2"}})));
  EXPECT_TRUE(plcbc::started_by_mpirun(env({{"PMIX_RANK", "0"}})));
  EXPECT_TRUE(plcbc::started_by_mpirun(env({{"PMI_RANK", "1"}})));
}

TEST(MpiEnvironment, LauncherRankIsOpenMpisThenPmixThenZero) {
  EXPECT_EQ(plcbc::launcher_rank(env({})), 0);
  EXPECT_EQ(plcbc::launcher_rank(env({{"OMPI_COMM_WORLD_RANK", "3"}, {"PMIX_RANK", "5"}})), 3);
  EXPECT_EQ(plcbc::launcher_rank(env({{"PMIX_RANK", "5"}})), 5);
  EXPECT_EQ(plcbc::launcher_rank(env({{"PMI_RANK", "2"}})), 2);
}

TEST(MpiEnvironment, AnEnvironmentWithoutTheLaunchersVariablesIsNotUnderMpirun) {
  // What a rank of `mpirun plcbc reproduce` holds; its train children get the rest.
  const std::map<std::string, std::string> rank = {
      {"OMPI_COMM_WORLD_SIZE", "2"}, {"OMPI_COMM_WORLD_RANK", "1"}, {"PMIX_RANK", "1"},
      {"PMI_RANK", "1"},             {"OMPI_MCA_pml", "ob1"},        {"PATH", "/usr/bin"},
      {"HOME", "/root"},             {"OMP_NUM_THREADS", "1"}};
  std::map<std::string, std::string> child;
  for (const auto& [name, value] : rank)
    if (!plcbc::is_launcher_variable((name + "=" + value).c_str())) child[name] = value;
  EXPECT_TRUE(plcbc::started_by_mpirun(env(rank)));
  EXPECT_FALSE(plcbc::started_by_mpirun(env(child)));
  // The user's own variables stay (OMP_ is OpenMP's, not Open MPI's).
  const std::map<std::string, std::string> kept = {
      {"HOME", "/root"}, {"OMP_NUM_THREADS", "1"}, {"PATH", "/usr/bin"}};
  EXPECT_EQ(child, kept);
}

TEST(MpiEnvironment, ThisTestIsNotUnderMpirun) {
  // ctest starts the tests directly; the real environment must say so.
  EXPECT_FALSE(plcbc::started_by_mpirun());
}

}  // namespace
