// plcbc solve PROBLEM.yaml -o LAW.json [--threads T] [--json] [--allow-incomplete]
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
  bool allow_incomplete = false;
};

// Every count of the solve: regions, discarded candidates by reason, facets by kind.
nlohmann::json summary(const std::string& name, const plcbc::MpqpInfo& info,
                       const std::string& output) {
  return {{"problem", name},
          {"regions", info.n_regions},
          {"seconds", info.solve_time_s},
          {"status", plcbc::to_string(info.status)},
          {"lps", info.n_lps},
          {"explored", info.n_explored},
          {"threads", info.threads},
          {"discarded",
           {{"dependent", info.n_dependent},
            {"lower_dimensional", info.n_lower_dimensional},
            {"empty", info.n_empty},
            {"redirected", info.n_redirected}}},
          {"facets",
           {{"total", info.facets},
            {"box", info.facets_box},
            {"infeasible_border", info.facets_infeasible},
            {"crossed", info.facets_crossed},
            {"uncovered", info.facets_uncovered},
            {"qp_failed", info.facets_qp_failed}}},
          {"output", output.empty() ? nlohmann::json(nullptr) : nlohmann::json(output)}};
}

void run_solve(const SolveArgs& a) {
  const plcbc::MpcProblem problem = plcbc::load_problem(a.problem);
  const plcbc::MpQp qp = plcbc::condense(problem);
  plcbc::MpqpSolution sol = plcbc::solve_mpqp(qp, a.settings);
  const plcbc::MpqpInfo& info = sol.info;
  switch (info.status) {
    case plcbc::MpqpStatus::Solved:
      break;
    case plcbc::MpqpStatus::Incomplete:
      std::cerr << (a.allow_incomplete ? "warning: " : "error: ") << a.problem
                << ": the law is incomplete: " << info.facets_uncovered << " of " << info.facets
                << " facets lead to no region of the law (" << info.facets_qp_failed
                << " where the QP failed); candidates discarded: " << info.n_dependent
                << " dependent, " << info.n_lower_dimensional << " lower-dimensional, "
                << info.n_empty << " empty"
                << (a.allow_incomplete ? "; writing it as 'incomplete'\n"
                                       : "; no law written (--allow-incomplete writes it)\n");
      if (!a.allow_incomplete) {
        if (a.json) std::cout << summary(problem.name, info, "").dump() << "\n";
        plcbc::cli::set_exit_status(3);
        return;
      }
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
    std::cout << summary(problem.name, info, a.out).dump() << "\n";
  } else {
    std::cout << problem.name << ": " << info.n_regions << " regions in " << info.solve_time_s
              << " s (" << info.n_explored << " active sets explored, " << info.n_lps << " LPs, "
              << info.threads << " threads; " << info.facets_crossed << " facets crossed, "
              << info.facets_infeasible + info.facets_box << " on the border, "
              << info.facets_uncovered << " uncovered) -> " << a.out << "\n";
  }
}

plcbc::cli::Registrar reg([](CLI::App& root) {
  auto args = std::make_shared<SolveArgs>();
  CLI::App* s = root.add_subcommand("solve", "Solve an MPC problem file explicitly (mpQP)");
  s->add_option("problem", args->problem, "MPC problem file (YAML)")->required();
  s->add_option("-o,--output", args->out, "Law file to write (JSON, atomic)")->required();
  s->add_option("--threads", args->settings.threads, "Worker threads (0 = all cores)");
  s->add_option("--time-limit", args->settings.time_limit_s, "Seconds before giving up");
  s->add_option("--region-limit", args->settings.region_limit, "Regions before giving up");
  s->add_flag("--json", args->json, "Print the summary as one JSON object");
  s->add_flag("--allow-incomplete", args->allow_incomplete,
              "Write the law even if some facets lead to no region (status 'incomplete'; "
              "otherwise exit 3 and no law)");
  s->callback([args] { run_solve(*args); });
});

}  // namespace
