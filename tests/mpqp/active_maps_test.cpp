// active_maps against the closed forms: Ghat_A y = b_A(theta) with y the minimum-norm solution
// (in the row space of Ghat_A), lambda = -(Ghat_A Ghat_A')^{-1} b_A(theta). The active rows
// have very different norms so that the column-pivoted QR does reorder them.
#include <gtest/gtest.h>

#include <deque>
#include <random>
#include <set>
#include <string>

#include "control/condense.h"
#include "control/problem_yaml.h"
#include "mpqp/neighbours.h"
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

  // kkt_at solves for b_A(theta) alone: the maps' values at theta, up to round-off.
  std::uniform_real_distribution<double> box(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd theta(n);
    for (int j = 0; j < n; ++j) theta[j] = box(rng);
    const KktPoint direct = kkt_at(sp, active, theta);
    const KktPoint from_maps = kkt_at(sp, maps, theta);
    ASSERT_TRUE(direct.independent);
    EXPECT_EQ(direct.optimal, from_maps.optimal);
    EXPECT_LT((direct.z - from_maps.z).cwiseAbs().maxCoeff(), 1e-10 * scale);
    EXPECT_LT((direct.lambda - from_maps.lambda).cwiseAbs().maxCoeff(),
              1e-10 * mu.cwiseAbs().maxCoeff());
  }

  // A dependent set (a row twice) is reported, not solved.
  MpQp dup = qp;
  dup.G.row(1) = 2.0 * qp.G.row(0);
  EXPECT_FALSE(active_maps(scale_mpqp(dup), {0, 1}).independent);
  EXPECT_FALSE(kkt_at(scale_mpqp(dup), {0, 1}, Eigen::VectorXd::Zero(n)).independent);
}

// build_region keeps the region's maps for cross_facets (the QPs' warm starts): they must be
// the maps active_maps computes afresh, bit for bit, and the crossings made with them the
// crossings made without. Checked on the first 400 regions met across facets from the
// unconstrained one of mass_spring_2m_n4.
TEST(ActiveMaps, KeptByBuildRegionEqualTheRecomputedOnes) {
  const MpcProblem p =
      load_problem(std::string(PLCBC_SOURCE_DIR) + "/configs/mass_spring_2m_n4.yaml");
  const ScaledMpqp sp = scale_mpqp(condense(p));
  std::deque<std::vector<int>> queue = {{}};
  std::set<std::vector<int>> seen = {{}};
  int regions = 0, warm_started = 0;
  while (!queue.empty() && regions < 400) {
    const std::vector<int> active = queue.front();
    queue.pop_front();
    const BuildResult b = build_region(sp, active, lp::RedundancyTest::Ldp);
    if (b.status != BuildStatus::Ok) continue;
    ++regions;
    const ActiveMaps fresh = active_maps(sp, active);
    ASSERT_TRUE(b.maps.independent);
    ASSERT_TRUE(fresh.independent);
    ASSERT_EQ(b.maps.Y.rows(), fresh.Y.rows());
    ASSERT_EQ(b.maps.Y.cols(), fresh.Y.cols());
    ASSERT_EQ(b.maps.Lam.rows(), fresh.Lam.rows());
    ASSERT_EQ(b.maps.Lam.cols(), fresh.Lam.cols());
    EXPECT_TRUE((b.maps.Y.array() == fresh.Y.array()).all());
    EXPECT_TRUE((b.maps.Lam.array() == fresh.Lam.array()).all());
    const KktPoint kept = kkt_at(sp, b.maps, b.region.center);
    const KktPoint again = kkt_at(sp, active, b.region.center);
    EXPECT_TRUE(kept.optimal);
    EXPECT_EQ(kept.optimal, again.optimal);
    // kkt_at(sp, active, theta) factorises afresh and solves for b_A(theta) alone: equal up to
    // round-off.
    ASSERT_EQ(kept.z.size(), again.z.size());
    ASSERT_EQ(kept.lambda.size(), again.lambda.size());
    EXPECT_LT((kept.z - again.z).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + again.z.cwiseAbs().maxCoeff()));
    if (again.lambda.size() > 0) {
      EXPECT_LT((kept.lambda - again.lambda).cwiseAbs().maxCoeff(),
                1e-12 * (1.0 + again.lambda.cwiseAbs().maxCoeff()));
    }
    const std::vector<FacetCrossing> with = cross_facets(sp, b.region, &b.maps);
    const std::vector<FacetCrossing> without = cross_facets(sp, b.region);
    ASSERT_EQ(with.size(), without.size());
    for (std::size_t f = 0; f < with.size(); ++f) {
      EXPECT_EQ(with[f].kind, without[f].kind);
      EXPECT_EQ(with[f].active, without[f].active);
      EXPECT_EQ(with[f].has_thin_guess, without[f].has_thin_guess);
      warm_started += with[f].has_thin_guess;
      if (with[f].kind == CrossingKind::Neighbour && seen.insert(with[f].active).second) {
        queue.push_back(with[f].active);
      }
    }
  }
  EXPECT_EQ(regions, 400);
  EXPECT_GT(warm_started, 10);  // crossings that took the QP path, with the kept maps
}

}  // namespace
}  // namespace plcbc
