// Point location speed: ns per query for sequential search and the BST, and the BST build
// time. Usage: pwa_locate_bench [LAW.json ...]; without arguments it solves every
// configs/*.yaml (30 s limit each; unsolved ones are skipped) and adds synthetic laws of
// ~2,000 regions in 2-D..5-D (Kuhn triangulations of a grid, regions in shuffled order).
// Prints one CSV row per law; query times (thread CPU time) are the best of 5 passes over uniform
// states.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "control/condense.h"
#include "control/problem_yaml.h"
#include "mpqp/mpqp_solver.h"
#include "pwa/bst.h"
#include "pwa/law_io.h"
#include "pwa/synthetic_laws.h"

namespace {

using plcbc::PwaLaw;

// Thread CPU time: the machine is shared, so wall time would count other processes' turns.
std::chrono::nanoseconds::rep cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<std::chrono::nanoseconds::rep>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

std::vector<double> uniform_states(const PwaLaw& law, int count, unsigned seed) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = law.nx();
  std::vector<double> xs(static_cast<std::size_t>(count) * n);
  for (int i = 0; i < count; ++i)
    for (int j = 0; j < n; ++j)
      xs[static_cast<std::size_t>(i) * n + j] =
          law.problem.theta_min(j) + u(gen) * (law.problem.theta_max(j) - law.problem.theta_min(j));
  return xs;
}

template <class F>
double best_ns_per_query(int count, F&& locate_all) {
  double best = 1e300;
  for (int pass = 0; pass < 5; ++pass) {
    const auto t0 = cpu_ns();
    locate_all();
    const double ns = static_cast<double>(cpu_ns() - t0);
    best = std::min(best, ns / count);
  }
  return best;
}

void run_case(const std::string& name, const PwaLaw& law) {
  const plcbc::BstTree tree = plcbc::build_bst(law);
  const int n = law.nx();
  const int n_bst = 200000, n_seq = 5000;
  const std::vector<double> xs = uniform_states(law, n_bst, 42);
  long sink = 0;
  const double bst_ns = best_ns_per_query(n_bst, [&] {
    for (int i = 0; i < n_bst; ++i) sink += tree.locate(&xs[static_cast<std::size_t>(i) * n]);
  });
  std::vector<Eigen::VectorXd> seq_x;
  for (int i = 0; i < n_seq; ++i)
    seq_x.push_back(Eigen::Map<const Eigen::VectorXd>(&xs[static_cast<std::size_t>(i) * n], n));
  const double seq_ns = best_ns_per_query(n_seq, [&] {
    for (const auto& x : seq_x) sink += plcbc::locate_sequential(law, x);
  });
  int mismatches = 0;
  for (const auto& x : seq_x) mismatches += tree.locate(x) != plcbc::locate_sequential(law, x);
  const plcbc::BstStats& s = tree.stats;
  std::printf("%s,%d,%zu,%.3f,%d,%zu,%.2f,%zu,%zu,%.1f,%.1f,%d\n", name.c_str(), n,
              law.regions.size(), s.build_seconds, s.depth, s.n_nodes, s.mean_leaf_size,
              s.max_leaf_size, s.n_lps, seq_ns, bst_ns, mismatches);
  if (sink == 42) std::printf("#\n");  // keeps the loops from being optimised away
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // rows appear as each case finishes
  std::printf(
      "case,nx,regions,bst_build_s,bst_depth,bst_nodes,bst_mean_leaf,bst_max_leaf,bst_lps,"
      "sequential_ns,bst_ns,mismatches\n");
  if (argc > 1) {
    for (int i = 1; i < argc; ++i) run_case(argv[i], plcbc::load_law(argv[i]));
    return 0;
  }
  std::vector<std::filesystem::path> configs;
  for (const auto& e : std::filesystem::directory_iterator(PLCBC_SOURCE_DIR "/configs"))
    if (e.path().extension() == ".yaml") configs.push_back(e.path());
  std::sort(configs.begin(), configs.end());
  for (const auto& path : configs) {
    try {
      const plcbc::MpcProblem problem = plcbc::load_problem(path.string());
      plcbc::MpqpSettings settings;
      settings.time_limit_s = 30;
      plcbc::MpqpSolution sol = plcbc::solve_mpqp(plcbc::condense(problem), settings);
      if (sol.info.status != plcbc::MpqpStatus::Solved) {
        std::printf("# %s: %s, skipped\n", path.filename().c_str(),
                    plcbc::to_string(sol.info.status));
        continue;
      }
      run_case(path.stem().string(), PwaLaw{problem, std::move(sol.regions), sol.info});
    } catch (const std::exception& e) {
      std::printf("# %s: %s\n", path.filename().c_str(), e.what());
    }
  }
  run_case("kuhn2d_32", plcbc::synthetic::kuhn_law(2, 32));
  run_case("kuhn3d_7", plcbc::synthetic::kuhn_law(3, 7));
  run_case("kuhn4d_3", plcbc::synthetic::kuhn_law(4, 3));
  run_case("kuhn5d_2", plcbc::synthetic::kuhn_law(5, 2));
  return 0;
}
