// active_maps against the closed forms: Ghat_A y = b_A(theta) with y the minimum-norm solution
// (in the row space of Ghat_A), lambda = -(Ghat_A Ghat_A')^{-1} b_A(theta). The active rows
// have very different norms so that the column-pivoted QR does reorder them.
#include <gtest/gtest.h>

#include <random>

#include "mpqp/region_builder.h"
#include "mpqp/scaled_mpqp.h"

namespace plcbc {
namespace {

TEST(ActiveMaps, PivotedFactorisationMatchesTheClosedForms) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  const int nv = 6, nc = 8, n = 3;
  MpQp qp;
  Eigen::MatrixXd B(nv, nv);
  for (int i = 0; i < nv; ++i) {
    for (int j = 0; j < nv; ++j) B(i, j) = g(rng);
  }
  qp.H = B * B.transpose() + Eigen::MatrixXd::Identity(nv, nv);
  qp.F = Eigen::MatrixXd::Zero(n, nv);
  qp.f = Eigen::VectorXd::Zero(nv);
  qp.Y = Eigen::MatrixXd::Zero(n, n);
  qp.G.resize(nc, nv);
  qp.E.resize(nc, n);
  qp.W.resize(nc);
  for (int i = 0; i < nc; ++i) {
    const double row_scale = (i % 3 == 0) ? 0.01 : (i % 3 == 1 ? 1.0 : 30.0);
    for (int j = 0; j < nv; ++j) qp.G(i, j) = row_scale * g(rng);
    for (int j = 0; j < n; ++j) qp.E(i, j) = g(rng);
    qp.W[i] = 1.0 + std::abs(g(rng));
  }
  qp.theta_min = Eigen::VectorXd::Constant(n, -1.0);
  qp.theta_max = Eigen::VectorXd::Constant(n, 1.0);
  const ScaledMpqp sp = scale_mpqp(qp);

  const std::vector<int> active = {0, 2, 3, 5, 6};
  const ActiveMaps maps = active_maps(sp, active);
  ASSERT_TRUE(maps.independent);
  const Eigen::Index a = static_cast<Eigen::Index>(active.size());
  Eigen::MatrixXd GA(a, nv), BA(a, 1 + n);
  for (Eigen::Index r = 0; r < a; ++r) {
    const int i = active[static_cast<std::size_t>(r)];
    GA.row(r) = sp.Ghat.row(i);
    BA(r, 0) = sp.w[i];
    BA.row(r).tail(n) = sp.S.row(i);
  }
  const Eigen::MatrixXd gram = GA * GA.transpose();
  const Eigen::MatrixXd mu = gram.ldlt().solve(BA);  // y = GA' mu, lambda = -mu
  const double scale = BA.cwiseAbs().maxCoeff();
  EXPECT_LT((maps.Y - GA.transpose() * mu).cwiseAbs().maxCoeff(), 1e-10 * scale);
  EXPECT_LT((maps.Lam + mu).cwiseAbs().maxCoeff(), 1e-10 * mu.cwiseAbs().maxCoeff());
  EXPECT_LT((GA * maps.Y - BA).cwiseAbs().maxCoeff(), 1e-10 * scale);

  // A dependent set (a row twice) is reported, not solved.
  MpQp dup = qp;
  dup.G.row(1) = 2.0 * qp.G.row(0);
  EXPECT_FALSE(active_maps(scale_mpqp(dup), {0, 1}).independent);
}

}  // namespace
}  // namespace plcbc
