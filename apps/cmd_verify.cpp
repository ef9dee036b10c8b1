// plcbc verify LAW [--samples N] [--seed S] [--threads T] [--certify] [--json]; exit 0 iff
// passed. --certify adds the KKT certificate of every region (pwa/kkt_certificate.h).
#include <chrono>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "apps/cli_limits.h"
#include "apps/command.h"
#include "apps/progress.h"
#include "common/tolerances.h"
#include "pwa/certify.h"
#include "pwa/kkt_certificate.h"
#include "pwa/law_io.h"
#include "pwa/report_json.h"

namespace {

struct VerifyArgs {
  std::string law;
  plcbc::CertifySettings settings;
  bool json = false, certify = false;
  plcbc::cli::ProgressFlags progress;
};

// Progress of one phase, counted from now.
plcbc::ProgressReport progress_report(plcbc::cli::Progress& progress, const std::string& what,
                                      const std::string& unit) {
  if (!progress.enabled()) return {};
  const auto start = std::chrono::steady_clock::now();
  return [&progress, what, unit, start](std::size_t done, std::size_t total) {
    progress.update_count(what, done, total, unit, start);
  };
}

void print_kkt(const plcbc::KktCertificate& k) {
  std::cout << "KKT certificate (LPs over every region's polytope): " << k.regions << " regions, "
            << k.lps << " LPs, " << k.seconds << " s\n"
            << "  worst multiplier:        " << k.worst_dual << " (region " << k.worst_dual_region
            << "; must be >= -" << plcbc::tol::kCertifyKkt << ")\n"
            << "  worst primal violation:  " << k.worst_primal << " (region "
            << k.worst_primal_region << "; must be <= " << plcbc::tol::kCertifyKkt << ")\n"
            << "  worst identity residual: " << k.worst_identity << " (region "
            << k.worst_identity_region << ")\n"
            << "  failed regions:          " << k.failed_regions << " (dependent active sets "
            << k.dependent_regions << ", LP failures " << k.lp_failures << ")\n";
  for (int r : k.failed_examples) std::cout << "  failed region " << r << "\n";
}

void run_verify(const VerifyArgs& a) {
  const plcbc::PwaLaw law = plcbc::load_law(a.law);
  plcbc::KktCertificate kkt;
  plcbc::cli::Progress progress(a.progress);
  if (a.certify) {
    plcbc::KktCertifySettings kkt_settings;
    kkt_settings.threads = a.settings.threads;
    kkt_settings.on_progress = progress_report(progress, "KKT certificate", "regions certified");
    kkt = plcbc::certify_kkt(law, kkt_settings);
  }
  plcbc::CertifySettings settings = a.settings;
  settings.on_progress = progress_report(progress, "sampled check", "samples");
  const plcbc::Certificate c = plcbc::certify(law, settings);
  progress.clear();
  const bool passed = c.passed() && (!a.certify || kkt.passed());
  if (a.json) {
    std::cout << plcbc::certificate_json(a.law, law.regions.size(), a.settings.seed, c,
                                         a.certify ? &kkt : nullptr)
                     .dump()
              << "\n";
  } else {
    std::cout << a.law << ": " << law.regions.size() << " regions, " << c.samples
              << " samples (seed " << a.settings.seed << ")\n"
              << "  holes:       " << c.holes << "\n"
              << "  overlaps:    " << c.overlaps << "\n"
              << "  max error:   " << c.max_error << " (tolerance " << c.error_tolerance << ")\n"
              << "  infeasible:  " << c.infeasible << "\n"
              << "  qp failures: " << c.qp_failures << "\n"
              << "  seconds:     " << c.seconds << "\n";
    for (const auto& x : c.hole_examples) std::cout << "  hole at " << x.transpose() << "\n";
    for (const auto& x : c.overlap_examples) std::cout << "  overlap at " << x.transpose() << "\n";
    if (a.certify) print_kkt(kkt);
    // What each part establishes (docs/pwa.md, "Certification").
    if (a.certify)
      std::cout << (kkt.passed() ? "proven" : "NOT proven")
                << ": on every region the law satisfies the QP's KKT conditions on the whole "
                   "polytope (it is the optimum there)\n";
    else
      std::cout << "not proven: optimality on whole regions (run with --certify)\n";
    std::cout << "sampled (" << c.samples
              << " states): coverage (no holes), no overlaps, |u_law - u_qp| at the samples\n"
              << (passed ? "PASSED" : "FAILED") << "\n";
  }
  plcbc::cli::set_exit_status(passed ? 0 : 1);
}

plcbc::cli::Registrar reg([](CLI::App& root) {
  auto args = std::make_shared<VerifyArgs>();
  CLI::App* s = root.add_subcommand(
      "verify", "Certify a law against the online QP (sampling; --certify: KKT proof per region)");
  s->add_option("law", args->law, "Law file (.json or .bin)")->required();
  plcbc::cli::add_samples_option(s, args->settings.samples, "Uniform states in the parameter box");
  plcbc::cli::add_seed_option(s, args->settings.seed, "Seed of the sample");
  s->add_option("--threads", args->settings.threads, "Worker threads (0 = all cores)")
      ->check(CLI::Range(0, 1024));
  s->add_flag("--certify", args->certify,
              "Also prove, by LPs over every region, that the law meets the QP's KKT conditions "
              "on the whole region");
  s->add_flag("--json", args->json, "Print the certificate as one JSON object");
  plcbc::cli::add_progress_flags(s, args->progress);
  s->callback([args] { run_verify(*args); });
});

}  // namespace
