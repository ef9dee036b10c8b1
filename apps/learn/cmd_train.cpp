// plcbc train: RL training runs (PLCBC-DDPG, DDPG, TD3, SP+DDPG, DPPO, and the MPC baseline).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <iostream>

#include "apps/cli_limits.h"
#include "apps/command.h"
#include "apps/progress.h"
#include "common/errors.h"
#include "envs/make_env.h"
#include "rl/train.h"

namespace {

/// configs/rl/<env>/<algo>.yaml of the source tree, if present: the per-env overrides.
std::string per_env_config(const std::string& env, const std::string& algo) {
  const auto p =
      std::filesystem::path(PLCBC_SOURCE_DIR) / "configs" / "rl" / env / (algo + ".yaml");
  return std::filesystem::exists(p) ? p.string() : std::string();
}

/// configs/rl/<env>/variants/<name>.yaml of the source tree: a named variant (e.g. a learner
/// without the safety filter), applied over the per-env file. InputError if there is none.
std::string variant_config(const std::string& env, const std::string& name) {
  const auto p = std::filesystem::path(PLCBC_SOURCE_DIR) / "configs" / "rl" / env / "variants" /
                 (name + ".yaml");
  if (!std::filesystem::exists(p))
    throw plcbc::InputError("--variant '" + name + "': no file " + p.string());
  return p.string();
}

static plcbc::cli::Registrar reg([](CLI::App& root) {
  auto* s = root.add_subcommand("train", plcbc::cli::learn_description("train"));
  struct Args {
    std::string env, algo, out, config, law, variant;
    plcbc::EnvOptions env_options;
    int64_t episodes = 0;
    std::uint64_t seed = 0;
    bool resume = false, json = false, allow_foreign_law = false;
    plcbc::cli::ProgressFlags progress;
  };
  auto a = std::make_shared<Args>();
  s->add_option("--env", a->env, "pendulum | quadcopter | traffic | traffic-sumo")->required();
  s->add_option("--algo", a->algo, "plcbc | ddpg | td3 | sp-ddpg | dppo | mpc")->required();
  s->add_option("--episodes", a->episodes, "training episodes M")
      ->required()
      ->check(CLI::Range(int64_t{0}, int64_t{10'000'000}));
  plcbc::cli::add_seed_option(s, a->seed, "random seed (networks, noise, episode starts)");
  s->add_option("--out", a->out, "run directory DIR")->required();
  s->add_option("--config", a->config, "hyperparameter YAML overriding the defaults");
  s->add_option("--variant", a->variant,
                "named variant: configs/rl/ENV/variants/NAME.yaml over the per-env config");
  s->add_option("--law", a->law, "explicit law JSON (default: DIR/law.json, else solved)");
  s->add_option("--mass-error", a->env_options.mass_error,
                "quadcopter: true mass = (1 - EPS) x model mass (the MPC keeps the model mass)");
  s->add_flag("--resume", a->resume,
              "continue the run in DIR (same options and config; fresh if no checkpoint yet)");
  s->add_flag("--json", a->json, "print the summary as one JSON object");
  plcbc::cli::add_progress_flags(s, a->progress);
  s->add_flag("--allow-foreign-law", a->allow_foreign_law,
              "accept a --law whose problem is not this env's MPC problem");
  s->callback([a] {
    plcbc::rl::TrainOptions o;
    o.algo = plcbc::rl::parse_algo(a->algo);
    o.episodes = a->episodes;
    o.seed = a->seed;
    o.env_options = a->env_options;
    o.out_dir = a->out;
    o.resume = a->resume;
    o.law_path = a->law;
    o.allow_foreign_law = a->allow_foreign_law;
    o.show_progress = plcbc::cli::Progress(a->progress).enabled();
    const auto env = plcbc::make_env(a->env, a->env_options);
    if (auto f = per_env_config(a->env, a->algo); !f.empty()) o.config_files.push_back(f);
    if (!a->variant.empty()) o.config_files.push_back(variant_config(a->env, a->variant));
    if (!a->config.empty()) o.config_files.push_back(a->config);
    const auto r = plcbc::rl::run_training(*env, o);
    std::optional<double> last_eval;
    for (const auto& row : r.rows)
      if (row.eval_return) last_eval = *row.eval_return;
    const std::string progress_csv = a->out + "/progress.csv";
    if (a->json) {
      const nlohmann::json j = {
          {"env", a->env},
          {"algo", a->algo},
          {"seed", a->seed},
          {"episodes", r.rows.size()},
          {"resumed_from", r.resumed ? nlohmann::json(r.resumed_from) : nlohmann::json(nullptr)},
          {"last_eval_return", last_eval ? nlohmann::json(*last_eval) : nlohmann::json(nullptr)},
          {"final_return", r.rows.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.rows.back().ret)},
          {"progress", progress_csv}};
      std::cout << j.dump() << "\n";
    } else {
      std::cout << "trained " << a->algo << " on " << a->env << ": " << r.rows.size()
                << " episodes"
                << (r.resumed ? " (resumed from " + std::to_string(r.resumed_from) + ")" : "")
                << ", last eval_return ";
      if (last_eval)
        std::cout << *last_eval;
      else
        std::cout << "-";
      std::cout << ", progress in " << progress_csv << "\n";
    }
    plcbc::cli::set_exit_status(0);
  });
});

}  // namespace
