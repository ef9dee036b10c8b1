// own_env DIR [EPISODES]: PLCBC on an environment of your own. A cart on a rail with friction
// (the plant) is controlled by the explicit MPC of its frictionless model (a discretised double
// integrator); the law is solved, written into the exact PLCBC network, and the network is
// fine-tuned by PLCBC-DDPG on the plant with rl::run_training, which writes the run directory
// DIR as `plcbc train` does (progress.csv, checkpoint.pt, ...). Prints the progress rows.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <stdexcept>
#include <string>

#include "clone/build_clone.h"
#include "common/errors.h"
#include "envs/action_check.h"
#include "envs/env.h"
#include "mpqp/mpqp_solver.h"
#include "pwa/law_io.h"
#include "pwa/locate.h"
#include "rl/train.h"

namespace {

// x = (position, velocity), action = force in [-1, 1], 0.1 s steps, 60 steps per episode.
// Plant: v+ = v + 0.1 (u - friction v); the MPC's model has no friction.
class Cart : public plcbc::Env {
 public:
  std::string name() const override { return "cart"; }

  Eigen::VectorXd reset(std::uint64_t seed) override {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> pos(-1.5, 1.5), vel(-0.5, 0.5);
    x_ = Eigen::Vector2d(pos(rng), vel(rng));
    steps_ = 0;
    violations_ = 0;
    return x_;
  }

  plcbc::StepResult step(const Eigen::VectorXd& action) override {
    // The Env contract: a NaN or wrong-sized action is an InputError, the rest is clipped.
    const Eigen::VectorXd u = plcbc::checked_clipped_action(name(), action, action_low(),
                                                            action_high());
    plcbc::StepResult r;
    r.reward = -(x_.squaredNorm() * 1.0 + 0.1 * u(0) * u(0));  // the MPC's stage cost
    const double v = x_(1) + kDt * (u(0) - kFriction * x_(1));
    x_ = Eigen::Vector2d(x_(0) + kDt * v, v);
    ++steps_;
    violations_ = 0;  // one per state component beyond the MPC's bounds |x| <= kBound
    for (int i = 0; i < 2; ++i) violations_ += std::abs(x_(i)) > kBound[i] + 1e-6;
    r.observation = x_;
    r.truncated = steps_ >= max_steps();
    return r;
  }

  Eigen::VectorXd observation_low() const override { return Eigen::Vector2d(-10, -10); }
  Eigen::VectorXd observation_high() const override { return Eigen::Vector2d(10, 10); }
  Eigen::VectorXd action_low() const override { return Eigen::VectorXd::Constant(1, -1.0); }
  Eigen::VectorXd action_high() const override { return Eigen::VectorXd::Constant(1, 1.0); }
  int max_steps() const override { return 60; }

  // The state is observed; the MPC's state is the state itself, its input the force.
  Eigen::VectorXd state() const override { return x_; }
  Eigen::VectorXd mpc_parameter() const override { return x_; }
  Eigen::VectorXd action_from_mpc(const Eigen::VectorXd& u0) const override { return u0; }
  Eigen::VectorXd action_to_mpc(const Eigen::VectorXd& a) const override { return a; }

  plcbc::MpcProblem mpc_problem() const override {
    plcbc::MpcProblem p;
    p.name = "cart";
    p.A = (Eigen::MatrixXd(2, 2) << 1, kDt, 0, 1).finished();
    p.B = (Eigen::MatrixXd(2, 1) << kDt * kDt, kDt).finished();
    p.c = Eigen::VectorXd::Zero(2);
    p.Q = Eigen::Vector2d(1.0, 1.0).asDiagonal();
    p.R = Eigen::MatrixXd::Constant(1, 1, 0.1);
    p.horizon = 6;
    p.terminal = plcbc::TerminalKind::Lqr;
    p.x_max = p.theta_max = Eigen::Vector2d(kBound[0], kBound[1]);
    p.x_min = p.theta_min = -p.x_max;
    p.u_min = action_low();
    p.u_max = action_high();
    plcbc::complete_and_validate(p);  // the terminal cost P from the Riccati equation
    return p;
  }

  int last_step_violations() const override { return violations_; }
  std::unique_ptr<plcbc::Env> clone() const override { return std::make_unique<Cart>(*this); }

 private:
  static constexpr double kDt = 0.1, kFriction = 0.5;
  static constexpr double kBound[2] = {2.0, 1.0};  // |position| <= 2 m, |velocity| <= 1 m/s
  Eigen::Vector2d x_ = Eigen::Vector2d::Zero();
  int steps_ = 0;
  int violations_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: own_env DIR [EPISODES]\n";
    return 2;
  }
  try {
    const std::string dir = argv[1];
    const int64_t episodes = argc > 2 ? std::stoll(argv[2]) : 12;
    Cart env;

    // 1. The explicit law of the MPC, and its exact network (equal to the law at any state).
    const plcbc::PwaLaw law = plcbc::solve_complete_law(env.mpc_problem(), env.name());
    plcbc::PlcbcNetwork net = plcbc::build_clone(law);
    const Eigen::Vector2d x(0.5, -0.2);
    const auto xt = torch::tensor({x(0), x(1)}, torch::kDouble).reshape({1, 2});
    const double u_law = plcbc::law_safe_action(law, x)(0);
    const double u_net = net->action(xt).item<double>();
    std::cout << "law: " << law.regions.size() << " regions; u0 at (0.5, -0.2): law " << u_law
              << ", network " << u_net << "\n";
    if (std::abs(u_law - u_net) > 1e-9) throw std::runtime_error("the network is not the law");

    // 2. PLCBC-DDPG on the plant, starting from the law (the run directory of `plcbc train`).
    std::filesystem::create_directories(dir);
    plcbc::save_law(law, dir + "/law.json");
    const std::string overrides = dir + "/overrides.yaml";
    std::ofstream(overrides) << "train:\n  eval_every: 4\n  eval_episodes: 3\n"
                                "  checkpoint_every: 4\noff_policy:\n  learning_starts: 120\n";
    plcbc::rl::TrainOptions opts;
    opts.algo = plcbc::rl::Algo::Plcbc;
    opts.episodes = episodes;
    opts.seed = 1;
    opts.out_dir = dir;
    opts.config_files = {overrides};
    opts.show_progress = false;
    const plcbc::rl::TrainResult result = plcbc::rl::run_training(env, opts);

    std::cout << "episode return eval_return violations updates\n";
    for (const auto& r : result.rows) {
      std::cout << r.episode << " " << r.ret << " ";
      if (r.eval_return)
        std::cout << *r.eval_return;
      else
        std::cout << "-";
      std::cout << " " << r.violations << " " << r.updates << "\n";
    }
    std::cout << "trained " << result.rows.size() << " episodes; run directory " << dir << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
