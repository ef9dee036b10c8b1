// Explicit mpQP solve time (best of N) and region count for the shipped configs/*.yaml.
// Prints one CSV row per case and algorithm.
// Usage: mpqp_solve_bench [threads=1] [repeats=3] [--algorithm=NAME] [config...]
// NAME: combinatorial, facet_ldp or reference; without it all three run in that order.
// peak_rss_mb is the process's peak so far (it never decreases): for one algorithm's own peak
// run it alone with --algorithm. sets_hash is a hash of the sorted list of active sets: equal
// hashes across algorithms and thread counts mean the same region set (up to a collision).
// best_cpu_s is the process CPU time of the best run (all threads): on a shared machine it is
// the figure to compare with the one-core target (mass_spring_2m_n4: ~2,300 regions
// in under 7 s).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/cpu_time.h"
#include "common/peak_rss.h"
#include "control/condense.h"
#include "control/problem_yaml.h"
#include "mpqp/mpqp_solver.h"
#include "mpqp/sets_hash.h"

namespace {
double cpu_seconds() { return plcbc::bench::process_cpu_seconds(); }
}  // namespace

int main(int argc, char** argv) {
  const int threads = argc > 1 ? std::atoi(argv[1]) : 1;
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 3;
  std::vector<std::string> configs;
  std::vector<plcbc::MpqpAlgorithm> algorithms = {plcbc::MpqpAlgorithm::Combinatorial,
                                                  plcbc::MpqpAlgorithm::FacetLdp,
                                                  plcbc::MpqpAlgorithm::Reference};
  for (int i = 3; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--algorithm=", 0) == 0) {
      const auto a = plcbc::parse_mpqp_algorithm(arg.substr(12));
      if (!a) {
        std::fprintf(stderr, "unknown algorithm in %s (combinatorial, facet_ldp, reference)\n", arg.c_str());
        return 2;
      }
      algorithms = {*a};
    } else {
      configs.push_back(arg);
    }
  }
  if (configs.empty()) {
    // The default cases; the quadcopter (several thousand regions in 12-D) is opt-in by name.
    for (const char* name : {"double_integrator_n5", "double_integrator_n10",
                             "double_integrator_n15", "mass_spring_2m_n4", "mass_spring_2m_n5"}) {
      const std::string path = std::string(PLCBC_SOURCE_DIR) + "/configs/" + name + ".yaml";
      if (std::filesystem::exists(path)) configs.push_back(path);
    }
  }
  std::printf(
      "case,algorithm,nx,nu,horizon,n_vars,n_constraints,threads,status,regions,lps,ldps,"
      "explored,dependent,lower_dimensional,facets,facets_uncovered,best_time_s,best_cpu_s,"
      "peak_rss_mb,sets_hash\n");
  for (const std::string& path : configs) {
    for (const plcbc::MpqpAlgorithm algorithm : algorithms) try {
      const plcbc::MpQp qp = plcbc::condense(plcbc::load_problem(path));
      plcbc::MpqpSettings settings;
      settings.threads = threads;
      settings.algorithm = algorithm;
      double best = 1e300, best_cpu = 1e300;
      plcbc::MpqpInfo info;
      std::uint64_t sets_hash = 0;
      for (int r = 0; r < repeats; ++r) {
        const double cpu0 = cpu_seconds();
        const plcbc::MpqpSolution sol = plcbc::solve_mpqp(qp, settings);
        best_cpu = std::min(best_cpu, cpu_seconds() - cpu0);
        best = std::min(best, sol.info.solve_time_s);
        info = sol.info;
        sets_hash = plcbc::sets_hash(sol.regions);
      }
      std::printf(
          "%s,%s,%d,%d,%d,%d,%d,%d,%s,%zu,%zu,%zu,%zu,%zu,%zu,%zu,%zu,%.6f,%.6f,%.1f,%016llx\n",
          std::filesystem::path(path).stem().c_str(), plcbc::to_string(algorithm), qp.nx, qp.nu,
          qp.horizon, qp.n_vars(), qp.n_constraints(), info.threads,
          plcbc::to_string(info.status), info.n_regions, info.n_lps, info.n_ldps, info.n_explored,
          info.n_dependent, info.n_lower_dimensional, info.facets, info.facets_uncovered, best,
          best_cpu, plcbc::peak_rss_mb(), static_cast<unsigned long long>(sets_hash));
      std::fflush(stdout);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", path.c_str(), e.what());
      return 1;
    }
  }
  return 0;
}
