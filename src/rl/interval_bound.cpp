#include "rl/interval_bound.h"

#include <string>

#include "common/errors.h"

namespace plcbc::rl {

OutputInterval interval_bound(const nn::Mlp<float>& net, const Eigen::VectorXd& in_lo,
                              const Eigen::VectorXd& in_hi) {
  if (in_lo.size() != net.in() || in_hi.size() != net.in())
    throw InputError("interval bound: the input box must have " + std::to_string(net.in()) +
                     " entries");
  if (!in_lo.allFinite() || !in_hi.allFinite())
    throw InputError("interval bound: the input box is not finite");
  if (!(in_lo.array() <= in_hi.array()).all())
    throw InputError("interval bound: the input box has a lower end above its upper end");
  Eigen::VectorXd c = 0.5 * (in_lo + in_hi), r = 0.5 * (in_hi - in_lo);
  for (int l = 0; l < net.layers(); ++l) {
    const int n_in = net.sizes[static_cast<std::size_t>(l)];
    const int n_out = net.sizes[static_cast<std::size_t>(l) + 1];
    const Eigen::Map<const Eigen::MatrixXf> W(net.params.data() + net.offset(l), n_out, n_in);
    const Eigen::Map<const Eigen::VectorXf> b(net.params.data() + net.offset(l) + n_out * n_in,
                                              n_out);
    const Eigen::MatrixXd Wd = W.cast<double>();
    c = Wd * c + b.cast<double>();
    r = Wd.cwiseAbs() * r;
    if (l + 1 < net.layers()) {  // ReLU on [c - r, c + r]
      const Eigen::VectorXd lo = (c - r).cwiseMax(0.0), hi = (c + r).cwiseMax(0.0);
      c = 0.5 * (lo + hi);
      r = 0.5 * (hi - lo);
    }
  }
  return {c - r, c + r};
}

}  // namespace plcbc::rl
