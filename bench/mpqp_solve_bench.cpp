// Explicit mpQP solve time (best of N) and region count for the shipped configs/*.yaml.
// Prints one CSV row per case. Usage: mpqp_solve_bench [threads=1] [repeats=3] [config...]
// best_cpu_s is the process CPU time of the best run (all threads): on a shared machine it is
// the figure to compare with the one-core target (mass_spring_2m_n4: ~2,300 regions
// in under 7 s).
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "control/condense.h"
#include "control/problem_yaml.h"
#include "mpqp/mpqp_solver.h"

namespace {
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
}  // namespace

int main(int argc, char** argv) {
  const int threads = argc > 1 ? std::atoi(argv[1]) : 1;
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 3;
  std::vector<std::string> configs;
  for (int i = 3; i < argc; ++i) configs.emplace_back(argv[i]);
  if (configs.empty()) {
    // The default cases; the quadcopter (several thousand regions in 12-D) is opt-in by name.
    for (const char* name : {"double_integrator_n5", "double_integrator_n10",
                             "double_integrator_n15", "mass_spring_2m_n4", "mass_spring_2m_n5"}) {
      const std::string path = std::string(PLCBC_SOURCE_DIR) + "/configs/" + name + ".yaml";
      if (std::filesystem::exists(path)) configs.push_back(path);
    }
  }
  std::printf(
      "case,nx,nu,horizon,n_vars,n_constraints,threads,status,regions,lps,explored,"
      "dependent,lower_dimensional,facets,facets_uncovered,best_time_s,best_cpu_s\n");
  for (const std::string& path : configs) {
    try {
      const plcbc::MpQp qp = plcbc::condense(plcbc::load_problem(path));
      plcbc::MpqpSettings settings;
      settings.threads = threads;
      double best = 1e300, best_cpu = 1e300;
      plcbc::MpqpInfo info;
      for (int r = 0; r < repeats; ++r) {
        const double cpu0 = cpu_seconds();
        const plcbc::MpqpSolution sol = plcbc::solve_mpqp(qp, settings);
        best_cpu = std::min(best_cpu, cpu_seconds() - cpu0);
        best = std::min(best, sol.info.solve_time_s);
        info = sol.info;
      }
      std::printf("%s,%d,%d,%d,%d,%d,%d,%s,%zu,%zu,%zu,%zu,%zu,%zu,%zu,%.6f,%.6f\n",
                  std::filesystem::path(path).stem().c_str(), qp.nx, qp.nu, qp.horizon, qp.n_vars(),
                  qp.n_constraints(), info.threads, plcbc::to_string(info.status), info.n_regions,
                  info.n_lps, info.n_explored, info.n_dependent, info.n_lower_dimensional,
                  info.facets, info.facets_uncovered, best, best_cpu);
      std::fflush(stdout);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", path.c_str(), e.what());
      return 1;
    }
  }
  return 0;
}
