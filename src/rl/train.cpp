// The training loop of `plcbc train`: the caller owns the loop (agents only act and learn).
#include "rl/train.h"

#include <torch/torch.h>

#include <chrono>
#include <filesystem>
#include <sstream>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "mpqp/mpqp_solver.h"
#include "pwa/law_io.h"
#include "rl/agent.h"
#include "rl/evaluate.h"
#include "rl/tensor_net.h"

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

PwaLaw law_for_run(const Env& env, const TrainOptions& opts) {
  if (!opts.law_path.empty()) return load_law(opts.law_path);
  const std::string cached = (fs::path(opts.out_dir) / "law.json").string();
  if (fs::exists(cached)) return load_law(cached);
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

void save_checkpoint(const std::string& path, const Agent& agent, const Checkpoint& c) {
  torch::serialize::OutputArchive ar;
  save_int(ar, "format_version", 1);
  save_int(ar, "episode", c.episode);
  ar.write("seconds", torch::tensor({c.seconds}, torch::kDouble));
  save_string(ar, "progress", progress_csv(c.rows));
  torch::serialize::OutputArchive sub;
  agent.save(sub);
  ar.write("agent", sub);
  std::ostringstream bytes;
  ar.save_to(bytes);
  write_file_atomic(path, bytes.str());  // temp file + fsync + rename: never a partial file
}

Checkpoint load_checkpoint(const std::string& path, Agent& agent) {
  std::istringstream bytes(read_file(path));
  Checkpoint c;
  try {
    torch::serialize::InputArchive ar;
    ar.load_from(bytes);
    if (load_int(ar, "format_version") != 1)
      throw InputError("checkpoint '" + path + "': unknown format version");
    c.episode = load_int(ar, "episode");
    torch::Tensor secs;
    ar.read("seconds", secs);
    c.seconds = secs.item<double>();
    c.rows = parse_progress_csv(load_string(ar, "progress"));
    torch::serialize::InputArchive sub;
    ar.read("agent", sub);
    agent.load(sub);
  } catch (const c10::Error& e) {
    throw InputError("checkpoint '" + path + "' is unreadable: " + e.what_without_backtrace());
  }
  return c;
}

}  // namespace

TrainResult run_training(const Env& env, const TrainOptions& opts) {
  if (opts.episodes < 0) throw InputError("--episodes must be >= 0");
  if (opts.out_dir.empty()) throw InputError("--out is required");
  torch::set_num_threads(1);
  fs::create_directories(opts.out_dir);
  const fs::path dir(opts.out_dir);
  const std::string ckpt = checkpoint_path(opts.out_dir);
  const std::string config_file = (dir / "config.yaml").string();
  const bool have_ckpt = fs::exists(ckpt);
  if (have_ckpt && !opts.resume)
    throw InputError("'" + opts.out_dir + "' already holds a run; pass --resume or another --out");

  // Config: a resumed run uses the resolved config it was started with.
  TrainResult result;
  if (opts.resume && have_ckpt) {
    result.config = default_config(opts.algo);
    apply_yaml(result.config, read_file(config_file), config_file);
    validate(result.config);
  } else {
    result.config = resolve_config(opts);
    write_file_atomic(config_file, to_yaml(result.config));
  }
  const TrainConfig& cfg = result.config;

  std::optional<PwaLaw> law;
  if (needs_law(cfg.algo)) law = law_for_run(env, opts);
  auto agent = make_agent(cfg, env, law, opts.seed);

  Checkpoint state;
  if (opts.resume && have_ckpt) {
    state = load_checkpoint(ckpt, *agent);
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
      save_checkpoint(ckpt, *agent, state);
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
