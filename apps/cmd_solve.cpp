// plcbc solve PROBLEM.yaml -o LAW.json [--threads T] [--json]
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "common/errors.h"
#include "control/condense.h"
#include "control/problem_yaml.h"
#include "mpqp/mpqp_solver.h"
#include "pwa/law_io.h"

namespace {

struct SolveArgs {
  std::string problem, out;
  plcbc::MpqpSettings settings;
  bool json = false;
};

void run_solve(const SolveArgs& a) {
  const plcbc::MpcProblem problem = plcbc::load_problem(a.problem);
  const plcbc::MpQp qp = plcbc::condense(problem);
  plcbc::MpqpSolution sol = plcbc::solve_mpqp(qp, a.settings);
  const plcbc::MpqpInfo& info = sol.info;
  switch (info.status) {
    case plcbc::MpqpStatus::Solved:
      break;
    case plcbc::MpqpStatus::EmptyParameterSet:
    case plcbc::MpqpStatus::Infeasible:
      throw plcbc::InputError(a.problem +
                              ": the MPC problem has no feasible point in the parameter box");
    case plcbc::MpqpStatus::TimeLimit:
    case plcbc::MpqpStatus::RegionLimit:
      std::cerr << "error: " << a.problem << ": stopped at the "
                << (info.status == plcbc::MpqpStatus::TimeLimit ? "time" : "region")
                << " limit after " << info.n_regions << " regions and " << info.solve_time_s
                << " s; no law written (raise --time-limit / --region-limit)\n";
      plcbc::cli::set_exit_status(3);
      return;
  }
  plcbc::PwaLaw law{problem, std::move(sol.regions), info};
  plcbc::save_law(law, a.out);
  if (a.json) {
    nlohmann::json j = {{"problem", problem.name},
                        {"regions", info.n_regions},
                        {"seconds", info.solve_time_s},
                        {"status", plcbc::to_string(info.status)},
                        {"lps", info.n_lps},
                        {"explored", info.n_explored},
                        {"threads", info.threads},
                        {"output", a.out}};
    std::cout << j.dump() << "\n";
  } else {
    std::cout << problem.name << ": " << info.n_regions << " regions in " << info.solve_time_s
              << " s (" << info.n_explored << " active sets explored, " << info.n_lps << " LPs, "
              << info.threads << " threads) -> " << a.out << "\n";
  }
}

plcbc::cli::Registrar reg([](CLI::App& root) {
  auto args = std::make_shared<SolveArgs>();
  CLI::App* s = root.add_subcommand("solve", "Solve an MPC problem file explicitly (mpQP)");
  s->add_option("problem", args->problem, "MPC problem file (YAML)")->required();
  s->add_option("-o,--output", args->out, "Law file to write (atomic; binary if it ends in .bin, else JSON)")->required();
  s->add_option("--threads", args->settings.threads, "Worker threads (0 = all cores)");
  s->add_option("--time-limit", args->settings.time_limit_s, "Seconds before giving up");
  s->add_option("--region-limit", args->settings.region_limit, "Regions before giving up");
  s->add_flag("--json", args->json, "Print the summary as one JSON object");
  s->callback([args] { run_solve(*args); });
});

}  // namespace
