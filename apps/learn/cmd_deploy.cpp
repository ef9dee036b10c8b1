// plcbc deploy RUN_DIR -o controller.h [--prefix P] [--law LAW] [--filter-route R]
//   [--filter-time-limit S] [--json]: a finished plcbc, ddpg or td3 run's evaluation policy as
// a C99 header; for plcbc its fine-tuned laws as a law file beside it and the per-region report
// of what still holds (NAME.report.json); for a run with a safety filter, the filter: in
// explicit form (its two laws solved by the mpQP engine, certified by the sampled check and the
// KKT certificate, and written beside the header), or as its dense QP in C when the explicit
// form is not solved and certified in time.
#include <torch/torch.h>

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "apps/command.h"
#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/output_path.h"
#include "pwa/facet_jumps.h"
#include "pwa/law_io.h"
#include "pwa/report_json.h"
#include "pwa/retuned_law_report.h"
#include "rl/deploy.h"
#include "rl/finished_run.h"

namespace {

struct DeployArgs {
  std::string run, out, prefix = "plcbc", law;
  std::string filter_route = "explicit";
  bool facet_jumps = true;
  double filter_time_limit_s = 600;
  bool json = false;
};

/// How the run's safety filter went into the header, and what was found on the way.
struct FilterExport {
  std::string route = "none";  // none | explicit | dense qp | not exported
  std::string reason;          // why not explicit (empty otherwise)
  nlohmann::json record;       // per explicit law: the solve and its certificates
};

/// The explicit route: both laws solved within the time limit and certified (sampled check and
/// KKT certificate) set p.filter_laws; otherwise `reason` says why not. The acceptance law is
/// solved first and the projection only when it passed: one failure rules the route out.
void try_explicit(const plcbc::SafetyFilter& filter, plcbc::rl::DeployedPolicy& p,
                  double time_limit_s, FilterExport& out) {
  plcbc::MpqpSettings settings;
  settings.time_limit_s = time_limit_s;
  // Solves one of the filter's laws and records it; true when it is solved and certified.
  auto solve_certified = [&](const plcbc::MpqpProblem& problem, const char* name,
                             plcbc::PwaLaw& law) {
    law = plcbc::solve_law(problem, settings);
    nlohmann::json j = plcbc::solve_info_json(law.problem.name(), law.info);
    bool passed = false;
    if (law.info.status == plcbc::MpqpStatus::Solved) {
      const plcbc::KktCertificate kkt = plcbc::certify_kkt(law);
      const plcbc::Certificate c = plcbc::certify(law);
      j["certificate"] = plcbc::certificate_json(law.problem.name(), law.regions.size(),
                                                 plcbc::CertifySettings{}.seed, c, &kkt);
      passed = c.passed() && kkt.passed();
    }
    out.record[name] = j;
    return passed;
  };
  plcbc::ExplicitFilterLaws laws;
  try {
    if (!solve_certified(filter.accept_problem(), "accept", laws.accept) ||
        !solve_certified(filter.projection_problem(), "projection", laws.projection)) {
      std::ostringstream why;
      why << "the explicit filter was not solved and certified within " << time_limit_s
          << " s per law";
      out.reason = why.str();
      return;
    }
  } catch (const plcbc::InputError& e) {
    out.reason = e.what();
    return;
  }
  out.route = "explicit";
  p.filter_laws = std::move(laws);
}

/// The run's filter into p: explicit when `route` is explicit and that succeeds, else the dense
/// QP (the run's own filter), unless the header cannot hold it (least_violation).
FilterExport export_filter(const plcbc::rl::FinishedRun& run, plcbc::rl::DeployedPolicy& p,
                           const std::string& route, double time_limit_s) {
  FilterExport out;
  if (!p.safety_filter) return out;
  const plcbc::SafetyFilter& filter = *run.agent->safety_filter();
  if (filter.outside() != plcbc::FilterOutside::Pass) {
    out.route = "not exported";
    out.reason = "the filter's least-violation input outside the feasible set is not exported";
    return out;
  }
  p.filter_qp = filter;  // the dense QP: the route, or beyond the explicit laws' box
  if (route == "explicit") try_explicit(filter, p, time_limit_s, out);
  if (p.filter_laws) return out;
  if (route == "dense") out.reason = "--filter-route dense";
  out.route = "dense qp";
  return out;
}

/// controller.h -> controller.law.json
std::string beside(const std::string& header, const std::string& suffix) {
  std::filesystem::path p(header);
  return (p.parent_path() / (p.stem().string() + suffix)).string();
}

void run_deploy(const DeployArgs& a) {
  torch::set_num_threads(1);
  const std::string law_out = beside(a.out, ".law.json");
  const std::string report_out = beside(a.out, ".report.json");
  const std::string accept_out = beside(a.out, ".filter_accept.law.json");
  const std::string projection_out = beside(a.out, ".filter_projection.law.json");
  for (const std::string& out : {a.out, law_out, report_out, accept_out, projection_out})
    for (const char* f : {"checkpoint.pt", "config.yaml", "run.yaml", "progress.csv"})
      plcbc::require_distinct(out, (std::filesystem::path(a.run) / f).string(), f);
  if (!a.law.empty()) plcbc::require_distinct(law_out, a.law, "the law file");
  const plcbc::rl::FinishedRun run = plcbc::rl::load_finished_run(a.run, a.law);
  plcbc::rl::DeployedPolicy p = plcbc::rl::deployed_policy(run);
  const FilterExport fx = export_filter(run, p, a.filter_route, a.filter_time_limit_s);
  const std::string header = plcbc::rl::deploy_header(p, a.prefix, a.run);
  const bool laws = !p.actor;  // plcbc: the fine-tuned law and its per-region report
  const plcbc::RetunedLawReport report =
      laws ? plcbc::retuned_law_report(*run.law, p.law) : plcbc::RetunedLawReport{};
  nlohmann::json filter_record = {{"route", fx.route}};
  if (!fx.reason.empty()) filter_record["reason"] = fx.reason;
  if (!fx.record.is_null()) filter_record["laws"] = fx.record;
  if (laws) plcbc::save_law(p.law, law_out);
  if (p.filter_laws) {
    plcbc::save_law(p.filter_laws->accept, accept_out);
    plcbc::save_law(p.filter_laws->projection, projection_out);
    filter_record["laws"]["accept"]["output"] = accept_out;
    filter_record["laws"]["projection"]["output"] = projection_out;
  }
  nlohmann::json report_json =
      laws ? plcbc::to_json(report, true) : nlohmann::json::object();
  nlohmann::json summary = laws ? plcbc::to_json(report, false) : nlohmann::json(nullptr);
  if (laws && a.facet_jumps) {
    // The largest jump of u across each shared facet (LP over the facet), in the summary only
    // the largest.
    const plcbc::FacetJumps jumps = plcbc::facet_jumps(p.law);
    nlohmann::json pairs = nlohmann::json::array();
    for (const plcbc::FacetJump& f : jumps.pairs)
      pairs.push_back({{"region", f.region}, {"neighbour", f.neighbour}, {"jump", f.jump}});
    report_json["facet_jumps"] = pairs;
    for (nlohmann::json* j : {&report_json, &summary}) {
      (*j)["max_facet_jump"] = jumps.max_jump;
      (*j)["facet_lp_failures"] = jumps.lp_failures;
    }
  }
  if (p.residual) {
    // null when h's inputs have no finite box (an unbounded observation).
    const auto bound = plcbc::rl::residual_bound(p, *run.env, report);
    nlohmann::json h_bound = nullptr;
    if (bound) {
      const Eigen::VectorXd b = bound->magnitude();
      h_bound = std::vector<double>(b.data(), b.data() + b.size());
    }
    for (nlohmann::json* j : {&report_json, &summary}) (*j)["h_bound"] = h_bound;
  }
  report_json["filter"] = filter_record;
  plcbc::write_file_atomic(report_out, report_json.dump(1) + "\n");
  plcbc::write_file_atomic(a.out, header);
  const std::string& filter = fx.route;
  const nlohmann::json null = nullptr;
  if (a.json) {
    nlohmann::json j = {{"run", a.run},
                        {"env", p.env_name},
                        {"algo", p.algo},
                        {"episodes", run.episodes},
                        {"law", laws ? nlohmann::json(run.law_origin) : null},
                        {"output", a.out},
                        {"law_file", laws ? nlohmann::json(law_out) : null},
                        {"prefix", a.prefix},
                        {"regions", laws ? nlohmann::json(p.law.regions.size()) : null},
                        {"obs_dim", p.obs_dim},
                        {"u_dim", p.box.low.size()},
                        {"actor", p.actor ? nlohmann::json(p.actor->sizes) : null},
                        {"residual", p.residual ? nlohmann::json(p.residual->sizes) : null},
                        {"filter", filter},
                        {"filter_report", filter_record},
                        {"bytes", header.size()},
                        {"report_file", report_out},
                        {"report", summary}};
    std::cout << j.dump() << "\n";
  } else if (laws) {
    std::cout << a.run << " -> " << a.out << " (" << p.law.regions.size() << " regions"
              << (p.residual ? ", residual h" : "") << "; safety filter: " << filter << ") and "
              << law_out << "\n"
              << "  per region (LP over each region, " << report_out << "): unclipped u0 within "
              << "the input bounds in " << report.u_within << " of " << report.regions.size()
              << ", x+ = A x + B u0 within the state bounds in " << report.x_within
              << "; largest change from the MPC |dF| " << report.max_dF << ", |dg| "
              << report.max_dg << "; largest jump across a shared facet "
              << (a.facet_jumps ? summary["max_facet_jump"].dump() : "not computed") << "\n";
    if (p.residual)
      std::cout << "  |h| over the box (interval arithmetic) <= " << summary["h_bound"].dump()
                << "\n";
  } else {
    std::cout << a.run << " -> " << a.out << " (" << p.algo << " MLP actor; safety filter: "
              << filter << ")\n";
  }
  if (!a.json) {
    if (p.filter_laws)
      std::cout << "  safety filter in explicit form: "
                << p.filter_laws->accept.regions.size() << " regions (acceptance test, "
                << p.filter_laws->accept.info.solve_time_s << " s), "
                << p.filter_laws->projection.regions.size() << " regions (projection, "
                << p.filter_laws->projection.info.solve_time_s
                << " s), both certified (sampled, KKT): " << accept_out << ", " << projection_out
                << "\n";
    else if (!fx.reason.empty())
      std::cout << "  safety filter: " << fx.route << " (" << fx.reason << ")\n";
  }
}

plcbc::cli::Registrar reg([](CLI::App& root) {
  auto args = std::make_shared<DeployArgs>();
  CLI::App* s = root.add_subcommand("deploy", plcbc::cli::learn_description("deploy"));
  s->add_option("run", args->run, "Finished plcbc, ddpg or td3 run directory (plcbc train --out DIR)")
      ->required();
  s->add_option("-o,--output", args->out,
                "Header to write; the fine-tuned laws go beside it as NAME.law.json")
      ->required();
  s->add_option("--prefix", args->prefix, "C identifier prefix (default plcbc)");
  s->add_option("--law", args->law,
                "The run's explicit law (default: DIR/law.json, else the env's MPC solved)");
  s->add_option("--filter-route", args->filter_route,
                 "explicit: the safety filter's explicit laws, the dense QP when they are not "
                 "solved and certified in time; dense: the dense QP (default explicit)")
      ->check(CLI::IsMember({"explicit", "dense"}));
  s->add_option("--filter-time-limit", args->filter_time_limit_s,
                 "Seconds for each of the explicit filter's two mpQP solves (default 600)")
      ->check(CLI::PositiveNumber);
  s->add_flag("--no-facet-jumps{false}", args->facet_jumps,
              "Leave the jumps across shared facets out of the report (about 10 LPs per facet: "
              "the quadcopter law has 1.6 M)");
  s->add_flag("--json", args->json, "Print the summary as one JSON object");
  s->callback([args] { run_deploy(*args); });
});

}  // namespace
