// plcbc reproduce pendulum|quadcopter|quadcopter-mass-error|traffic|traffic-sumo|all --seeds K --out DIR
#include <sched.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "apps/command.h"
#include "apps/mpi_launch.h"
#include "apps/progress.h"
#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/run_lock.h"
#include "experiments/report.h"
#include "experiments/run_queue.h"
#include "experiments/study.h"
#include "experiments/study_laws.h"

namespace {

struct ReproduceArgs {
  std::string experiment, out;
  int seeds = 5, episodes = 0, jobs = 0;
  bool json = false;
  plcbc::cli::ProgressFlags progress;
};

// The cores this process may run on (mpirun binds each rank to its own by default).
int usable_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

nlohmann::json mean_ci_json(const plcbc::exp::MeanCi& m) {
  return {{"mean", m.mean}, {"half_width", m.half_width}, {"n", m.n}};
}

// One study's figures and verdicts, as --json prints them.
nlohmann::json study_json(const plcbc::exp::StudyResult& r) {
  nlohmann::json series = nlohmann::json::array(), claims = nlohmann::json::array();
  for (const auto& st : r.stats)
    series.push_back({{"series", st.series},
                      {"seeds", st.seeds},
                      {"first_eval", mean_ci_json(st.first_eval)},
                      {"last_eval", mean_ci_json(st.last_eval)},
                      {"final_return", mean_ci_json(st.final_return)},
                      {"episodes_to_threshold", mean_ci_json(st.episodes_to_threshold)},
                      {"seeds_reaching", st.seeds_reaching},
                      {"violations", mean_ci_json(st.violations)}});
  for (const auto& c : r.claims)
    claims.push_back({{"claim", c.claim}, {"verdict", c.verdict}, {"evidence", c.evidence}});
  return {{"title", r.spec.title}, {"threshold", r.threshold}, {"series", series},
          {"claims", claims}, {"figures", r.figures},
          {"partial_runs", r.partial_runs}};
}

void run_reproduce(const ReproduceArgs& a, const std::string& command_line) {
  namespace fs = std::filesystem;
  using namespace plcbc::exp;
  // Under mpirun, rank 0 runs the queue below and every other rank runs what it hands out;
  // they take nothing from the command line but the run each is handed.
  const std::unique_ptr<QueueLink> link = plcbc::cli::queue_link();
  if (link && link->rank() != 0) {
    const int signal = serve_runs(*link, self_executable());
    if (signal != 0) plcbc::cli::set_exit_status(128 + signal);
    return;
  }
  std::optional<RankRunners> ranks;  // stops the other ranks however this ends
  if (link) ranks.emplace(*link);
  if (ranks && a.jobs > 1)
    throw plcbc::InputError("--jobs " + std::to_string(a.jobs) +
                            ": under mpirun every rank runs one run at a time; start more ranks "
                            "(mpirun -np K) to run more at once");
  const std::vector<StudySpec> studies = make_studies(a.experiment, a.seeds, a.episodes);
  const plcbc::DirLock lock(a.out, "reproduce");  // one reproduce per DIR (runs lock their own)
  const std::string runs_dir = (fs::path(a.out) / "runs").string();
  std::vector<RunSpec> runs;  // studies share runs (quadcopter eps 0): each runs once
  for (const auto& s : studies) {
    for (const auto& r : s.runs) {
      bool dup = false;
      for (const auto& q : runs) dup = dup || q.dir_name() == r.dir_name();
      if (!dup) runs.push_back(r);
    }
  }
  const int cores = usable_cores();
  const int jobs = ranks ? 1 : a.jobs > 0 ? a.jobs : cores;  // runs of this process at a time
  const std::vector<std::string> extended = reconcile_budgets(runs, runs_dir);
  prepare_laws(runs, a.out, ranks ? cores : jobs);  // the other ranks wait meanwhile
  if (!a.json)
    for (const auto& r : extended)
      std::cout << "run " << r << " is done with fewer episodes than the study's; resuming it"
                << std::endl;
  if (!a.json)
    std::cout << "reproduce " << a.experiment << ": " << runs.size() << " runs, "
              << (ranks ? std::to_string(ranks->ranks()) + " at a time (one on each rank)"
                        : std::to_string(jobs) + " at a time")
              << ", in " << runs_dir << std::endl;
  plcbc::cli::Progress progress(a.progress);
  const auto start = std::chrono::steady_clock::now();
  const QueueResult q = run_all(
      runs, runs_dir, self_executable(), jobs,
      [&](const std::string& name, bool ok, std::size_t ended, std::size_t total) {
        progress.clear();
        if (!a.json)
          std::cout << "[" << ended << "/" << total << "] " << name
                    << (ok ? " done" : " FAILED (see " + runs_dir + "/" + name + "/train.log)")
                    << std::endl;
        progress.update_count("reproduce", ended, total, "runs done", start);
      },
      ranks ? &*ranks : nullptr);
  progress.clear();
  if (!a.json)
    std::cout << q.finished << " runs finished, " << q.skipped << " already done, "
              << q.failed.size() << " failed" << std::endl;
  if (q.stopped_by_signal != 0) {
    std::cerr << "reproduce: stopped by " << (q.stopped_by_signal == SIGINT ? "SIGINT" : "SIGTERM")
              << (q.signalled_rank > 0 ? " on rank " + std::to_string(q.signalled_rank) : "")
              << "; " << q.stopped.size()
              << " running train processes were stopped (their last checkpoints are kept); run "
                 "the same command again to resume\n";
    plcbc::cli::set_exit_status(128 + q.stopped_by_signal);
    return;
  }

  std::vector<StudyResult> results;
  for (const auto& s : studies) {
    results.push_back(analyse_study(s, a.out, runs_dir, PLCBC_SOURCE_DIR));
    const StudyResult& r = results.back();
    if (a.json) continue;
    std::cout << "\n" << r.spec.title << "\n";
    std::printf("  %-12s %5s %18s %18s %18s %14s %10s\n", "series", "seeds", "eval before",
                "eval last", "final return", "ep to thresh", "violations");
    for (const auto& st : r.stats) {
      std::printf(
          "  %-12s %5d %10.1f ± %-5.1f %10.1f ± %-5.1f %10.1f ± %-5.1f %7.1f (%d/%d) %10.1f\n",
          st.series.c_str(), st.seeds, st.first_eval.mean, st.first_eval.half_width,
          st.last_eval.mean, st.last_eval.half_width, st.final_return.mean,
          st.final_return.half_width, st.episodes_to_threshold.mean, st.seeds_reaching, st.seeds,
          st.violations.mean);
    }
    for (const auto& f : r.figures)
      std::cout << "  figure: " << (fs::path(a.out) / f).string() << "\n";
  }
  write_report(results, a.out, command_line);
  const std::string report = (fs::path(a.out) / "REPORT.md").string();
  if (a.json) {
    nlohmann::json studies_json = nlohmann::json::array();
    for (const auto& r : results) studies_json.push_back(study_json(r));
    std::cout << nlohmann::json{{"experiment", a.experiment}, {"runs", runs.size()},
                                {"finished", q.finished}, {"already_done", q.skipped},
                                {"failed", q.failed}, {"report", report},
                                {"studies", studies_json}}
                     .dump()
              << std::endl;
  } else {
    std::cout << "\nreport: " << report << std::endl;
  }
  if (!q.failed.empty()) {
    // One write per line: under mpirun stderr and stdout are forwarded apart, and a line
    // written in pieces can be split by the other stream.
    for (const auto& f : q.failed) std::cerr << ("failed run: " + f + "\n");
    plcbc::cli::set_exit_status(1);
  }
}

plcbc::cli::Registrar reg([](CLI::App& root) {
  auto args = std::make_shared<ReproduceArgs>();
  CLI::App* s = root.add_subcommand("reproduce", "Run the paper's experiments and report");
  s->add_option("experiment", args->experiment,
                "pendulum | pendulum-ablation | quadcopter | quadcopter-ablation | quadcopter-mass-error | traffic | traffic-sumo | all")
      ->required();
  s->add_option("--seeds", args->seeds, "Seeds per learner (default 5)")
      ->check(CLI::Range(1, 1000));
  s->add_option("--episodes", args->episodes, "Override the paper's episode count M")
      ->check(CLI::Range(1, 1'000'000));
  s->add_option("--jobs", args->jobs,
                "Runs in parallel (default: all cores; under mpirun one on each rank)")
      ->check(CLI::Range(1, 1024));
  s->add_option("--out", args->out, "Output directory")->required();
  s->add_flag("--json", args->json,
              "Print one JSON object at the end (runs, each study's series and verdicts) instead "
              "of the tables");
  plcbc::cli::add_progress_flags(s, args->progress);
  s->callback([args] {
    std::string cl = "plcbc reproduce " + args->experiment + " --seeds " +
                     std::to_string(args->seeds) + " --out " + args->out;
    if (args->episodes > 0) cl += " --episodes " + std::to_string(args->episodes);
    run_reproduce(*args, cl);
  });
});

}  // namespace
