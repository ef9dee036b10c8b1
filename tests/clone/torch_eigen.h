#pragma once
// Eigen <-> torch conversions for the clone tests (float64, states one per row in torch).
#include <torch/torch.h>

#include <Eigen/Dense>

namespace plcbc::test {

/// Columns of X (states) -> rows of a [B, n] float64 tensor.
inline torch::Tensor to_batch(const Eigen::MatrixXd& X) {
  auto t = torch::empty({X.cols(), X.rows()}, torch::kDouble);
  auto a = t.accessor<double, 2>();
  for (Eigen::Index b = 0; b < X.cols(); ++b)
    for (Eigen::Index j = 0; j < X.rows(); ++j) a[b][j] = X(j, b);
  return t;
}

inline torch::Tensor to_batch(const Eigen::VectorXd& x) { return to_batch(Eigen::MatrixXd(x)); }

}  // namespace plcbc::test
