// The MPC safety filter in explicit form (pwa/explicit_filter.h): for each MPC config, the two
// mpQPs over theta = (x, u) solved by the project's engine within a time limit, with their
// region counts, status and seconds, then (solved laws only) the sampled certificate and the
// KKT certificate. Prints one CSV row per law.
// Usage: explicit_filter_bench [time_limit_s=600] [threads=1] [config...]
// (default configs: configs/pendulum_n3.yaml and configs/quadcopter_n3.yaml)
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "control/problem_yaml.h"
#include "pwa/certify.h"
#include "pwa/explicit_filter.h"
#include "pwa/kkt_certificate.h"

int main(int argc, char** argv) {
  const double time_limit = argc > 1 ? std::atof(argv[1]) : 600.0;
  const int threads = argc > 2 ? std::atoi(argv[2]) : 1;
  std::vector<std::string> configs;
  for (int i = 3; i < argc; ++i) configs.push_back(argv[i]);
  if (configs.empty())
    configs = {std::string(PLCBC_SOURCE_DIR) + "/configs/pendulum_n3.yaml",
               std::string(PLCBC_SOURCE_DIR) + "/configs/quadcopter_n3.yaml"};
  std::printf("config,law,parameters,variables,constraints,status,regions,solve_s,holes,"
              "overlaps,max_error,kkt_passed,certify_s\n");
  for (const std::string& config : configs) {
    const plcbc::SafetyFilter filter(plcbc::load_problem(config));
    plcbc::MpqpSettings settings;
    settings.time_limit_s = time_limit;
    settings.threads = threads;
    for (const plcbc::MpqpProblem& problem :
         {filter.accept_problem(), filter.projection_problem()}) {
      const plcbc::PwaLaw law = plcbc::solve_law(problem, settings);
      std::printf("%s,%s,%d,%d,%d,%s,%zu,%.2f", config.c_str(), problem.name.c_str(),
                  problem.n_parameters(), problem.n_vars(), problem.n_constraints(),
                  plcbc::to_string(law.info.status), law.regions.size(), law.info.solve_time_s);
      if (law.info.status == plcbc::MpqpStatus::Solved) {
        plcbc::CertifySettings cs;
        cs.threads = threads;
        const plcbc::Certificate c = plcbc::certify(law, cs);
        const plcbc::KktCertificate k = plcbc::certify_kkt(law, {threads, 5, {}});
        std::printf(",%zu,%zu,%.3g,%d,%.2f\n", c.holes, c.overlaps, c.max_error,
                    k.passed() ? 1 : 0, c.seconds + k.seconds);
      } else {
        std::printf(",,,,,\n");
      }
      std::fflush(stdout);
    }
  }
  return 0;
}
