// The training loop of `plcbc train`: the caller owns the loop (agents only act and learn).
#include "rl/train.h"

#include <torch/torch.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/run_lock.h"
#include "common/yaml_keys.h"
#include "mpqp/mpqp_solver.h"
#include "pwa/law_identity.h"
#include "pwa/law_io.h"
#include "rl/agent.h"
#include "rl/nn.h"
#include "rl/checkpoint_file.h"
#include "rl/evaluate.h"
#include "rl/archive.h"

namespace fs = std::filesystem;

namespace plcbc::rl {

std::string checkpoint_path(const std::string& out_dir) {
  return (fs::path(out_dir) / "checkpoint.pt").string();
}

TrainConfig resolve_config(const TrainOptions& opts) {
  TrainConfig cfg = default_config(opts.algo);
  for (const auto& f : opts.config_files) apply_yaml(cfg, read_file(f), f);
  validate(cfg);
  return cfg;
}

namespace {

PwaLaw load_env_law(const std::string& path, const Env& env, const TrainOptions& opts) {
  PwaLaw law = load_law(path);
  const std::string field =
      first_problem_difference(law.problem.require_mpc(path + ": training"), env.mpc_problem());
  if (!field.empty() && !opts.allow_foreign_law)
    throw InputError(path + ": field 'problem." + field + "' differs from the " + env.name() +
                     " environment's MPC problem: the law is another problem's (pass "
                     "--allow-foreign-law to train with it anyway)");
  return law;
}

}  // namespace

PwaLaw law_for_run(const Env& env, const TrainOptions& opts) {
  if (!opts.law_path.empty()) return load_env_law(opts.law_path, env, opts);
  const std::string cached = (fs::path(opts.out_dir) / "law.json").string();
  if (fs::exists(cached)) return load_env_law(cached, env, opts);
  PwaLaw law = solve_complete_law(env.mpc_problem(), env.name());
  save_law(law, cached);
  return law;
}

namespace {

struct Checkpoint {
  int64_t episode = 0;
  double seconds = 0.0;
  std::vector<ProgressRow> rows;
};

}  // namespace

std::string run_identity(const Env& env, const TrainOptions& opts,
                         const std::optional<PwaLaw>& law) {
  std::ostringstream s;
  s << "# written by plcbc train; --resume must give the same values\n"
    << "env: " << env.name() << "\nalgo: " << to_string(opts.algo) << "\nseed: " << opts.seed
    << "\nmass_error: " << opts.env_options.mass_error
    << "\ndemand_noise: " << opts.env_options.demand_noise << "\n";
  if (law)
    s << "law_regions: " << law->regions.size() << "\nlaw_content: " << law_content_hex(*law)
      << "\n";
  return s.str();
}

void require_same(const std::string& stored, const std::string& now,
                  const std::string& stored_origin, const std::string& now_what) {
  const FieldDifference d = first_difference(stored, now);
  if (d.any())
    throw InputError(stored_origin + ": field '" + d.field + "' is " + d.first +
                     " in the run, but " + d.second + " from " + now_what +
                     " (resume with the options and config the run was started with)");
}

namespace {

void save_checkpoint(const std::string& path, const Agent& agent, const Checkpoint& c,
                     const std::string& config, const std::string& identity) {
  torch::serialize::OutputArchive ar;
  save_int(ar, "format_version", 3);
  save_int(ar, "episode", c.episode);
  ar.write("seconds", torch::tensor({c.seconds}, torch::kDouble));
  save_string(ar, "progress", progress_csv(c.rows));
  save_string(ar, "config", config);
  save_string(ar, "run", identity);
  torch::serialize::OutputArchive sub;
  agent.save(sub);
  ar.write("agent", sub);
  std::ostringstream bytes;
  ar.save_to(bytes);
  write_checkpoint_file(path, bytes.str());  // header + CRC-32, temp file + fsync + rename
}

/// Loads and checks a checkpoint: its checksum, its config and identity against the run's,
/// its counters against its progress rows; the agent checks its own sizes and indices.
Checkpoint load_checkpoint(const std::string& path, Agent& agent, const std::string& config,
                           const std::string& identity) {
  std::istringstream bytes(read_checkpoint_file(path));
  Checkpoint c;
  try {
    torch::serialize::InputArchive ar;
    ar.load_from(bytes);
    if (load_int(ar, "format_version") != 3) throw InputError("unknown format version");
    require_same(load_string(ar, "config"), config, "its config", "the run's config.yaml");
    require_same(load_string(ar, "run"), identity, "its run record", "the run's run.yaml");
    c.episode = load_int(ar, "episode");
    torch::Tensor secs;
    ar.read("seconds", secs);
    c.seconds = secs.item<double>();
    c.rows = parse_progress_csv(load_string(ar, "progress"));
    if (c.episode < 0 || c.episode != static_cast<int64_t>(c.rows.size()))
      throw InputError("episode counter " + std::to_string(c.episode) + " but " +
                       std::to_string(c.rows.size()) + " progress rows");
    for (std::size_t i = 0; i < c.rows.size(); ++i)
      if (c.rows[i].episode != static_cast<int64_t>(i))
        throw InputError("progress row " + std::to_string(i) + " is numbered episode " +
                         std::to_string(c.rows[i].episode));
    if (!std::isfinite(c.seconds) || c.seconds < 0)
      throw InputError("elapsed seconds " + std::to_string(c.seconds) + " is not a duration");
    torch::serialize::InputArchive sub;
    ar.read("agent", sub);
    agent.load(sub);
  } catch (const c10::Error& e) {
    throw InputError("checkpoint '" + path + "' is unreadable: " + e.what_without_backtrace());
  } catch (const InputError& e) {
    std::string what = e.what();
    if (what.rfind("checkpoint: ", 0) == 0) what.erase(0, 12);  // the agents' own prefix
    throw InputError("checkpoint '" + path + "': " + what);
  }
  return c;
}

}  // namespace

int64_t load_run_checkpoint(const std::string& path, Agent& agent, const std::string& config,
                            const std::string& identity) {
  return load_checkpoint(path, agent, config, identity).episode;
}

TrainResult run_training(const Env& env, const TrainOptions& opts) {
  if (opts.episodes < 0) throw InputError("--episodes must be >= 0");
  if (opts.out_dir.empty()) throw InputError("--out is required");
  torch::set_num_threads(1);
  nn::set_blas_threads(1);
  const DirLock lock(opts.out_dir, "train");  // one process per run directory, held to the end
  const fs::path dir(opts.out_dir);
  const std::string ckpt = checkpoint_path(opts.out_dir);
  const std::string config_file = (dir / "config.yaml").string();
  const std::string run_file = (dir / "run.yaml").string();
  const bool have_ckpt = fs::exists(ckpt);
  const bool have_run = have_ckpt || fs::exists(run_file);
  if (have_run && !opts.resume)
    throw InputError("'" + opts.out_dir + "' already holds a run; pass --resume or another --out");

  // Config and identity: a resumed run must be resolved to exactly what it was started with.
  TrainResult result;
  result.config = resolve_config(opts);
  const TrainConfig& cfg = result.config;
  const std::string config_text = to_yaml(cfg);
  if (have_run)
    require_same(read_file(config_file), config_text, config_file,
                 "the defaults and --config files of this command");
  else
    write_file_atomic(config_file, config_text);

  std::optional<PwaLaw> law;
  if (needs_law(cfg.algo)) law = law_for_run(env, opts);
  const std::string identity = run_identity(env, opts, law);
  if (have_run)
    require_same(read_file(run_file), identity, run_file, "this command");
  else
    write_file_atomic(run_file, identity);
  auto agent = make_agent(cfg, env, law, opts.seed);

  Checkpoint state;
  if (have_ckpt) {
    state = load_checkpoint(ckpt, *agent, config_text, identity);
    if (state.episode > opts.episodes)
      throw InputError("--episodes " + std::to_string(opts.episodes) + " is fewer than the " +
                       std::to_string(state.episode) + " episodes '" + opts.out_dir +
                       "' has done; give --episodes >= " + std::to_string(state.episode));
    // DPPO updates once per iteration of ppo.workers episodes; a run whose budget ended inside
    // an iteration updated on fewer rollouts than an uninterrupted longer run does, so it cannot
    // be extended exactly. (Checkpoints before a run's end always fall between iterations.)
    if (cfg.algo == Algo::Dppo && state.episode < opts.episodes &&
        state.episode % cfg.ppo.workers != 0)
      throw InputError("'" + opts.out_dir + "' is a DPPO run that ended after " +
                       std::to_string(state.episode) + " episodes, inside an iteration of " +
                       "ppo.workers = " + std::to_string(cfg.ppo.workers) +
                       " episodes: extended to --episodes " + std::to_string(opts.episodes) +
                       " it would differ from an uninterrupted run; start a new run (a DPPO "
                       "budget that is a multiple of ppo.workers can be extended)");
    result.resumed = true;
    result.resumed_from = state.episode;
  } else {
    agent->prepare(env);
  }
  auto& rows = state.rows;
  rows.resize(static_cast<std::size_t>(state.episode));  // drop rows after the checkpoint
  write_file_atomic((dir / "progress.csv").string(), progress_csv(rows));

  const auto t0 = std::chrono::steady_clock::now();
  // Seconds of the run so far: those of the checkpoint resumed from, plus this invocation's.
  // (state.seconds is overwritten at every checkpoint, so it must not be the base.)
  const double seconds_before = state.seconds;
  auto elapsed = [&] {
    return seconds_before +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  const ProgressDisplay display = make_display(opts.show_progress, opts.episodes);
  std::optional<double> last_eval;
  for (const auto& r : rows)
    if (r.eval_return) last_eval = r.eval_return;
  int64_t episode = state.episode, run_here = 0;
  while (episode < opts.episodes) {
    // Evaluation of the current policy, due before episodes 0, E, 2E, ... (for DPPO, whose
    // iterations span several episodes, at the first episode of an iteration reaching one).
    const int64_t batch =
        cfg.algo == Algo::Dppo ? std::min<int64_t>(cfg.ppo.workers, opts.episodes - episode) : 1;
    const bool eval_due = (episode + batch - 1) / cfg.eval_every * cfg.eval_every >= episode;
    std::optional<EvalResult> ev;
    if (eval_due) ev = evaluate(*agent, env, cfg);

    const auto stats = agent->train(env, episode, opts.episodes - episode);
    for (std::size_t i = 0; i < stats.size(); ++i) {
      ProgressRow r;
      r.episode = episode;
      r.steps = stats[i].steps;
      r.ret = stats[i].ret;
      r.violations = stats[i].violations;
      r.interventions = stats[i].interventions;
      r.outside = stats[i].outside;
      r.violations_infeasible = stats[i].violations_infeasible;
      r.updates = agent->updates();
      r.seconds = elapsed();
      if (i == 0 && ev) {
        r.eval_return = ev->mean_return;
        r.eval_violations = ev->mean_violations;
        last_eval = ev->mean_return;
      }
      rows.push_back(r);
      show(display, r, last_eval);
      ++episode;
      ++run_here;
    }
    write_file_atomic((dir / "progress.csv").string(), progress_csv(rows));
    if (opts.crash_after >= 0 && run_here >= opts.crash_after) {
      finish(display);
      result.rows = rows;
      return result;  // as if killed: no final checkpoint
    }
    const int64_t first = episode - static_cast<int64_t>(stats.size());
    const bool ckpt_due =
        episode / cfg.checkpoint_every > first / cfg.checkpoint_every || episode == opts.episodes;
    if (ckpt_due) {
      state.episode = episode;
      state.seconds = elapsed();
      save_checkpoint(ckpt, *agent, state, config_text, identity);
    }
  }
  finish(display);
  // The trained policy's first evaluation episode, step by step (Fig. 6 plots its traffic
  // occupancy); rewritten on every completed invocation, so a resumed run ends with it too.
  const RolloutResult last = evaluation_episode(*agent, env, cfg.eval_seed);
  write_file_atomic((dir / "final_episode.csv").string(), rollout_csv(env, last));
  result.rows = rows;
  return result;
}

}  // namespace plcbc::rl
