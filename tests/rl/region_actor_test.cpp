// The region-sparse PLCBC actor: lazy soft target updates equal dense ones, per-region Adam
// equals a standalone Adam on each region, untouched regions stay bit for bit, a checkpoint
// restores the whole state, and acting locates as the clone's location network.
#include "rl/region_actor.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <random>
#include <sstream>

#include "clone/build_clone.h"
#include "pwa/synthetic_laws.h"
#include "rl/nn.h"

namespace plcbc::rl {
namespace {

constexpr double kTau = 0.05;
constexpr double kExact = 1e-12;  // closed form vs. repeated soft updates: rounding only

/// Uniform in [-scale, scale], from `rng` (reproducible across calls, unlike Eigen's Random).
nn::Mat<double> random_matrix(Eigen::Index rows, Eigen::Index cols, std::mt19937_64& rng,
                              double scale = 1.0) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return nn::Mat<double>::NullaryExpr(rows, cols, [&] { return u(rng); });
}

struct Case {
  PwaLaw law = synthetic::separable_law(2);
  PlcbcNetwork clone = build_clone(law);
  int64_t n = clone->n_inputs(), m = clone->n_outputs(), regions = clone->n_regions();
  OffPolicyConfig cfg;
  std::mt19937_64 init{4};

  RegionActor make() {
    cfg.tau = kTau;
    const ActionBox box = make_action_box(Eigen::VectorXd::Constant(m, -10),
                                          Eigen::VectorXd::Constant(m, 10), 0.1, "test");
    return RegionActor(cfg, box, clone, std::make_shared<const PointLocator>(law),
                       static_cast<int>(n), init);
  }
  /// A batch of the given regions at random states (next state and region the same).
  Batch batch(const std::vector<int64_t>& rows, std::mt19937_64& rng) const {
    Batch b;
    const auto k = static_cast<Eigen::Index>(rows.size());
    b.x = random_matrix(n, k, rng, 0.5);
    b.next_x = b.x;
    b.state_action = nn::Mat<float>::Zero(n + m, k);
    b.state_action.topRows(n) = b.x.cast<float>();
    b.next_state = b.state_action.topRows(n);
    b.region = b.next_region = rows;
    return b;
  }
  /// Region r's target law read through target_actions: x = 0 gives g, x = e_j adds column j.
  Eigen::VectorXd target_of(RegionActor& a, int64_t r) const {
    Batch b;
    b.next_x = nn::Mat<double>::Zero(n, n + 1);
    for (int64_t j = 0; j < n; ++j) b.next_x(j, j + 1) = 1.0;
    b.next_state = b.next_x.cast<float>();
    b.next_region.assign(static_cast<std::size_t>(n + 1), r);
    nn::Mat<double> u2;
    a.target_actions(b, u2);
    Eigen::VectorXd out(m * n + m);
    for (int64_t j = 0; j < n; ++j) out.segment(j * m, m) = u2.col(j + 1) - u2.col(0);
    out.tail(m) = u2.col(0);
    return out;
  }
};

Eigen::VectorXd law_of(const RegionActor& a, int64_t r) {
  const Eigen::MatrixXd F = a.weight(r);
  Eigen::VectorXd v(F.size() + F.rows());
  v << Eigen::Map<const Eigen::VectorXd>(F.data(), F.size()), a.bias(r);
  return v;
}

/// `steps` actor steps on random regions of the lower half with random dL/dmu; `before` sees
/// each step's gradient before it is applied, `after` runs after it.
template <class Before, class After>
void random_steps(Case& c, RegionActor& a, int steps, Before before, After after) {
  std::mt19937_64 rng(3);
  for (int t = 0; t < steps; ++t) {
    std::vector<int64_t> rows;
    for (int k = 0; k < 3; ++k) rows.push_back(static_cast<int64_t>(rng() % (c.regions / 2)));
    const Batch b = c.batch(rows, rng);
    a.mean(b);
    const nn::Mat<double> dmu = random_matrix(c.m, 3, rng);
    before(a.gradient(dmu));
    a.learn(dmu);
    after();
  }
}
void random_steps(Case& c, RegionActor& a, int steps) {
  random_steps(c, a, steps, [](const RegionActor::Gradient&) {}, [] {});
}

TEST(RegionActor, LazyTargetsEqualDenseSoftUpdates) {
  Case c;
  RegionActor a = c.make();
  std::vector<Eigen::VectorXd> dense;
  for (int64_t r = 0; r < c.regions; ++r) dense.push_back(law_of(a, r));
  // The dense rule, target <- tau p + (1 - tau) target for every region after every step.
  random_steps(c, a, 40, [](const RegionActor::Gradient&) {}, [&] {
    for (int64_t r = 0; r < c.regions; ++r)
      dense[static_cast<std::size_t>(r)] =
          kTau * law_of(a, r) + (1 - kTau) * dense[static_cast<std::size_t>(r)];
  });
  for (int64_t r = 0; r < c.regions; ++r)
    EXPECT_LT((c.target_of(a, r) - dense[static_cast<std::size_t>(r)]).cwiseAbs().maxCoeff(),
              kExact)
        << "region " << r;
}

TEST(RegionActor, PerRegionAdamEqualsAStandaloneAdamAndOthersStayPut) {
  Case c;
  RegionActor a = c.make();
  const int64_t watched = 1;
  std::vector<Eigen::VectorXd> before;
  for (int64_t r = 0; r < c.regions; ++r) before.push_back(law_of(a, r));
  nn::Vec<double> ref = before[watched];
  nn::Adam<double> opt = nn::make_adam<double>(ref.size(), c.cfg.actor_lr);
  random_steps(c, a, 30, [&](const RegionActor::Gradient& g) {
    const auto it = std::find(g.regions.begin(), g.regions.end(), watched);
    if (it == g.regions.end()) return;  // a standalone learner of the region sees only its steps
    const nn::Vec<double> grad = g.params.col(it - g.regions.begin());
    nn::adam_step(opt, ref, grad);
  }, [] {});
  ASSERT_GT(a.adam_steps(watched), 0);
  EXPECT_EQ(a.adam_steps(watched), opt.step);
  EXPECT_LT((law_of(a, watched) - ref).cwiseAbs().maxCoeff(), kExact);
  // Regions never in a batch (the upper half) are untouched, bit for bit.
  for (int64_t r = c.regions / 2; r < c.regions; ++r) {
    EXPECT_EQ(law_of(a, r), before[static_cast<std::size_t>(r)]) << "region " << r;
    EXPECT_EQ(a.adam_steps(r), 0);
  }
}

TEST(RegionActor, CheckpointRestoresTheWholeState) {
  Case c;
  c.cfg.residual_hidden = 4;
  RegionActor a = c.make();
  random_steps(c, a, 10);
  torch::serialize::OutputArchive out;
  a.save(out);
  std::ostringstream bytes;
  out.save_to(bytes);
  RegionActor b = c.make();
  std::istringstream in_bytes(bytes.str());
  torch::serialize::InputArchive in;
  in.load_from(in_bytes);
  b.load(in);
  for (int64_t r = 0; r < c.regions; ++r) {
    EXPECT_EQ(law_of(a, r), law_of(b, r));
    EXPECT_EQ(a.adam_steps(r), b.adam_steps(r));
    EXPECT_EQ(c.target_of(a, r), c.target_of(b, r));
  }
  // The same next steps from both: moments, clocks and h restored as well.
  random_steps(c, a, 5);
  random_steps(c, b, 5);
  for (int64_t r = 0; r < c.regions; ++r) EXPECT_EQ(law_of(a, r), law_of(b, r));
}

TEST(RegionActor, ActingLocatesAsTheLocationNetwork) {
  const PwaLaw law = synthetic::kuhn_law(2, 3);
  const PointLocator locator(law);
  auto clone = build_clone(law);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> box(-1.5, 1.5);  // beyond the [-1, 1] domain too
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector2d x(box(rng), box(rng));
    const auto xt = torch::tensor({x[0], x[1]}, torch::kDouble).view({1, 2});
    EXPECT_EQ(locator.safe_region(x), clone->region_index(xt).item<int64_t>()) << x.transpose();
  }
}

}  // namespace
}  // namespace plcbc::rl
