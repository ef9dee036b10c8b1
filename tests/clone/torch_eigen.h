#pragma once
// Eigen -> torch conversion for the clone tests (float64, one state per row in torch).
#include <torch/torch.h>

#include <Eigen/Dense>

namespace plcbc::test {

/// Columns of X (states) -> rows of a [B, n] float64 tensor.
template <typename Derived>
torch::Tensor to_batch(const Eigen::MatrixBase<Derived>& X) {
  auto t = torch::empty({X.cols(), X.rows()}, torch::kDouble);
  auto a = t.template accessor<double, 2>();
  for (Eigen::Index b = 0; b < X.cols(); ++b)
    for (Eigen::Index j = 0; j < X.rows(); ++j) a[b][j] = X(j, b);
  return t;
}

}  // namespace plcbc::test
