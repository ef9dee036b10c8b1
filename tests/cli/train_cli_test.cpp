// plcbc train end to end through the binary: the options that `plcbc reproduce` passes.
#ifdef PLCBC_WITH_TORCH
#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <string>

#include "cli_run.h"
#include "rl/progress.h"

namespace plcbc {
namespace {

namespace fs = std::filesystem;

struct RunDir {
  fs::path path;
  RunDir() {
    std::random_device rd;
    path = fs::temp_directory_path() / ("plcbc_train_cli_" + std::to_string(rd()));
  }
  ~RunDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

/// Return of the single training episode of a 1-episode DDPG run (random actions, no updates).
double one_episode_return(const std::string& extra) {
  RunDir d;
  const auto r = test::run_cli("train --env quadcopter --algo ddpg --episodes 1 --seed 3 --quiet " +
                               extra + " --out " + d.path.string());
  EXPECT_EQ(r.status, 0) << r.out;
  const auto rows = rl::read_progress_csv((d.path / "progress.csv").string());
  EXPECT_EQ(rows.size(), 1u);
  return rows.empty() ? 0.0 : rows[0].ret;
}

TEST(TrainCli, MassErrorReachesTheQuadcopterPlant) {
  // Same seed, same random actions: only the plant's mass differs.
  const double nominal = one_episode_return("");
  EXPECT_EQ(one_episode_return("--mass-error 0"), nominal);
  EXPECT_NE(one_episode_return("--mass-error 0.4"), nominal);
}

TEST(TrainCli, MassErrorOnAnotherEnvIsAnInputError) {
  RunDir d;
  const auto r = test::run_cli(
      "train --env pendulum --algo ddpg --episodes 1 --mass-error 0.1 "
      "--out " +
      d.path.string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("mass"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace plcbc
#endif
