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

TEST(MpiEnvironment, ThisTestIsNotUnderMpirun) {
  // ctest starts the tests directly; the real environment must say so.
  EXPECT_FALSE(plcbc::started_by_mpirun());
}

}  // namespace
