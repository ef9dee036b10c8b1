// plcbc verify LAW.json [--samples N] [--seed S] [--threads T] [--json]; exit 0 iff passed.
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "common/tolerances.h"
#include "pwa/certify.h"
#include "pwa/law_io.h"

namespace {

struct VerifyArgs {
  std::string law;
  plcbc::CertifySettings settings;
  bool json = false;
};

nlohmann::json states_json(const std::vector<Eigen::VectorXd>& xs) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& x : xs) out.push_back(std::vector<double>(x.data(), x.data() + x.size()));
  return out;
}

void run_verify(const VerifyArgs& a) {
  const plcbc::PwaLaw law = plcbc::load_law(a.law);
  const plcbc::Certificate c = plcbc::certify(law, a.settings);
  if (a.json) {
    const nlohmann::json j = {{"law", a.law},
                              {"regions", law.regions.size()},
                              {"samples", c.samples},
                              {"seed", a.settings.seed},
                              {"holes", c.holes},
                              {"overlaps", c.overlaps},
                              {"max_error", c.max_error},
                              {"tolerance", c.error_tolerance},
                              {"infeasible", c.infeasible},
                              {"qp_failures", c.qp_failures},
                              {"hole_examples", states_json(c.hole_examples)},
                              {"overlap_examples", states_json(c.overlap_examples)},
                              {"seconds", c.seconds},
                              {"passed", c.passed()}};
    std::cout << j.dump() << "\n";
  } else {
    std::cout << a.law << ": " << law.regions.size() << " regions, " << c.samples
              << " samples (seed " << a.settings.seed << ")\n"
              << "  holes:       " << c.holes << "\n"
              << "  overlaps:    " << c.overlaps << "\n"
              << "  max error:   " << c.max_error << " (tolerance " << c.error_tolerance << ")\n"
              << "  infeasible:  " << c.infeasible << "\n"
              << "  qp failures: " << c.qp_failures << "\n"
              << "  seconds:     " << c.seconds << "\n"
              << (c.passed() ? "PASSED" : "FAILED") << "\n";
    for (const auto& x : c.hole_examples) std::cout << "  hole at " << x.transpose() << "\n";
    for (const auto& x : c.overlap_examples) std::cout << "  overlap at " << x.transpose() << "\n";
  }
  plcbc::cli::set_exit_status(c.passed() ? 0 : 1);
}

plcbc::cli::Registrar reg([](CLI::App& root) {
  auto args = std::make_shared<VerifyArgs>();
  CLI::App* s = root.add_subcommand("verify", "Certify a law against the online QP by sampling");
  s->add_option("law", args->law, "Law file (JSON)")->required();
  s->add_option("--samples", args->settings.samples, "Uniform states in the parameter box")
      ->check(CLI::PositiveNumber);
  s->add_option("--seed", args->settings.seed, "Seed of the sample");
  s->add_option("--threads", args->settings.threads, "Worker threads (0 = all cores)");
  s->add_flag("--json", args->json, "Print the certificate as one JSON object");
  s->callback([args] { run_verify(*args); });
});

}  // namespace
