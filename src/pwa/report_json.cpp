#include "pwa/report_json.h"

#include <cmath>
#include <cstdio>
#include <vector>

#include "common/tolerances.h"

namespace plcbc {

namespace {

/// JSON has no infinity: a value that is not finite (no region) is null.
nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json states_json(const std::vector<Eigen::VectorXd>& xs) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& x : xs) out.push_back(std::vector<double>(x.data(), x.data() + x.size()));
  return out;
}

nlohmann::json kkt_json(const KktCertificate& k) {
  return {{"regions", k.regions},
          {"lps", k.lps},
          {"failed_regions", k.failed_regions},
          {"dependent_regions", k.dependent_regions},
          {"lp_failures", k.lp_failures},
          {"worst_multiplier", k.worst_dual},
          {"worst_multiplier_region", k.worst_dual_region},
          {"worst_primal_violation", k.worst_primal},
          {"worst_primal_region", k.worst_primal_region},
          {"worst_identity_residual", k.worst_identity},
          {"worst_identity_region", k.worst_identity_region},
          {"failed_examples", k.failed_examples},
          {"tolerance", tol::kCertifyKkt},
          {"seconds", k.seconds},
          {"passed", k.passed()}};
}

}  // namespace

nlohmann::json solve_info_json(const std::string& name, const MpqpInfo& info,
                               const std::string& output) {
  char hash[17];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(info.sets_hash));
  nlohmann::json j = {{"problem", name},
          {"regions", info.n_regions},
          {"seconds", info.solve_time_s},
          {"status", to_string(info.status)},
          {"algorithm", to_string(info.algorithm)},
          {"lps", info.n_lps},
          {"ldps", info.n_ldps},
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
          {"kkt_failed_regions", info.kkt_failed_regions},
          {"min_normalised_radius", finite_or_null(info.min_normalised_radius)},
          {"max_normalised_rhs", info.max_normalised_rhs},
          {"sets_hash", hash},
          {"output", output.empty() ? nlohmann::json(nullptr) : nlohmann::json(output)}};
  if (!info.regions_per_rank.empty()) {  // solved under mpirun
    j["ranks"] = info.regions_per_rank.size();
    j["regions_per_rank"] = info.regions_per_rank;
    j["peak_rss_mb_per_rank"] = info.peak_rss_mb_per_rank;
    j["exchanged_bytes"] = info.exchanged_bytes;
    j["mpi_seconds_per_rank"] = info.mpi_seconds_per_rank;
    j["sent_bytes_per_level"] = info.sent_bytes_per_level;
    j["explored_per_level"] = info.explored_per_level;
  }
  return j;
}

nlohmann::json certificate_json(const std::string& law_name, std::size_t regions,
                                std::uint64_t seed, const Certificate& c,
                                const KktCertificate* kkt) {
  nlohmann::json j = {{"law", law_name},
                      {"regions", regions},
                      {"samples", c.samples},
                      {"seed", seed},
                      {"holes", c.holes},
                      {"overlaps", c.overlaps},
                      {"max_error", c.max_error},
                      {"tolerance", c.error_tolerance},
                      {"infeasible", c.infeasible},
                      {"qp_failures", c.qp_failures},
                      {"hole_examples", states_json(c.hole_examples)},
                      {"overlap_examples", states_json(c.overlap_examples)},
                      {"seconds", c.seconds},
                      {"passed", c.passed() && (!kkt || kkt->passed())},
                      {"sampled_passed", c.passed()}};
  if (kkt) j["kkt"] = kkt_json(*kkt);
  return j;
}

}  // namespace plcbc
