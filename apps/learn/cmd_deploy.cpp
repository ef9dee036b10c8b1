// plcbc deploy RUN_DIR -o controller.h [--prefix P] [--law LAW] [--json]: a finished PLCBC run's
// evaluation policy as a C99 header, with its fine-tuned laws as a law file beside it and the
// per-region report of what still holds (NAME.report.json).
#include <torch/torch.h>

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/output_path.h"
#include "pwa/law_io.h"
#include "pwa/retuned_law_report.h"
#include "rl/deploy.h"
#include "rl/finished_run.h"

namespace {

struct DeployArgs {
  std::string run, out, prefix = "plcbc", law;
  bool json = false;
};

/// controller.h -> controller.law.json
std::string beside(const std::string& header, const std::string& suffix) {
  std::filesystem::path p(header);
  return (p.parent_path() / (p.stem().string() + suffix)).string();
}

void run_deploy(const DeployArgs& a) {
  torch::set_num_threads(1);
  const std::string law_out = beside(a.out, ".law.json");
  const std::string report_out = beside(a.out, ".report.json");
  for (const std::string& out : {a.out, law_out, report_out})
    for (const char* f : {"checkpoint.pt", "config.yaml", "run.yaml", "progress.csv"})
      plcbc::require_distinct(out, (std::filesystem::path(a.run) / f).string(), f);
  if (!a.law.empty()) plcbc::require_distinct(law_out, a.law, "the law file");
  const plcbc::rl::FinishedRun run = plcbc::rl::load_finished_run(a.run, a.law);
  const plcbc::rl::DeployedPolicy p = plcbc::rl::deployed_policy(run);
  const std::string header = plcbc::rl::deploy_header(p, a.prefix, a.run);
  const plcbc::RetunedLawReport report = plcbc::retuned_law_report(*run.law, p.law);
  plcbc::save_law(p.law, law_out);
  plcbc::write_file_atomic(report_out, plcbc::to_json(report, true).dump(1) + "\n");
  plcbc::write_file_atomic(a.out, header);
  const std::string filter = !p.safety_filter ? "none" : "not exported";
  if (a.json) {
    nlohmann::json j = {{"run", a.run},
                        {"env", p.env_name},
                        {"algo", "plcbc"},
                        {"episodes", run.episodes},
                        {"law", run.law_origin},
                        {"output", a.out},
                        {"law_file", law_out},
                        {"prefix", a.prefix},
                        {"regions", p.law.regions.size()},
                        {"obs_dim", p.obs_dim},
                        {"u_dim", p.law.nu()},
                        {"residual", p.residual ? nlohmann::json(p.residual->sizes)
                                                : nlohmann::json(nullptr)},
                        {"filter", filter},
                        {"bytes", header.size()},
                        {"report_file", report_out},
                        {"report", plcbc::to_json(report, false)}};
    std::cout << j.dump() << "\n";
  } else {
    std::cout << a.run << " -> " << a.out << " (" << p.law.regions.size() << " regions"
              << (p.residual ? ", residual h" : "") << "; safety filter: " << filter << ") and "
              << law_out << "\n"
              << "  per region (LP over each region, " << report_out << "): unclipped u0 within "
              << "the input bounds in " << report.u_within << " of " << report.regions.size()
              << ", x+ = A x + B u0 within the state bounds in " << report.x_within
              << "; largest change from the MPC |dF| " << report.max_dF << ", |dg| "
              << report.max_dg << "\n";
  }
}

plcbc::cli::Registrar reg([](CLI::App& root) {
  auto args = std::make_shared<DeployArgs>();
  CLI::App* s = root.add_subcommand("deploy", plcbc::cli::learn_description("deploy"));
  s->add_option("run", args->run, "Finished PLCBC run directory (plcbc train --out DIR)")
      ->required();
  s->add_option("-o,--output", args->out,
                "Header to write; the fine-tuned laws go beside it as NAME.law.json")
      ->required();
  s->add_option("--prefix", args->prefix, "C identifier prefix (default plcbc)");
  s->add_option("--law", args->law,
                "The run's explicit law (default: DIR/law.json, else the env's MPC solved)");
  s->add_flag("--json", args->json, "Print the summary as one JSON object");
  s->callback([args] { run_deploy(*args); });
});

}  // namespace
