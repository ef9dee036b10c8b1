#include "rl/finished_run.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/yaml_keys.h"
#include "envs/make_env.h"
#include "pwa/law_io.h"
#include "rl/progress.h"

namespace fs = std::filesystem;

namespace plcbc::rl {

namespace {

std::string require_file(const fs::path& dir, const std::string& name, const std::string& why) {
  const fs::path p = dir / name;
  if (!fs::is_regular_file(p))
    throw InputError(p.string() + ": missing: '" + dir.string() + "' is not a finished run (" +
                     why + ")");
  return p.string();
}

/// The scalar `key` of run.yaml, as text.
std::string run_field(const YAML::Node& run, const std::string& key, const std::string& file) {
  const YAML::Node v = run[key];
  if (!v || !v.IsScalar()) throw InputError(file + ": field '" + key + "' is missing");
  return v.as<std::string>();
}

template <class T>
T run_number(const YAML::Node& run, const std::string& key, const std::string& file) {
  const std::string text = run_field(run, key, file);
  try {
    return run[key].as<T>();
  } catch (const YAML::Exception&) {
    throw InputError(file + ": field '" + key + "' is '" + text + "', not a number");
  }
}

}  // namespace

FinishedRun load_finished_run(const std::string& dir_name, const std::string& law_path) {
  const fs::path dir(dir_name);
  if (!fs::is_directory(dir))
    throw InputError(dir_name + ": not a run directory (plcbc train --out DIR writes one)");
  const std::string run_file = require_file(dir, "run.yaml", "plcbc train writes it first");
  const std::string config_file = require_file(dir, "config.yaml", "plcbc train writes it first");
  const std::string ckpt = require_file(dir, "checkpoint.pt", "no checkpoint");
  const std::string progress_file = require_file(dir, "progress.csv", "no progress rows");
  require_file(dir, "final_episode.csv", "plcbc train writes it when the run completes");

  FinishedRun run;
  run.dir = dir_name;
  const std::string run_text = read_file(run_file);
  YAML::Node rec;
  try {
    rec = load_yaml_bounded(run_text, run_file);
  } catch (const YAML::Exception& e) {
    throw InputError(run_file + ": not YAML: " + e.what());
  }
  if (!rec.IsMap()) throw InputError(run_file + ": not a run record (a YAML mapping)");
  TrainOptions& opts = run.options;
  opts.algo = parse_algo(run_field(rec, "algo", run_file));
  opts.seed = run_number<std::uint64_t>(rec, "seed", run_file);
  opts.env_options.mass_error = run_number<double>(rec, "mass_error", run_file);
  opts.env_options.demand_noise = run_number<double>(rec, "demand_noise", run_file);
  opts.out_dir = dir_name;
  run.env = make_env(run_field(rec, "env", run_file), opts.env_options);

  const std::string config_text = read_file(config_file);
  run.config = default_config(opts.algo);
  apply_yaml(run.config, config_text, config_file);
  validate(run.config);
  if (run.config.algo != opts.algo)
    throw InputError(config_file + ": the config is algorithm " +
                     std::string(to_string(run.config.algo)) + "'s, but " + run_file +
                     " records " + to_string(opts.algo));
  require_same(config_text, to_yaml(run.config), config_file, "its own values resolved");

  if (!needs_law(opts.algo) && !law_path.empty())
    throw InputError(law_path + ": not the run's law: " + run_file + " records algorithm " +
                     to_string(opts.algo) + ", which uses no explicit law");
  if (needs_law(opts.algo)) {
    const std::string cached = (dir / "law.json").string();
    run.law_origin = !law_path.empty() ? law_path : fs::exists(cached) ? cached : "solved";
    run.law = run.law_origin == "solved"
                  ? solve_complete_law(run.env->mpc_problem(), run.env->name())
                  : load_law(run.law_origin);
  }
  const std::string identity = run_identity(*run.env, opts, run.law);
  require_same(run_text, identity, run_file,
               "the run's env and options with the law " + run.law_origin);

  run.agent = make_agent(run.config, *run.env, run.law, opts.seed);
  run.episodes = load_run_checkpoint(ckpt, *run.agent, to_yaml(run.config), identity);
  const std::vector<ProgressRow> rows = parse_progress_csv(read_file(progress_file));
  if (static_cast<int64_t>(rows.size()) != run.episodes)
    throw InputError(progress_file + ": " + std::to_string(rows.size()) + " rows, but " + ckpt +
                     " holds " + std::to_string(run.episodes) +
                     " episodes: the run did not finish (resume it with plcbc train --resume)");
  return run;
}

}  // namespace plcbc::rl
