// plcbc solve PROBLEM.yaml -o LAW.json [--algorithm A] [--threads T] [--time-limit S] [--region-limit R] [--json] [--allow-incomplete]
// Under mpirun (a build with MPI, apps/mpi_launch.h) on the ranks together: rank 0 reads the
// problem and broadcasts it, writes the law and prints.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "apps/cli_limits.h"
#include "apps/command.h"
#include "apps/mpi_launch.h"
#include "apps/progress.h"
#include "common/errors.h"
#include "common/output_path.h"
#include "common/peak_rss.h"
#include "common/tolerances.h"
#include "control/problem_file.h"
#include "mpqp/mpqp_solver.h"
#include "mpqp/rank_group.h"
#include "mpqp/rank_messages.h"
#include "pwa/law_io.h"
#include "pwa/report_json.h"

namespace {

struct SolveArgs {
  std::string problem, out;
  plcbc::MpqpSettings settings;
  bool algorithm_given = false;  // --algorithm on the command line
  bool json = false;
  bool allow_incomplete = false;
  plcbc::cli::ProgressFlags progress;
};

using Clock = std::chrono::steady_clock;

/// --time-limit is a deadline for the whole command. The solver stops itself between region
/// batches; set-up steps it cannot interrupt (condensing, the first LPs and the first region
/// of a long horizon) are covered by this watchdog, which ends the process with status 3 one
/// second after the deadline. Nothing has been written then, so nothing is lost. Disarmed
/// (by destruction) as soon as the solver returns, before the law is written.
class Watchdog {
 public:
  Watchdog(const std::string& problem, double seconds)
      : thread_([this, problem, seconds] {
          std::unique_lock<std::mutex> lock(mutex_);
          if (cv_.wait_for(lock, std::chrono::duration<double>(seconds + 1.0),
                           [this] { return done_; }))
            return;
          std::cerr << "error: " << problem << ": stopped at the time limit (" << seconds
                    << " s) during set-up; no law written (raise --time-limit)\n";
          std::_Exit(3);
        }) {}
  ~Watchdog() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    cv_.notify_one();
    thread_.join();
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool done_ = false;
  std::thread thread_;
};

// Under mpirun, rank 0's last word when the launcher ends the run before the law is written:
// when a rank dies, mpirun sends the others SIGTERM (then SIGKILL). The law is written by rank 0
// alone, after every rank has finished, so nothing partial is left.
std::string g_terminated_message;
volatile std::sig_atomic_t g_law_written = 0;

extern "C" void say_terminated(int) {
  if (!g_law_written) {
    const std::string& m = g_terminated_message;
    const ssize_t n = ::write(STDERR_FILENO, m.data(), m.size());
    (void)n;
  }
  ::_exit(128 + SIGTERM);
}

void report_termination(const std::string& problem, int ranks) {
  g_terminated_message = "error: " + problem + ": rank 0 of " + std::to_string(ranks) +
                         " ended by mpirun (SIGTERM: a rank failed or the run was stopped) "
                         "before the law was complete; no law written\n";
  std::signal(SIGTERM, say_terminated);
}

// On ranks: rank 0 checks the output, reads the problem and broadcasts it condensed; the
// others receive it. Returns false on the ranks other than 0 when rank 0 failed (it throws
// and reports; they end quietly, the run's exit status is rank 0's).
bool load_on_ranks(const SolveArgs& a, const plcbc::RankGroup& ranks,
                   plcbc::ParametricProblem& problem, plcbc::MpQp& qp) {
  std::string bytes;  // the condensed problem; empty: rank 0 failed
  std::exception_ptr failure;
  if (ranks.rank() == 0) {
    try {
      plcbc::require_distinct(a.out, a.problem, "the problem file");
      plcbc::output_target(a.out);
      problem = plcbc::load_problem_file(a.problem);
      qp = problem.mpqp();
      bytes = plcbc::write_mpqp(qp);
    } catch (...) {
      failure = std::current_exception();
    }
  }
  ranks.broadcast(bytes);
  if (failure) std::rethrow_exception(failure);
  if (bytes.empty()) return false;
  if (ranks.rank() != 0) {
    try {
      qp = plcbc::read_mpqp(bytes);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: rank %d: %s\n", ranks.rank(), e.what());
      plcbc::cli::abort_ranks(1);  // rank 0 is already in the solve
    }
  }
  return true;
}

void run_solve(const SolveArgs& a) {
  const Clock::time_point t0 = Clock::now();
  const plcbc::RankGroup* ranks = plcbc::cli::rank_group();
  const bool root = !ranks || ranks->rank() == 0;
  if (!ranks) {
    plcbc::require_distinct(a.out, a.problem, "the problem file");
    plcbc::output_target(a.out);  // refuse a device, FIFO or directory before solving
  }
  plcbc::MpqpSettings base = a.settings;
  if (ranks && ranks->size() > 1) {
    // Only the combinatorial explorer splits over ranks; it finds the same region set.
    if (a.algorithm_given && base.algorithm != plcbc::MpqpAlgorithm::Combinatorial)
      throw plcbc::InputError(std::string("--algorithm ") + plcbc::to_string(base.algorithm) +
                              " runs in one process; under mpirun only 'combinatorial' (the "
                              "default there) splits over the ranks");
    base.algorithm = plcbc::MpqpAlgorithm::Combinatorial;
    base.ranks = ranks;
    if (root) report_termination(a.problem, ranks->size());
  }
  plcbc::MpqpSolution sol;
  plcbc::ParametricProblem problem;
  {
    const Watchdog watchdog(a.problem, a.settings.time_limit_s);
    plcbc::MpQp qp;
    if (ranks) {
      if (!load_on_ranks(a, *ranks, problem, qp)) return;
    } else {
      problem = plcbc::load_problem_file(a.problem);
      qp = problem.mpqp();
    }
    plcbc::MpqpSettings settings = base;  // the solver's limit counts from the command's start
    settings.time_limit_s -= std::chrono::duration<double>(Clock::now() - t0).count();
    plcbc::cli::Progress progress(a.progress);
    if (progress.enabled())
      settings.on_level = [&progress](std::size_t regions, double seconds) {
        progress.update("solve: " + std::to_string(regions) + " regions, " +
                        std::to_string(std::lround(regions / std::max(seconds, 1e-9))) +
                        " regions/s, " + plcbc::cli::format_duration(seconds));
      };
    if (!ranks) {
      sol = plcbc::solve_mpqp(qp, settings);
    } else {
      // A failure on one rank leaves the others waiting in the solve: it ends them all.
      try {
        sol = plcbc::solve_mpqp(qp, settings);
      } catch (const std::exception& e) {
        // stderr itself: the other ranks' std::cerr is silent (apps/mpi_launch.h).
        std::fprintf(stderr, "error: %s: rank %d of %d: %s; no law written\n", a.problem.c_str(),
                     ranks->rank(), ranks->size(), e.what());
        plcbc::cli::abort_ranks(1);
      }
      if (ranks->size() == 1) {
        sol.info.regions_per_rank = {sol.regions.size()};
        sol.info.peak_rss_mb_per_rank = {plcbc::peak_rss_mb()};
      }
    }
  }
  if (!root) return;  // rank 0 has the law; the exit status is decided there
  plcbc::PwaLaw law{problem, std::move(sol.regions), sol.info};
  plcbc::confirm_fine_law(law, a.settings.threads);
  const plcbc::MpqpInfo& info = law.info;
  switch (info.status) {
    case plcbc::MpqpStatus::Solved:
      break;
    case plcbc::MpqpStatus::Incomplete:
      std::cerr << (a.allow_incomplete ? "warning: " : "error: ") << a.problem
                << ": the law is incomplete: ";
      if (info.kkt_failed_regions > 0) {
        std::cerr << info.kkt_failed_regions << " of " << info.n_regions
                  << " regions fail the KKT certificate (";
        if (info.min_normalised_radius < plcbc::tol::kFineRegionRadius)
          std::cerr << "the smallest region's radius is " << info.min_normalised_radius
                    << " of the normalised parameter box, below tol::kFineRegionRadius = "
                    << plcbc::tol::kFineRegionRadius
                    << ": finer than the solver resolves in double; narrow 'parameter_box'";
        else
          std::cerr << "a constraint's right-hand side reaches " << info.max_normalised_rhs
                    << " in the solver's normalised form, above tol::kLargeRowRhs = "
                    << plcbc::tol::kLargeRowRhs
                    << ": the problem is badly scaled for double (e.g. a tiny B against wide "
                       "input bounds); rescale its units";
        std::cerr << "); ";
      }
      std::cerr << info.facets_uncovered << " of " << info.facets
                << " facets lead to no region of the law (" << info.facets_qp_failed
                << " where the QP failed); candidates discarded: " << info.n_dependent
                << " dependent, " << info.n_lower_dimensional << " lower-dimensional, "
                << info.n_empty << " empty"
                << (a.allow_incomplete ? "; writing it as 'incomplete'\n"
                                       : "; no law written (--allow-incomplete writes it)\n");
      if (!a.allow_incomplete) {
        if (a.json) std::cout << plcbc::solve_info_json(problem.name(), info).dump() << "\n";
        plcbc::cli::set_exit_status(3);
        return;
      }
      break;
    case plcbc::MpqpStatus::EmptyParameterSet:
    case plcbc::MpqpStatus::Infeasible:
      // A general mpQP may be explored on any box: the answer "infeasible on all of it" is a
      // law (of no regions). An MPC problem's box is its states' box: there it is bad input.
      if (problem.mpc())
        throw plcbc::InputError(a.problem +
                                ": the MPC problem has no feasible point in the parameter box");
      std::cerr << "warning: " << a.problem << ": the QP is infeasible on the whole parameter box"
                << " (status " << plcbc::to_string(info.status)
                << "); writing a law of 0 regions\n";
      break;
    case plcbc::MpqpStatus::TimeLimit:
    case plcbc::MpqpStatus::RegionLimit:
      std::cerr << "error: " << a.problem << ": stopped at the "
                << (info.status == plcbc::MpqpStatus::TimeLimit ? "time" : "region")
                << " limit after " << info.n_regions << " regions and " << info.solve_time_s
                << " s; no law written (raise --time-limit / --region-limit)\n";
      plcbc::cli::set_exit_status(3);
      return;
  }
  plcbc::save_law(law, a.out);
  g_law_written = 1;
  if (!law.info.peak_rss_mb_per_rank.empty())  // rank 0's peak includes writing the law
    law.info.peak_rss_mb_per_rank[0] = plcbc::peak_rss_mb();
  if (a.json) {
    std::cout << plcbc::solve_info_json(problem.name(), info, a.out).dump() << "\n";
  } else {
    std::cout << problem.name() << ": " << info.n_regions << " regions in " << info.solve_time_s
              << " s (" << plcbc::to_string(info.algorithm) << ", " << info.n_explored
              << " active sets explored, " << info.n_lps << " LPs, " << info.n_ldps << " LDPs, "
              << info.threads << " threads; " << info.facets_crossed << " facets crossed, "
              << info.facets_infeasible + info.facets_box << " on the border, "
              << info.facets_uncovered << " uncovered) -> " << a.out << "\n";
  }
}

plcbc::cli::Registrar reg([](CLI::App& root) {
  auto args = std::make_shared<SolveArgs>();
  CLI::App* s =
      root.add_subcommand("solve", "Solve an MPC or general mpQP problem file explicitly");
  s->add_option("problem", args->problem, "Problem file (YAML; kind: mpc, the default, or mpqp)")
      ->required();
  s->add_option("-o,--output", args->out,
                 "Law file to write (atomic; binary if it ends in .bin, else JSON)")
      ->required();
  const std::map<std::string, plcbc::MpqpAlgorithm> algorithms = {
      {"combinatorial", plcbc::MpqpAlgorithm::Combinatorial},
      {"facet_ldp", plcbc::MpqpAlgorithm::FacetLdp},
      {"reference", plcbc::MpqpAlgorithm::Reference}};
  CLI::Option* algorithm =
      s->add_option("--algorithm", args->settings.algorithm,
                    "Explorer: facet_ldp, combinatorial or reference (docs/mpqp.md; default " +
                        std::string(plcbc::to_string(plcbc::MpqpSettings{}.algorithm)) +
                        ", under mpirun combinatorial)")
          ->transform(CLI::CheckedTransformer(algorithms));
  s->add_option("--threads", args->settings.threads, "Worker threads (0 = all cores)")
      ->check(CLI::Range(0, 1024));
  s->add_option("--time-limit", args->settings.time_limit_s,
                "Seconds for the whole command, set-up included, before giving up (default 600)")
      ->check(plcbc::cli::positive_at_most(plcbc::cli::kMaxTimeLimitSeconds));
  s->add_option("--region-limit", args->settings.region_limit, "Regions before giving up")
      ->check(CLI::Range(std::size_t{1}, std::size_t{100'000'000}));
  s->add_flag("--json", args->json, "Print the summary as one JSON object");
  plcbc::cli::add_progress_flags(s, args->progress);
  s->add_flag("--allow-incomplete", args->allow_incomplete,
              "Write the law even if some facets lead to no region (status 'incomplete'; "
              "otherwise exit 3 and no law)");
  s->callback([args, algorithm] {
    args->algorithm_given = algorithm->count() > 0;
    run_solve(*args);
  });
});

}  // namespace
