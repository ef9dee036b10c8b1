// The dense LP (mpqp/dense_lp.h) against closed forms and against CLP (mpqp/lp.h, an
// independent simplex code) on random polytopes, including the degenerate cases of the
// Chebyshev LPs: a centre that is not unique (slabs), a degenerate optimal vertex, duplicate
// rows, unbounded and empty sets, thin sets.
#include "mpqp/dense_lp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "common/tolerances.h"
#include "mpqp/lp.h"
#include "mpqp/polytope.h"

namespace plcbc::dense_lp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The Chebyshev LP of {x : H x <= k} (rows of any norm) as max e_{n+1}' [x; r].
struct ChebyshevLp {
  Eigen::MatrixXd A;
  Eigen::VectorXd b, c, y0;
};
ChebyshevLp chebyshev_lp(const Eigen::MatrixXd& H, const Eigen::VectorXd& k,
                         const Eigen::VectorXd& x0) {
  const Eigen::Index n = H.cols();
  ChebyshevLp lp;
  lp.A.resize(H.rows(), n + 1);
  lp.A << H, H.rowwise().norm();
  lp.b = k;
  lp.c = Eigen::VectorXd::Unit(n + 1, n);
  lp.y0.resize(n + 1);
  lp.y0 << x0, ((k - H * x0).array() / H.rowwise().norm().array()).minCoeff();
  return lp;
}

// CLP's answer to the same LP with r free (the oracle).
lp::LpResult clp_chebyshev(const ChebyshevLp& c) {
  const Eigen::Index p = c.A.cols();
  return lp::solve_lp(-c.c, c.A, c.b, Eigen::VectorXd::Constant(p, -kInf),
                      Eigen::VectorXd::Constant(p, kInf));
}

// The point is a valid Chebyshev centre of radius r: every row's slack is at least r |H_i|.
void expect_ball_fits(const Eigen::MatrixXd& H, const Eigen::VectorXd& k, const Eigen::VectorXd& y,
                      double tol) {
  const Eigen::Index n = H.cols();
  const Eigen::VectorXd slack = k - H * y.head(n);
  for (Eigen::Index i = 0; i < H.rows(); ++i) {
    EXPECT_GE(slack[i], y[n] * H.row(i).norm() - tol) << "row " << i;
  }
}

TEST(DenseLp, UnitSquareAndTriangleClosedForms) {
  Eigen::MatrixXd H(4, 2);
  H << 1, 0, -1, 0, 0, 1, 0, -1;
  const Eigen::Vector4d k(1, 0, 1, 0);  // [0, 1]^2: centre (0.5, 0.5), radius 0.5
  ChebyshevLp c = chebyshev_lp(H, k, Eigen::Vector2d::Zero());
  Result r = maximise(c.A, c.b, c.c, c.y0);
  ASSERT_EQ(r.status, Status::Optimal);
  EXPECT_NEAR(r.y[2], 0.5, 1e-12);
  EXPECT_NEAR(r.y[0], 0.5, 1e-12);
  EXPECT_NEAR(r.y[1], 0.5, 1e-12);

  // x, y >= 0, x + y <= 1: the right triangle with legs 1 has inradius (1 + 1 - sqrt 2) / 2.
  Eigen::MatrixXd T(3, 2);
  T << -1, 0, 0, -1, 1, 1;
  c = chebyshev_lp(T, Eigen::Vector3d(0, 0, 1), Eigen::Vector2d(5, -3));
  r = maximise(c.A, c.b, c.c, c.y0);
  ASSERT_EQ(r.status, Status::Optimal);
  const double inradius = (2.0 - std::sqrt(2.0)) / 2.0;
  EXPECT_NEAR(r.y[2], inradius, 1e-12);
  EXPECT_NEAR(r.y[0], inradius, 1e-12);
  EXPECT_NEAR(r.y[1], inradius, 1e-12);
}

TEST(DenseLp, RandomPolytopesAgreeWithClp) {
  std::mt19937_64 rng(20261217);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Index n = 1 + static_cast<Eigen::Index>(trial % 12);
    const Eigen::Index m = n + 1 + static_cast<Eigen::Index>(uniform(rng) * 60);
    Eigen::MatrixXd H(m, n);
    for (Eigen::Index i = 0; i < m; ++i) {
      for (Eigen::Index j = 0; j < n; ++j) H(i, j) = normal(rng);
      H.row(i) *= (trial % 3 == 0 ? 1.0 + 9.0 * uniform(rng) : 1.0) / H.row(i).norm();
    }
    Eigen::VectorXd inside(n);
    for (Eigen::Index j = 0; j < n; ++j) inside[j] = normal(rng);
    Eigen::VectorXd k = H * inside;
    for (Eigen::Index i = 0; i < m; ++i) k[i] += 0.01 + uniform(rng);
    // Bounded: add the box |x_j - inside_j| <= 3 as rows.
    Eigen::MatrixXd Hb(m + 2 * n, n);
    Eigen::VectorXd kb(m + 2 * n);
    Hb << H, Eigen::MatrixXd::Identity(n, n), -Eigen::MatrixXd::Identity(n, n);
    kb << k, (inside.array() + 3.0).matrix(), (3.0 - inside.array()).matrix();
    const ChebyshevLp c = chebyshev_lp(Hb, kb, Eigen::VectorXd::Zero(n));
    const Result r = maximise(c.A, c.b, c.c, c.y0);
    const lp::LpResult oracle = clp_chebyshev(c);
    ASSERT_EQ(oracle.status, lp::LpStatus::Optimal) << "trial " << trial;
    ASSERT_EQ(r.status, Status::Optimal) << "trial " << trial;
    EXPECT_NEAR(r.y[n], oracle.x[n], 1e-9 * (1.0 + oracle.x[n])) << "trial " << trial;
    expect_ball_fits(Hb, kb, r.y, 1e-9);
  }
}

TEST(DenseLp, NonUniqueCentreOfASlabIsAValidCentre) {
  // |x_1| <= 1 and |x_2| <= 10 (2D), then a 5D slab: the radius is 1, the centre is any point
  // with |x_1| = 0 and the other coordinates 1 inside their bounds. CLP and the dense LP may
  // pick different centres; both must be valid and have the same radius.
  for (Eigen::Index n : {2, 5}) {
    Eigen::MatrixXd H(2 * n, n);
    H << Eigen::MatrixXd::Identity(n, n), -Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd k = Eigen::VectorXd::Constant(2 * n, 10.0);
    k[0] = k[n] = 1.0;
    const ChebyshevLp c = chebyshev_lp(H, k, Eigen::VectorXd::Constant(n, 0.3));
    const Result r = maximise(c.A, c.b, c.c, c.y0);
    ASSERT_EQ(r.status, Status::Optimal);
    EXPECT_NEAR(r.y[n], 1.0, 1e-12);
    EXPECT_NEAR(r.y[0], 0.0, 1e-12);
    expect_ball_fits(H, k, r.y, 1e-12);
    EXPECT_NEAR(clp_chebyshev(c).x[n], 1.0, 1e-9);
  }
}

TEST(DenseLp, DegenerateOptimalVertexAndDuplicateRows) {
  // A square pyramid in 3D: base z >= 0 on [-1,1]^2 and four sides through the apex (0,0,1).
  // The inscribed ball touches all five faces: five rows tight at a vertex of the 4-variable
  // LP (degenerate). Radius by symmetry: the side x + z <= 1 (normal (1,0,1)/sqrt2) at the
  // centre (0,0,r): (1 - r) / sqrt2 = r, r = 1 / (1 + sqrt2). Each row twice (duplicates).
  Eigen::MatrixXd H(10, 3);
  H << 0, 0, -1, 1, 0, 1, -1, 0, 1, 0, 1, 1, 0, -1, 1,  //
      0, 0, -1, 1, 0, 1, -1, 0, 1, 0, 1, 1, 0, -1, 1;
  Eigen::VectorXd k(10);
  k << 0, 1, 1, 1, 1, 0, 1, 1, 1, 1;
  const ChebyshevLp c = chebyshev_lp(H, k, Eigen::Vector3d(0.2, -0.1, 0.05));
  const Result r = maximise(c.A, c.b, c.c, c.y0);
  ASSERT_EQ(r.status, Status::Optimal);
  const double radius = 1.0 / (1.0 + std::sqrt(2.0));
  EXPECT_NEAR(r.y[3], radius, 1e-12);
  EXPECT_NEAR(r.y[0], 0.0, 1e-12);
  EXPECT_NEAR(r.y[1], 0.0, 1e-12);
  EXPECT_NEAR(r.y[2], radius, 1e-12);
}

TEST(DenseLp, UnboundedAndEmptyAndThin) {
  // Half-plane x_1 <= 1: the ball grows without bound.
  Eigen::MatrixXd H(1, 2);
  H << 1, 0;
  ChebyshevLp c = chebyshev_lp(H, Eigen::VectorXd::Ones(1), Eigen::Vector2d::Zero());
  EXPECT_EQ(maximise(c.A, c.b, c.c, c.y0).status, Status::Unbounded);

  // Empty: x >= 1 and x <= -1. With r free the LP's optimum is r = -1 (CLP agrees);
  // chebyshev_ball (r >= 0) reports no ball.
  Eigen::MatrixXd E(2, 1);
  E << -1, 1;
  const Eigen::Vector2d ke(-1, -1);
  c = chebyshev_lp(E, ke, Eigen::VectorXd::Zero(1));
  Result r = maximise(c.A, c.b, c.c, c.y0);
  ASSERT_EQ(r.status, Status::Optimal);
  EXPECT_NEAR(r.y[1], -1.0, 1e-12);
  EXPECT_NEAR(clp_chebyshev(c).x[1], -1.0, 1e-9);
  std::size_t n_lps = 0;
  const Eigen::VectorXd inf = Eigen::VectorXd::Constant(1, kInf);
  EXPECT_FALSE(lp::chebyshev_ball(E, ke, -inf, inf, n_lps).feasible);

  // Thin: 0 <= x_1 <= 1e-7 in [-1,1]^3: radius 5e-8, below tol::kRecheckRadius. The dense
  // answer is certified (optimal, and the ball verified to fit the rows), so chebyshev_ball
  // takes it: one LP, no CLP recheck (which would count 3), and CLP agrees.
  Eigen::MatrixXd S(6, 3);
  S << Eigen::Matrix3d::Identity(), -Eigen::Matrix3d::Identity();
  Eigen::VectorXd ks = Eigen::VectorXd::Ones(6);
  ks[0] = 1e-7;
  ks[3] = 0.0;
  c = chebyshev_lp(S, ks, Eigen::Vector3d(0.5, 0.5, 0.5));
  r = maximise(c.A, c.b, c.c, c.y0);
  ASSERT_EQ(r.status, Status::Optimal);
  EXPECT_NEAR(r.y[3], 5e-8, 1e-15);
  EXPECT_NEAR(r.y[0], 5e-8, 1e-15);
  const Eigen::VectorXd inf3 = Eigen::VectorXd::Constant(3, kInf);
  EXPECT_NEAR(clp_chebyshev(c).x[3], 5e-8, 1e-12);
  n_lps = 0;
  const lp::ChebyshevBall ball = lp::chebyshev_ball(S, ks, -inf3, inf3, n_lps);
  ASSERT_TRUE(ball.feasible);
  EXPECT_EQ(n_lps, 1u);
  EXPECT_NEAR(ball.radius, 5e-8, 1e-15);
  EXPECT_LE((S * ball.center).array().maxCoeff() - 1e-7 + ball.radius, 0.0);

  // A slab of width 0 (x_1 = 0) has no positive radius: it is left to CLP and its recheck
  // (more than one LP), which reports no ball or a radius at its round-off (2e-12 here).
  ks[0] = 0.0;
  n_lps = 0;
  const lp::ChebyshevBall flat = lp::chebyshev_ball(S, ks, -inf3, inf3, n_lps);
  EXPECT_GT(n_lps, 1u);
  EXPECT_TRUE(!flat.feasible || flat.radius <= 1e-9);
}

TEST(DenseLp, TooManyVariablesIsLeftToTheCaller) {
  const Eigen::Index p = kMaxVariables + 1;
  const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(p, p);
  const Result r =
      maximise(A, Eigen::VectorXd::Ones(p), Eigen::VectorXd::Ones(p), Eigen::VectorXd::Zero(p));
  EXPECT_EQ(r.status, Status::Failed);
}

TEST(DenseLp, GeneralObjectiveAgreesWithClp) {
  // max c'y over random bounded polytopes (not Chebyshev-shaped): optimal value equal to CLP's.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Index p = 2 + trial % 8, m = 3 * p;
    Eigen::MatrixXd A(m + 2 * p, p);
    for (Eigen::Index i = 0; i < m; ++i) {
      for (Eigen::Index j = 0; j < p; ++j) A(i, j) = normal(rng);
    }
    A.bottomRows(2 * p) << Eigen::MatrixXd::Identity(p, p), -Eigen::MatrixXd::Identity(p, p);
    Eigen::VectorXd b = Eigen::VectorXd::Ones(m + 2 * p);
    b.head(m) += A.topRows(m).rowwise().norm() * 0.1;
    Eigen::VectorXd c(p);
    for (Eigen::Index j = 0; j < p; ++j) c[j] = normal(rng);
    const Result r = maximise(A, b, c, Eigen::VectorXd::Zero(p));
    const lp::LpResult oracle = lp::solve_lp(-c, A, b, Eigen::VectorXd::Constant(p, -kInf),
                                             Eigen::VectorXd::Constant(p, kInf));
    ASSERT_EQ(oracle.status, lp::LpStatus::Optimal);
    ASSERT_EQ(r.status, Status::Optimal) << "trial " << trial;
    EXPECT_NEAR(c.dot(r.y), -oracle.objective, 1e-9 * (1.0 + std::abs(oracle.objective)));
    EXPECT_LE((A * r.y - b).maxCoeff(), 1e-9);
  }
}

}  // namespace
}  // namespace plcbc::dense_lp
