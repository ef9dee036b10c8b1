#pragma once
// Interval arithmetic through a ReLU MLP: bounds on its outputs over a box of inputs, what
// `plcbc deploy` reports for the residual h (the most the filter has to absorb from it).
#include <Eigen/Dense>

#include "rl/nn.h"

namespace plcbc::rl {

struct OutputInterval {
  Eigen::VectorXd lo, hi;  // per output
  /// max(|lo|, |hi|) per output: the bound on |output| over the box.
  Eigen::VectorXd magnitude() const { return lo.cwiseAbs().cwiseMax(hi.cwiseAbs()); }
};

/// [lo, hi] of each output of `net` for every input in [in_lo, in_hi], layer by layer in double:
/// W x + b as centre W c + b and radius |W| r, ReLU clamping both ends at 0. It contains the
/// network's outputs in exact arithmetic over the box (the float network's own round-off, a few
/// 1e-7 relative, is not included); it is tight for one layer and may be loose after more.
/// InputError for a box of the wrong size, not finite, or with in_lo > in_hi.
OutputInterval interval_bound(const nn::Mlp<float>& net, const Eigen::VectorXd& in_lo,
                              const Eigen::VectorXd& in_hi);

}  // namespace plcbc::rl
