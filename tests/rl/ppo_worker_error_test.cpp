// DPPO's workers run their episodes in threads: an exception in one (an env's step) stops the
// training as an exception of run_training, not by ending the process.
#include <gtest/gtest.h>

#include "common/errors.h"
#include "envs/pendulum_env.h"
#include "rl/train.h"
#include "rl_test_util.h"

namespace plcbc::rl {
namespace {

/// The pendulum, failing in every training episode (the evaluation's seeds are eval_seed + i).
class FailsInTraining : public PendulumEnv {
 public:
  Eigen::VectorXd reset(std::uint64_t seed) override {
    training_ = seed < 1000000 || seed >= 1000100;
    return PendulumEnv::reset(seed);
  }
  StepResult step(const Eigen::VectorXd& action) override {
    if (training_) throw InputError("the plant is offline");
    return PendulumEnv::step(action);
  }
  std::unique_ptr<Env> clone() const override { return std::make_unique<FailsInTraining>(*this); }

 private:
  bool training_ = false;
};

TEST(Dppo, AWorkersExceptionIsRunTrainingsException) {
  const testing::TempDir dir("dppo_worker_error");
  TrainOptions o;
  o.algo = Algo::Dppo;
  o.episodes = 8;
  o.out_dir = dir.str();
  o.show_progress = false;
  o.config_files = {testing::write_config(dir, "c.yaml", "train:\n  eval_episodes: 1\n")};
  const FailsInTraining env;
  try {
    run_training(env, o);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "the plant is offline");
  }
}

}  // namespace
}  // namespace plcbc::rl
