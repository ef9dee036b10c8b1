// MPC formulations compiled into a general mpQP: the compiled cost and constraints equal the
// formulation's, evaluated by simulating the dynamics, for random inputs and parameters.
#include "control/mpc_formulation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

#include "common/errors.h"
#include "control/problem_file.h"

namespace plcbc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

MpcProblem plant() {
  MpcProblem p;
  p.name = "di";
  p.A = (Eigen::MatrixXd(2, 2) << 1, 0.5, 0, 1).finished();
  p.B = (Eigen::MatrixXd(2, 1) << 0.125, 0.5).finished();
  p.c = (Eigen::VectorXd(2) << 0.01, 0).finished();
  p.Q = Eigen::MatrixXd::Identity(2, 2);
  p.R = Eigen::MatrixXd::Constant(1, 1, 0.1);
  p.horizon = 3;
  p.x_min = (Eigen::VectorXd(2) << -3, -kInf).finished();
  p.x_max = (Eigen::VectorXd(2) << 3, 2).finished();
  p.u_min = Eigen::VectorXd::Constant(1, -1);
  p.u_max = Eigen::VectorXd::Constant(1, 1);
  p.theta_min = Eigen::VectorXd::Constant(2, -2);
  p.theta_max = Eigen::VectorXd::Constant(2, 2);
  validate(p);
  return p;
}

MpcFormulation everything() {
  MpcFormulation form;
  OutputTracking t;
  t.C = (Eigen::MatrixXd(1, 2) << 1, 0.2).finished();
  t.weight = Eigen::MatrixXd::Constant(1, 1, 10);
  t.y_min = Eigen::VectorXd::Constant(1, -2.5);
  t.y_max = Eigen::VectorXd::Constant(1, kInf);
  t.reference_min = Eigen::VectorXd::Constant(1, -1);
  t.reference_max = Eigen::VectorXd::Constant(1, 1);
  form.tracking = t;
  InputRate r;
  r.weight = Eigen::MatrixXd::Constant(1, 1, 0.3);
  r.du_min = Eigen::VectorXd::Constant(1, -0.4);
  r.du_max = Eigen::VectorXd::Constant(1, 0.5);
  r.previous_min = Eigen::VectorXd::Constant(1, -1);
  r.previous_max = Eigen::VectorXd::Constant(1, 1);
  form.rate = r;
  form.soft = SoftStates{50.0, 2.0};
  return form;
}

struct Simulated {
  double cost = 0.0;
  std::vector<double> constraints;  // lhs - bound of every finite bound (<= 0 is satisfied)
};

// The formulation by its definition: roll the dynamics out and add up.
Simulated simulate(const MpcProblem& p, const MpcFormulation& form, const Eigen::VectorXd& z,
                   const Eigen::VectorXd& theta) {
  const int n = p.nx(), m = p.nu(), N = p.horizon;
  const OutputTracking& t = *form.tracking;
  const InputRate& rt = *form.rate;
  const Eigen::VectorXd x0 = theta.head(n), r = theta.segment(n, 1), prev = theta.tail(m);
  const double e = z(N * m);
  Simulated s;
  Eigen::VectorXd x = x0, u_before = prev;
  auto bound = [&](double v, double lo, double hi) {
    if (std::isfinite(hi)) s.constraints.push_back(v - hi);
    if (std::isfinite(lo)) s.constraints.push_back(lo - v);
  };
  for (int k = 0; k < N; ++k) {
    const Eigen::VectorXd u = z.segment(k * m, m), du = u - u_before;
    s.cost += u.dot(p.R * u) + du.dot(rt.weight * du);
    for (int j = 0; j < m; ++j) {
      bound(u(j), p.u_min(j), p.u_max(j));
      bound(du(j), rt.du_min(j), rt.du_max(j));
    }
    x = p.A * x + p.B * u + p.c;
    const Eigen::VectorXd y = t.C * x - r;
    s.cost += y.dot(t.weight * y);
    for (int j = 0; j < n; ++j) bound(x(j), p.x_min(j) - e, p.x_max(j) + e);
    for (int j = 0; j < y.size(); ++j) bound((t.C * x)(j), t.y_min(j), t.y_max(j));
    u_before = u;
  }
  s.cost += form.soft->linear * e + form.soft->quadratic * e * e;
  s.constraints.push_back(-e);
  return s;
}

TEST(MpcFormulation, CompiledCostAndConstraintsEqualTheSimulatedFormulation) {
  const MpcProblem p = plant();
  const MpcFormulation form = everything();
  const MpqpProblem g = compile_mpc(p, form);
  ASSERT_EQ(g.n_parameters(), 4);  // x (2), r (1), u_{-1} (1)
  ASSERT_EQ(g.n_vars(), 4);        // u_0..u_2, the slack
  EXPECT_EQ(g.output, 1);
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> unif(-1.5, 1.5);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd theta(4), z1(4), z2(4);
    for (int i = 0; i < 4; ++i) theta(i) = unif(gen), z1(i) = unif(gen), z2(i) = unif(gen);
    z1(3) = std::abs(z1(3)), z2(3) = std::abs(z2(3));
    const Simulated s1 = simulate(p, form, z1, theta), s2 = simulate(p, form, z2, theta);
    auto compiled = [&](const Eigen::VectorXd& z) {
      return 0.5 * z.dot(g.H * z) + (g.f + g.F * theta).dot(z);
    };
    // Equal up to a constant in z: the differences between two inputs agree.
    EXPECT_NEAR(s1.cost - s2.cost, compiled(z1) - compiled(z2), 1e-9 * (1 + std::abs(s1.cost)));
    std::vector<double> rows(g.A.rows());
    for (Eigen::Index i = 0; i < g.A.rows(); ++i)
      rows[i] = g.A.row(i).dot(z1) - g.b(i) - g.B.row(i).dot(theta);
    std::vector<double> sim = s1.constraints;
    ASSERT_EQ(rows.size(), sim.size());
    std::sort(rows.begin(), rows.end());
    std::sort(sim.begin(), sim.end());
    for (std::size_t i = 0; i < rows.size(); ++i) EXPECT_NEAR(rows[i], sim[i], 1e-12 * 10);
  }
}

TEST(MpcFormulation, WithoutFormulationKeysTheCostIsTheRegulators) {
  // Only a rate cost: the state part must be the regulator's cost (Q on x_1..x_{N-1}, none on
  // x_N for terminal none), so with a zero rate weight H equals condense's.
  const MpcProblem p = plant();
  MpcFormulation form;
  InputRate r;
  r.weight = Eigen::MatrixXd::Zero(1, 1);
  r.du_min = Eigen::VectorXd::Constant(1, -kInf);
  r.du_max = Eigen::VectorXd::Constant(1, kInf);
  r.previous_min = Eigen::VectorXd::Constant(1, -1);
  r.previous_max = Eigen::VectorXd::Constant(1, 1);
  form.rate = r;
  const MpqpProblem g = compile_mpc(p, form);
  const MpQp c = condense(p);
  EXPECT_LT((g.H - c.H).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((g.F.leftCols(2) - c.F.transpose()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_TRUE(g.F.rightCols(1).isZero());
  EXPECT_LT((g.f - c.f).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(g.A.rows(), c.G.rows());
}

TEST(MpcFormulation, FileKeysCompileAndBadOnesNameTheField) {
  const std::string base = R"(
name: tracked
A: [[1, 0.5], [0, 1]]
B: [[0.125], [0.5]]
Q: [1, 1]
R: 0.1
horizon: 3
x_min: [-3, -3]
x_max: [3, 3]
u_min: [-1]
u_max: [1]
)";
  const ParametricProblem pp = parse_problem_file(base + R"(
tracking: {C: [[1, 0]], weight: 10, y_min: [-2], y_max: [2], reference_box: {min: [-1], max: [1]}}
rate: {weight: 0.3, du_min: [-0.4], du_max: [0.4]}
soft_states: {linear: 100}
)",
                                                  "t.yaml");
  ASSERT_NE(pp.general(), nullptr);
  EXPECT_EQ(pp.n_parameters(), 4);
  EXPECT_EQ(pp.general()->theta_max(3), 1.0);  // the previous input's box: the u bounds
  EXPECT_EQ(pp.n_outputs(), 1);
  auto expect_error = [&](const std::string& extra, const std::string& needle) {
    try {
      parse_problem_file(base + extra, "t.yaml");
      FAIL() << extra;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error("tracking: {C: [[1, 0, 0]], weight: 1}\n", "tracking.C");
  expect_error("tracking: {weight: [[1, 2], [3, 4]]}\n", "tracking.weight");
  expect_error("tracking: {weight: 1, typo: 1}\n", "tracking.typo");
  expect_error("rate: {du_min: [-1, 1]}\n", "rate.du");
  expect_error("rate: {weight: -1}\n", "rate.weight");
  expect_error("soft_states: {linear: 0}\n", "soft_states.linear");
  expect_error("tracking: {weight: [1, 1], reference_box: {min: [1, 1], max: [0, 2]}}\n",
               "tracking.reference_box");
  // Beyond kMaxProblemMagnitude (1e12), as the MPC fields.
  expect_error("tracking: {C: [[1e13, 0]], weight: 1}\n", "field 'tracking.C' has the entry");
  expect_error("rate: {weight: 1, du_max: [1e20]}\n", "field 'rate.du_max' has the entry");
  expect_error("soft_states: {linear: 1e300}\n", "field 'soft_states.linear' has the entry");
}

}  // namespace
}  // namespace plcbc
