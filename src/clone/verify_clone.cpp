#include "clone/verify_clone.h"

#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "clone/verification_points.h"
#include "common/errors.h"
#include "common/tolerances.h"
#include "pwa/locate.h"

namespace plcbc {

namespace {

void check_sizes(const PlcbcNetwork& net, const PwaLaw& law) {
  if (net->n_regions() != static_cast<int64_t>(law.regions.size()) || net->n_inputs() != law.nx() ||
      net->n_outputs() != law.nu())
    throw InputError("clone does not match the law: network has " +
                     std::to_string(net->n_regions()) + " regions, nx " +
                     std::to_string(net->n_inputs()) + ", nu " + std::to_string(net->n_outputs()) +
                     "; law has " + std::to_string(law.regions.size()) + ", " +
                     std::to_string(law.nx()) + ", " + std::to_string(law.nu()));
}

void compare_block(PlcbcNetwork& net, const PwaLaw& law, const Eigen::MatrixXd& X,
                   CloneCheck& out) {
  constexpr Eigen::Index kChunk = 8192;
  const int n = law.nx(), m = law.nu();
  for (Eigen::Index start = 0; start < X.cols(); start += kChunk) {
    const Eigen::Index B = std::min(kChunk, X.cols() - start);
    auto xt = torch::empty({B, n}, torch::kDouble);
    auto xa = xt.accessor<double, 2>();
    for (Eigen::Index b = 0; b < B; ++b)
      for (int j = 0; j < n; ++j) xa[b][j] = X(j, start + b);
    const CloneOutput y = net->evaluate(xt);
    const auto region = y.region.accessor<int64_t, 1>();
    const auto u = y.action.accessor<double, 2>();
    for (Eigen::Index b = 0; b < B; ++b) {
      const Eigen::VectorXd x = X.col(start + b);
      int r = 0;
      bool inside = true;
      const Eigen::VectorXd u_law = law_safe_action(law, x, &r, &inside);
      if (!inside) ++out.law_outside;
      if (region[b] != r) {
        if (out.index_mismatches == 0) out.first_mismatch = x;
        ++out.index_mismatches;
      }
      for (int i = 0; i < m; ++i) {
        const double err = std::abs(u[b][i] - u_law(i));
        // NaN counts as failure: max_action_error becomes +inf.
        out.max_action_error = std::max(out.max_action_error, std::isnan(err) ? INFINITY : err);
      }
    }
  }
}

}  // namespace

CloneCheck verify_clone(PlcbcNetwork& net, const PwaLaw& law, const CloneCheckSettings& s) {
  check_sizes(net, law);
  torch::NoGradGuard no_grad;
  const VerificationPoints p = verification_points(law, s.samples, s.seed);
  CloneCheck out;
  out.samples = p.size();
  out.box_samples = static_cast<std::size_t>(p.box.cols());
  out.facet_samples = static_cast<std::size_t>(p.facet.cols());
  out.outside_samples = static_cast<std::size_t>(p.outside.cols());
  out.action_tolerance = s.action_tolerance;
  compare_block(net, law, p.box, out);
  compare_block(net, law, p.facet, out);
  compare_block(net, law, p.outside, out);
  out.passed = out.index_mismatches == 0 && out.max_action_error <= s.action_tolerance;
  return out;
}

nlohmann::json to_json(const CloneCheck& c) {
  nlohmann::json j = {{"samples", c.samples},
                      {"box_samples", c.box_samples},
                      {"facet_samples", c.facet_samples},
                      {"outside_samples", c.outside_samples},
                      {"law_outside", c.law_outside},
                      {"index_mismatches", c.index_mismatches},
                      {"max_action_error", c.max_action_error},
                      {"action_tolerance", c.action_tolerance},
                      {"passed", c.passed}};
  if (c.first_mismatch.size() > 0)
    j["first_mismatch"] = std::vector<double>(c.first_mismatch.data(),
                                              c.first_mismatch.data() + c.first_mismatch.size());
  return j;
}

}  // namespace plcbc
