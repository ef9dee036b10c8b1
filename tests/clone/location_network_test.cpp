#include "clone/location_network.h"

#include <gtest/gtest.h>

#include "clone/build_clone.h"
#include "clone/verify_clone.h"
#include "common/errors.h"
#include "common/tolerances.h"
#include "pwa/locate.h"
#include "pwa/synthetic_laws.h"
#include "test_laws.h"
#include "torch_eigen.h"

namespace plcbc {
namespace {

using test::to_batch;

std::vector<int64_t> to_vector(const torch::Tensor& t) {
  auto c = t.contiguous();
  return {c.data_ptr<int64_t>(), c.data_ptr<int64_t>() + c.numel()};
}

/// The network's region for each column of X and the law's own safe answer
/// (safe_region_sequential: clip to the box, locate, else least violation there) must be
/// identical, and so must `inside`.
void expect_same_regions(const PwaLaw& law, const Eigen::MatrixXd& X) {
  PlcbcNetwork net = build_clone(law);
  const auto loc = net->location->locate(to_batch(X));
  const auto region = to_vector(loc.region);
  for (Eigen::Index s = 0; s < X.cols(); ++s) {
    bool inside = false;
    const int expected = safe_region_sequential(law, X.col(s), &inside);
    ASSERT_EQ(region[static_cast<std::size_t>(s)], expected) << "state " << X.col(s).transpose();
    ASSERT_EQ(loc.inside[s].item<bool>(), inside) << "state " << X.col(s).transpose();
  }
}

TEST(LocationNetwork, MatchesLawOnRandomStates1d) {
  expect_same_regions(test::law_1d(), test::uniform_states(1, 2000, 5.0, 1));
}

TEST(LocationNetwork, MatchesLawOnRandomStatesGrid) {
  expect_same_regions(test::law_grid(6, 3), test::uniform_states(2, 4000, 2.0, 2));
}

TEST(LocationNetwork, MatchesLawWhereTheDomainHasHoles) {
  // Cells 7 and 8 of a 4x4 grid are missing: in-box states there are outside the domain.
  const PwaLaw law = test::law_grid(4, 5, 1, {7, 8});
  expect_same_regions(law, test::uniform_states(2, 4000, 2.0, 4));
  PlcbcNetwork net = build_clone(law);
  const auto loc = net->location->locate(to_batch(Eigen::Vector2d(1.5, -0.5)));  // cell 7
  EXPECT_FALSE(loc.inside[0].item<bool>());
}

TEST(LocationNetwork, SharedFacetsGoToTheLowestIndex) {
  PlcbcNetwork net = build_clone(test::law_1d());
  // x = 1 lies in regions 0 and 1, x = -1 in 0 and 2: the lowest index wins, as in pwa/locate.h.
  Eigen::MatrixXd X(1, 4);
  X << 1.0, -1.0, 1.0 + 0.5 * tol::kContainment, 1.0 + 2.0 * tol::kContainment;
  EXPECT_EQ(to_vector(net->region_index(to_batch(X))), (std::vector<int64_t>{0, 0, 0, 1}));

  // Grid lines and corners of a 4x4 grid (row-major, cell (i, j) = 4 i + j).
  const PwaLaw grid = test::law_grid(4, 9);
  Eigen::MatrixXd P(2, 4);
  P << 0.0, 0.0, 1.0, -1.0,  // x
      0.0, 0.5, 1.0, 1.0;    // y
  EXPECT_EQ(to_vector(build_clone(grid)->region_index(to_batch(P))),
            (std::vector<int64_t>{5, 9, 10, 8}));
  expect_same_regions(grid, P);
}

TEST(LocationNetwork, OutsideGoesToTheClippedStatesRegion) {
  // law_1d's box is [-5, 5]: 7 and 5 + 2e-9 clip to 5 (region 1), -6 to -5 (region 2).
  PlcbcNetwork net = build_clone(test::law_1d());
  Eigen::MatrixXd X(1, 3);
  X << 7.0, -6.0, 5.0 + 2.0 * tol::kContainment;
  const auto loc = net->location->locate(to_batch(X));
  EXPECT_EQ(to_vector(loc.region), (std::vector<int64_t>{1, 2, 1}));
  EXPECT_FALSE(loc.inside.any().item<bool>());
  // Outside a grid's box [-2, 2]^2: beyond an edge, beyond a corner, and level with a shared
  // facet (c on it: tie -> lower).
  const PwaLaw grid = test::law_grid(4, 9);
  Eigen::MatrixXd P(2, 3);
  P << 3.0, 3.0, 2.5,  //
      -1.5, 3.0, 0.0;
  EXPECT_EQ(to_vector(build_clone(grid)->region_index(to_batch(P))),
            (std::vector<int64_t>{3, 15, 7}));
  expect_same_regions(grid, P);
  expect_same_regions(grid, test::uniform_states(2, 3000, 4.0, 11));
  expect_same_regions(grid, test::uniform_states(2, 3000, 1000.0, 12));  // far beyond
}

TEST(LocationNetwork, ClampsToTheBoxBeforeLocating) {
  // pwa's hand-built two_box_law (box [0, 3] x [0, 1], regions [0, 1] and [1, 2] in x_1, the
  // rest of the box in no region): answers known by hand from c = clip(x). At the first two
  // states the old rule (least violation at x) gave region 0.
  const PwaLaw law = synthetic::two_box_law();
  Eigen::MatrixXd X(2, 7);
  X << 1.5, 2.5, 1.0, -1e6, 7.0, 0.5, 2.5,  //
      5.0, 9.0, 5.0, -1e6, 0.5, 0.5, 0.5;
  PlcbcNetwork net = build_clone(law);
  const auto loc = net->location->locate(to_batch(X));
  EXPECT_EQ(to_vector(loc.region), (std::vector<int64_t>{1, 1, 0, 0, 1, 0, 1}));
  EXPECT_EQ(to_vector(loc.inside.to(torch::kLong)), (std::vector<int64_t>{0, 0, 0, 0, 0, 1, 0}));
  EXPECT_EQ(net->location->least_violation(to_batch(X))[0].item<int64_t>(), 0);  // at x itself
  expect_same_regions(law, X);
  // The clamp layer keeps x's bits inside the box and saturates outside.
  Eigen::MatrixXd Y(2, 2);
  Y << 0.1, 4.0,  //
      1e-300, -2.0;
  const auto c = net->location->clip(to_batch(Y));
  EXPECT_EQ(c[0][0].item<double>(), 0.1);
  EXPECT_EQ(c[0][1].item<double>(), 1e-300);
  EXPECT_EQ(c[1][0].item<double>(), 3.0);
  EXPECT_EQ(c[1][1].item<double>(), 0.0);
  expect_same_regions(law, test::uniform_states(2, 2000, 6.0, 13));
}

TEST(LocationNetwork, LargeBatchesAreChunkedWithTheSameResult) {
  // 1024 cells, N_c = 4096 rows: a batch of 2500 goes through locate() in 3 chunks of 1024.
  const PwaLaw law = test::law_grid(32, 2);
  const Eigen::MatrixXd X = test::uniform_states(2, 2500, 2.2, 3);
  expect_same_regions(law, X);
  PlcbcNetwork net = build_clone(law);
  const auto x = to_batch(X);
  const auto whole = net->region_index(x);
  EXPECT_TRUE(torch::equal(whole.slice(0, 1500, 2500), net->region_index(x.slice(0, 1500, 2500))));
}

TEST(LocationNetwork, NearTiesOutsideGoToTheLowestIndex) {
  // Above the 2x2 grid at x = 0, cells 2 and 3 are violated by y <= 2 alone: a tie. Store cell
  // 2's copy of that row 1e-15 lower, as a solver's separately computed rows may be.
  // (The rule at x itself: the safe answer would clip x to (0, 2), on the shared facet.)
  PwaLaw law = test::law_grid(2, 1);
  law.regions[2].k(2) -= 1e-15;
  const Eigen::Vector2d x(0.0, 3.0);
  EXPECT_EQ(least_violation_region(law, x), 2);  // a strict minimum would follow the last bits
  EXPECT_EQ(build_clone(law)->location->least_violation(to_batch(x))[0].item<int64_t>(), 2);
  EXPECT_EQ(build_clone(law)->region_index(to_batch(x))[0].item<int64_t>(), 2);  // c in both
  // A real gap (well above the tolerance) is not a tie.
  law.regions[2].k(2) -= 1e-6;
  EXPECT_EQ(least_violation_region(law, x), 3);
  EXPECT_EQ(build_clone(law)->location->least_violation(to_batch(x))[0].item<int64_t>(), 3);
  EXPECT_EQ(build_clone(law)->region_index(to_batch(x))[0].item<int64_t>(), 3);  // c in 3 only
}

TEST(LocationNetwork, ForwardIsTheOneHotOfTheRegion) {
  PlcbcNetwork net = build_clone(test::law_grid(3, 1));
  const auto x = to_batch(test::uniform_states(2, 50, 3.0, 5));
  const auto onehot = net->location->forward(x);
  ASSERT_EQ(onehot.sizes(), (std::vector<int64_t>{50, 9}));
  EXPECT_TRUE(torch::equal(onehot.sum(1), torch::ones({50}, torch::kDouble)));
  EXPECT_TRUE(torch::equal(onehot.argmax(1), net->region_index(x)));
}

TEST(LocationNetwork, RelaxedOutputApproachesTheOneHotAsTemperatureFalls) {
  const PwaLaw law = test::law_grid(4, 2);
  PlcbcNetwork net = build_clone(law);
  // Interior states: at least 0.05 from every facet of their cell (cells are 1 wide).
  Eigen::MatrixXd X = test::uniform_states(2, 200, 2.0, 8);
  for (Eigen::Index s = 0; s < X.cols(); ++s)
    for (int j = 0; j < 2; ++j) {
      const double cell = std::floor(X(j, s));
      X(j, s) = cell + 0.05 + 0.9 * (X(j, s) - cell);
    }
  const auto x = to_batch(X);
  const auto onehot = net->location->forward(x);
  double previous = 1.0;
  for (double T : {1.0, 0.1, 0.01, 1e-3}) {
    const auto p = net->location->forward_relaxed(x, T);
    EXPECT_LT((p.sum(1) - 1.0).abs().max().item<double>(), 1e-12);
    const double gap = (p - onehot).abs().max().item<double>();
    EXPECT_LT(gap, previous) << "T = " << T;
    previous = gap;
  }
  EXPECT_LT(previous, 1e-12);
  // On a shared facet the two cells share the mass equally in the limit.
  const auto p = net->location->forward_relaxed(to_batch(Eigen::Vector2d(0.0, 0.5)), 1e-3);
  EXPECT_NEAR(p[0][9].item<double>(), 0.5, 1e-9);
  EXPECT_NEAR(p[0][10].item<double>(), 0.5, 1e-9);
  EXPECT_THROW(net->location->forward_relaxed(x, 0.0), InputError);
}

TEST(LocationNetwork, RejectsMisShapedStates) {
  PlcbcNetwork net = build_clone(test::law_grid(2, 1));
  EXPECT_THROW(net->region_index(torch::zeros({3, 3}, torch::kDouble)), InputError);
  EXPECT_THROW(net->region_index(torch::zeros({3, 2}, torch::kFloat)), InputError);
}

}  // namespace
}  // namespace plcbc
