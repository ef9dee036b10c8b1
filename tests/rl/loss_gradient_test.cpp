// The written-out gradients of the learning core (rl/nn.h, rl/off_policy.h, the two actors)
// against libtorch's autograd. Every expected value is autograd's, computed in float64 from the
// same numbers (the same parameters, inputs and upstream gradients) on random small cases:
// sizes, weights, inputs and targets drawn from one seed per case, over several seeds.
// Errors are relative: |got - expected| / |expected| in the Frobenius norm. Each test records
// its worst error over the seeds as the gtest property "worst_relative_error".
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <iomanip>
#include <limits>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "../clone/test_laws.h"  // law_grid: a hand-built law with two inputs, no solver
#include "clone/build_clone.h"
#include "rl/mlp_actor.h"
#include "rl/off_policy.h"
#include "rl/ppo.h"
#include "rl/region_actor.h"

namespace plcbc::rl {
namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// An Eigen matrix (or vector, as one column) as a float64 tensor of the same shape.
template <class D>
torch::Tensor to_torch(const Eigen::MatrixBase<D>& a) {
  const RowMajor r = a.template cast<double>();
  return torch::from_blob(const_cast<double*>(r.data()), {r.rows(), r.cols()}, torch::kDouble)
      .clone();
}
/// A 1-D or 2-D tensor as an Eigen matrix (1-D: one column).
Eigen::MatrixXd to_eigen(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().to(torch::kDouble).contiguous();
  const int64_t cols = c.dim() == 2 ? c.size(1) : 1;
  return Eigen::Map<const RowMajor>(c.data_ptr<double>(), c.size(0), cols);
}

double rel_err(const Eigen::MatrixXd& got, const Eigen::MatrixXd& want) {
  if (got.rows() != want.rows() || got.cols() != want.cols())
    return std::numeric_limits<double>::infinity();
  return (got - want).norm() / want.norm();
}

Eigen::MatrixXd randn(Eigen::Index rows, Eigen::Index cols, std::mt19937_64& rng,
                      double scale = 1.0) {
  std::normal_distribution<double> d(0.0, scale);
  return Eigen::MatrixXd::NullaryExpr(rows, cols, [&] { return d(rng); });
}
int draw(int lo, int hi, std::mt19937_64& rng) {
  return std::uniform_int_distribution<int>(lo, hi)(rng);
}
/// A box with each bound at distance U(0.3, 1.5) from 0.
ActionBox random_box(int m, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> d(0.3, 1.5);
  Eigen::VectorXd lo(m), hi(m);
  for (int j = 0; j < m; ++j) {
    lo[j] = -d(rng);
    hi[j] = d(rng);
  }
  return make_action_box(lo, hi, 0.1, "test");
}

/// dL/d(leaves) of a scalar L; leaves without a path to L get an undefined tensor.
std::vector<torch::Tensor> autograd(const torch::Tensor& L, const std::vector<torch::Tensor>& at) {
  return torch::autograd::grad({L}, at, {}, c10::nullopt, false, /*allow_unused=*/true);
}

/// The network of an nn::Mlp in float64 torch (a float network's parameters cast exactly),
/// each layer's weight [out, in] and bias [out, 1] a leaf, on inputs [in, B] as nn's.
struct TorchMlp {
  std::vector<torch::Tensor> W, b;

  template <class T>
  explicit TorchMlp(const nn::Mlp<T>& net) {
    for (int l = 0; l < net.layers(); ++l) {
      const int in = net.sizes[l], out = net.sizes[l + 1];
      const T* p = net.params.data() + net.offset(l);
      W.push_back(to_torch(Eigen::Map<const nn::Mat<T>>(p, out, in)).requires_grad_(true));
      b.push_back(to_torch(Eigen::Map<const nn::Vec<T>>(p + out * in, out)).requires_grad_(true));
    }
  }
  torch::Tensor forward(torch::Tensor x) const {
    for (std::size_t l = 0; l < W.size(); ++l) {
      x = W[l].mm(x) + b[l];
      if (l + 1 < W.size()) x = torch::relu(x);
    }
    return x;
  }
  std::vector<torch::Tensor> leaves() const {
    std::vector<torch::Tensor> v;
    for (std::size_t l = 0; l < W.size(); ++l) v.insert(v.end(), {W[l], b[l]});
    return v;
  }
  /// The gradients of leaves() (the first 2 * layers of `g`) in nn::Mlp's flat layout.
  Eigen::VectorXd flat(const std::vector<torch::Tensor>& g) const {
    std::vector<double> v;
    for (std::size_t i = 0; i < 2 * W.size(); ++i) {
      const Eigen::MatrixXd e = to_eigen(g[i]);  // column-major: vec() as nn stores a weight
      v.insert(v.end(), e.data(), e.data() + e.size());
    }
    return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  }
};

constexpr int kSeeds = 20;         // cases of the double-precision tests
constexpr int kFloatSeeds = 200;   // cases of the actors' tests (float networks)
// The actors compute their networks in float (unit round-off 6e-8) and are compared with
// autograd in float64 on the same (cast) parameters, so they agree to float round-off, not
// double's: hence 1e-6 where the double tests ask 1e-10 (the worst over 3000 cases of each
// actor test is about 5e-7).
constexpr double kFloatTol = 1e-6;

void record_worst(double worst, const std::string& key = "worst_relative_error") {
  std::ostringstream text;
  text << std::scientific << std::setprecision(2) << worst;
  ::testing::Test::RecordProperty(key, text.str());
}

// 1. nn::forward and nn::backward (two hidden ReLU layers) on L = sum(G .* Y).
TEST(LossGradient, MlpBackwardEqualsAutograd) {
  double worst = 0.0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937_64 rng(seed);
    const int in = draw(3, 7, rng), out = draw(1, 5, rng), B = draw(5, 11, rng);
    const auto net = nn::make_mlp<double>({in, draw(4, 9, rng), draw(4, 9, rng), out}, rng);
    const Eigen::MatrixXd X = randn(in, B, rng), G = randn(out, B, rng);
    nn::Tape<double> tape;
    const Eigen::MatrixXd Y = nn::forward(net, X, tape);
    Eigen::VectorXd grad;
    Eigen::MatrixXd dX;
    nn::backward(net, tape, G, &grad, &dX);

    const TorchMlp t(net);
    const torch::Tensor Xt = to_torch(X).requires_grad_(true), Yt = t.forward(Xt);
    std::vector<torch::Tensor> at = t.leaves();
    at.push_back(Xt);
    const auto g = autograd((to_torch(G) * Yt).sum(), at);
    const double e_y = rel_err(Y, to_eigen(Yt)), e_p = rel_err(grad, t.flat(g)),
                 e_x = rel_err(dX, to_eigen(g.back()));
    EXPECT_LE(e_y, 1e-12);
    EXPECT_LE(e_p, 1e-10);
    EXPECT_LE(e_x, 1e-10);
    worst = std::max({worst, e_p, e_x});
  }
  record_worst(worst);
}

// 2. The critic loss mean_k (Q(sa_k) - y_k)^2 and its parameter gradient.
TEST(LossGradient, CriticLossGradientEqualsAutograd) {
  double worst = 0.0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937_64 rng(100 + seed);
    const int in = draw(3, 7, rng) + draw(1, 3, rng), hidden = draw(4, 9, rng);
    const int B = draw(5, 11, rng);
    const auto critic = nn::make_mlp<double>({in, hidden, hidden, 1}, rng);
    const Eigen::MatrixXd sa = randn(in, B, rng), y = randn(1, B, rng);
    nn::Tape<double> tape;
    Eigen::VectorXd grad;
    const double loss = critic_loss_gradient(critic, sa, y, tape, grad);

    const TorchMlp t(critic);
    const torch::Tensor L = (t.forward(to_torch(sa)) - to_torch(y)).pow(2).mean();
    const double e_l = std::abs(loss - L.item<double>()) / std::abs(L.item<double>());
    const double e_g = rel_err(grad, t.flat(autograd(L, t.leaves())));
    EXPECT_LE(e_l, 1e-10);
    EXPECT_LE(e_g, 1e-10);
    worst = std::max({worst, e_l, e_g});
  }
  record_worst(worst);
}

// 3. The actor's Q term -mean_k Q(s_k, u_k), critic fixed: dL/du (u the last m rows of sa).
TEST(LossGradient, QTermGradientEqualsAutograd) {
  double worst = 0.0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937_64 rng(200 + seed);
    const int n = draw(3, 7, rng), m = draw(1, 3, rng), hidden = draw(4, 9, rng);
    const int B = draw(5, 11, rng);
    const auto critic = nn::make_mlp<double>({n + m, hidden, hidden, 1}, rng);
    const Eigen::MatrixXd sa = randn(n + m, B, rng);
    nn::Tape<double> tape;
    Eigen::MatrixXd du;
    q_term_gradient(critic, sa, m, tape, du);

    const TorchMlp t(critic);
    const torch::Tensor sat = to_torch(sa).requires_grad_(true);
    const auto g = autograd(-t.forward(sat).mean(), {sat});
    const double e = rel_err(du, to_eigen(g[0].narrow(0, n, m)));
    EXPECT_LE(e, 1e-10);
    worst = std::max(worst, e);
  }
  record_worst(worst);
}

// 4. PLCBC's KL term lambda * mean_k sum_j (mu_jk - mu_old_jk)^2 / (2 sigma_j^2).
TEST(LossGradient, KlGradientEqualsAutogradAndIsAdded) {
  double worst = 0.0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937_64 rng(300 + seed);
    const int m = draw(1, 5, rng), B = draw(5, 11, rng);
    const Eigen::MatrixXd mu = randn(m, B, rng), mu_old = randn(m, B, rng);
    const Eigen::VectorXd sigma = (randn(m, 1, rng).array().abs() + 0.1).matrix();
    const double lambda = std::uniform_real_distribution<double>(0.1, 10.0)(rng);
    Eigen::MatrixXd dmu = Eigen::MatrixXd::Zero(m, B);
    add_kl_gradient(lambda, sigma.array().square().inverse().matrix(), mu, mu_old, dmu);

    const torch::Tensor mut = to_torch(mu).requires_grad_(true), s = to_torch(sigma);
    const torch::Tensor L =
        lambda * ((mut - to_torch(mu_old)).pow(2) / (2 * s.pow(2))).sum(0).mean();
    const double e = rel_err(dmu, to_eigen(autograd(L, {mut})[0]));
    EXPECT_LE(e, 1e-12);
    worst = std::max(worst, e);
    // It adds to what dmu holds (the Q term's gradient in update()).
    const Eigen::MatrixXd before = randn(m, B, rng);
    Eigen::MatrixXd sum = before;
    add_kl_gradient(lambda, sigma.array().square().inverse().matrix(), mu, mu_old, sum);
    EXPECT_EQ(sum, before + dmu);
  }
  record_worst(worst);
}

// 5a. The Zero rule is torch.clamp's gradient, the box's bounds included (an entry on a bound

// DPPO's minibatch loss (clipped surrogate, value loss, entropy) and its gradient in the
// policy, the value network and log std; ratios spread over both sides of the clip.
TEST(LossGradient, PpoLossGradientEqualsAutograd) {
  double worst = 0.0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937_64 rng(700 + seed);
    const int n = draw(3, 7, rng), m = draw(1, 3, rng), hidden = draw(4, 9, rng);
    const int B = draw(5, 11, rng);
    PpoConfig cfg;
    cfg.entropy_coef = 0.01;
    const auto policy = nn::make_mlp<double>({n, hidden, hidden, m}, rng);
    const auto value = nn::make_mlp<double>({n, hidden, hidden, 1}, rng);
    const Eigen::VectorXd log_std = randn(m, 1, rng, 0.3);
    const Eigen::MatrixXd o = randn(n, B, rng), a = randn(m, B, rng);
    const Eigen::VectorXd adv = randn(B, 1, rng), ret = randn(B, 1, rng);
    // Old log-likelihoods near the current ones, so that ratios fall inside and outside the clip.
    Eigen::VectorXd old_logp(B);
    {
      const Eigen::MatrixXd mu = [&] {
        nn::Tape<double> t;
        return Eigen::MatrixXd(nn::forward(policy, Eigen::MatrixXd(o), t));
      }();
      const Eigen::ArrayXd inv = (-log_std).array().exp();
      for (int k = 0; k < B; ++k)
        old_logp[k] = (-0.5 * ((a.col(k) - mu.col(k)).array() * inv).square()).sum() -
                      log_std.sum() - 0.5 * m * std::log(2 * M_PI) + randn(1, 1, rng, 0.3)(0, 0);
    }
    nn::Tape<double> pt, vt;
    PpoGradient<double> g;
    const double L = ppo_loss_gradient<double>(cfg, policy, value, log_std, o, a, old_logp, adv,
                                               ret, pt, vt, g);

    const TorchMlp tp(policy), tv(value);
    const torch::Tensor ls = to_torch(log_std).requires_grad_(true);  // [m, 1]
    const torch::Tensor mu = tp.forward(to_torch(o));                 // [m, B]
    const torch::Tensor z = (to_torch(a) - mu) * torch::exp(-ls);
    const torch::Tensor logp =
        (-0.5 * z.square()).sum(0) - ls.sum() - 0.5 * m * std::log(2 * M_PI);
    const torch::Tensor ratio = torch::exp(logp - to_torch(old_logp).squeeze(1));
    const torch::Tensor A = to_torch(adv).squeeze(1);
    const torch::Tensor pg =
        torch::max(-A * ratio, -A * torch::clamp(ratio, 1 - cfg.clip, 1 + cfg.clip)).mean();
    const torch::Tensor v = tv.forward(to_torch(o)).squeeze(0);
    const torch::Tensor v_loss = 0.5 * (v - to_torch(ret).squeeze(1)).square().mean();
    const torch::Tensor entropy = (ls + 0.5 * std::log(2 * M_PI * M_E)).sum();
    const torch::Tensor Lt = pg + cfg.value_coef * v_loss - cfg.entropy_coef * entropy;
    std::vector<torch::Tensor> at = tp.leaves();
    const std::vector<torch::Tensor> vl = tv.leaves();
    at.insert(at.end(), vl.begin(), vl.end());
    at.push_back(ls);
    const auto grads = autograd(Lt, at);
    const std::vector<torch::Tensor> gp(grads.begin(), grads.begin() + 6),
        gv(grads.begin() + 6, grads.begin() + 12);
    const double e_l = std::abs(L - Lt.item<double>()) / std::abs(Lt.item<double>());
    const double e_p = rel_err(g.policy, tp.flat(gp)), e_v = rel_err(g.value, tv.flat(gv));
    const double e_s = rel_err(g.log_std, to_eigen(grads.back()));
    EXPECT_LE(e_l, 1e-10);
    EXPECT_LE(e_p, 1e-10);
    EXPECT_LE(e_v, 1e-10);
    EXPECT_LE(e_s, 1e-10);
    worst = std::max({worst, e_l, e_p, e_v, e_s});
  }
  record_worst(worst);
}

// passes), on random entries of which about a third are outside the box.
TEST(LossGradient, ZeroClipBackwardIsClampsGradient) {
  for (int seed = 0; seed < kSeeds; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937_64 rng(400 + seed);
    const int m = draw(1, 5, rng), B = draw(5, 11, rng);
    const ActionBox box = random_box(m, rng);
    Eigen::MatrixXd mu = randn(m, B, rng);
    mu(0, 0) = box.low[0];
    mu(m - 1, B - 1) = box.high[m - 1];
    const Eigen::MatrixXd G = randn(m, B, rng);
    Eigen::MatrixXd g = G;
    clip_backward(box, ClipGradient::Zero, mu, g);

    const torch::Tensor mut = to_torch(mu).requires_grad_(true);
    const torch::Tensor u = torch::clamp(mut, to_torch(box.low), to_torch(box.high));
    EXPECT_EQ(g, to_eigen(autograd((to_torch(G) * u).sum(), {mut})[0]));
  }
}

// 5b. The Inward rule (off_policy.h) by hand: box [-1, 1] on row 0, [0, 10] on row 1.
TEST(LossGradient, InwardClipBackwardPassesOnlyStepsBackIntoTheBox) {
  const ActionBox box = make_action_box(Eigen::Vector2d(-1, 0), Eigen::Vector2d(1, 10), 0.1,
                                        "test");
  Eigen::MatrixXd mu(2, 8), g(2, 8), inward(2, 8), zero(2, 8);
  // Row 0: inside (both signs pass), above (passes only for g > 0), below (only for g < 0), on
  // the upper and the lower bound (inside: pass). Row 1: 3 is inside its own box [0, 10].
  mu << 0.5, 0.5, 3, 3, -3, -3, 1, -1,  //
      3, 3, 3, 3, 3, 3, 3, 3;
  g << 0.7, -0.7, 0.7, -0.7, 0.7, -0.7, -0.7, 0.7,  //
      0.7, -0.7, 0.7, -0.7, 0.7, -0.7, -0.7, 0.7;
  inward << 0.7, -0.7, 0.7, 0, 0, -0.7, -0.7, 0.7,  //
      0.7, -0.7, 0.7, -0.7, 0.7, -0.7, -0.7, 0.7;
  zero << 0.7, -0.7, 0, 0, 0, 0, -0.7, 0.7,  //
      0.7, -0.7, 0.7, -0.7, 0.7, -0.7, -0.7, 0.7;
  Eigen::MatrixXd got = g;
  clip_backward(box, ClipGradient::Inward, mu, got);
  EXPECT_EQ(got, inward);
  got = g;
  clip_backward(box, ClipGradient::Zero, mu, got);
  EXPECT_EQ(got, zero);
}

// 6a. MlpActor: mean() then gradient(G) against autograd of sum(G .* mu),
// mu = mid + half * tanh(net(s)), the network in float64 from the actor's float parameters.
TEST(LossGradient, MlpActorGradientEqualsAutogradToFloatRoundOff) {
  double worst = 0.0;
  for (int seed = 0; seed < kFloatSeeds; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937_64 rng(500 + seed);
    const int n = draw(3, 7, rng), m = draw(1, 4, rng), B = draw(5, 11, rng);
    OffPolicyConfig cfg = ddpg_defaults();
    cfg.hidden = draw(4, 9, rng);
    const ActionBox box = random_box(m, rng);
    MlpActor actor(cfg, box, n, rng);
    Batch b;
    b.state_action = randn(n + m, B, rng, 2.0).cast<float>();
    const Eigen::MatrixXd mu = actor.mean(b), G = randn(m, B, rng);
    const Eigen::VectorXd grad = actor.gradient(G).cast<double>();

    const TorchMlp t(actor.net());
    const Eigen::VectorXd mid = 0.5 * (box.low + box.high);
    const torch::Tensor z = t.forward(to_torch(b.state_action.topRows(n)));
    const torch::Tensor mut = to_torch(mid) + to_torch(box.half()) * torch::tanh(z);
    const double e_mu = rel_err(mu, to_eigen(mut));
    const double e_g = rel_err(grad, t.flat(autograd((to_torch(G) * mut).sum(), t.leaves())));
    EXPECT_LE(e_mu, kFloatTol);
    EXPECT_LE(e_g, kFloatTol);
    worst = std::max({worst, e_mu, e_g});
  }
  record_worst(worst);
}

// The clip with the Inward rule (off_policy.h) as its backward. The rule is not a derivative,
// so autograd has no clip to take it from: this restates it in torch (its cases are checked by
// hand above), so that the comparison checks that RegionActor applies it to lin with the whole
// dL/dbase (around h and through it).
struct InwardClip : torch::autograd::Function<InwardClip> {
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& v,
                               const torch::Tensor& lo, const torch::Tensor& hi) {
    ctx->save_for_backward({v, lo, hi});
    return torch::clamp(v, lo, hi);
  }
  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grad) {
    const auto saved = ctx->get_saved_variables();
    const torch::Tensor &v = saved[0], &lo = saved[1], &hi = saved[2], &g = grad[0];
    const torch::Tensor pass =
        ((v >= lo) & (v <= hi)) | ((v > hi) & (g > 0)) | ((v < lo) & (g < 0));
    return {g * pass.to(g.scalar_type()), torch::Tensor(), torch::Tensor()};
  }
};

/// law_grid's 2 x 2 cells: n = 2, m = 2 (so F's layout is visible), 4 regions.
struct GridLaw {
  PwaLaw law = test::law_grid(2, 7, /*m=*/2);
  PlcbcNetwork clone = build_clone(law);
  std::shared_ptr<const PointLocator> locator = std::make_shared<const PointLocator>(law);
};
const GridLaw& grid_law() {
  static const GridLaw g;
  return g;
}

struct RegionErrors {
  double worst = 0.0;  // over mu, the regions' gradient and h's
  int saturated = 0;   // entries of lin outside the box, over all seeds
};

/// RegionActor with `cfg`'s residual settings (residual_hidden > 0: a width drawn per seed):
/// random region laws and h, mean(b) then gradient(G) against autograd of sum(G .* mu),
/// mu = lin without h, else base + h([s; base]), base = lin (Affine) or clip(lin) (Applied,
/// through clamp for Zero, InwardClip for Inward), lin = F_r x + g_r; h in float64 from its
/// float parameters. `tol` bounds every relative error.
RegionErrors check_region_actor(OffPolicyConfig cfg, double tol) {
  const GridLaw& grid = grid_law();
  const int64_t n = grid.clone->n_inputs(), m = grid.clone->n_outputs();
  const int64_t R = grid.clone->n_regions();
  const bool with_h = cfg.residual_hidden > 0;
  RegionErrors out;
  for (int seed = 0; seed < kFloatSeeds; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937_64 rng(600 + seed);
    const int n_s = draw(3, 7, rng), B = draw(5, 11, rng);
    if (with_h) cfg.residual_hidden = draw(4, 9, rng);
    const ActionBox box = random_box(static_cast<int>(m), rng);
    RegionActor actor(cfg, box, grid.clone, grid.locator, n_s, rng);
    std::vector<Eigen::MatrixXd> F;
    std::vector<Eigen::VectorXd> g;
    for (int64_t r = 0; r < R; ++r) {
      F.push_back(randn(m, n, rng, 0.5));
      g.push_back(randn(m, 1, rng, 0.3));
      actor.set_law(RegionActor::Copy::Online, r, F.back(), g.back());
    }
    if (nn::Vec<float>* h = actor.residual_params())
      *h = randn(h->size(), 1, rng, 0.5).cast<float>();
    Batch b;
    b.state_action = randn(n_s + m, B, rng).cast<float>();
    b.x = randn(n, B, rng);
    for (int k = 0; k < B; ++k) b.region.push_back(draw(0, static_cast<int>(R) - 1, rng));
    const Eigen::MatrixXd mu = actor.mean(b), G = randn(m, B, rng);
    const RegionActor::Gradient& grad = actor.gradient(G);

    std::vector<torch::Tensor> at, cols;
    for (int64_t r = 0; r < R; ++r) {
      at.push_back(to_torch(F[r]).requires_grad_(true));
      at.push_back(to_torch(g[r]).requires_grad_(true));
    }
    const torch::Tensor xt = to_torch(b.x);
    for (int k = 0; k < B; ++k) {
      const int64_t r = b.region[k];
      cols.push_back(at[2 * r].mm(xt.narrow(1, k, 1)) + at[2 * r + 1]);
    }
    const torch::Tensor lin = torch::cat(cols, 1);
    const torch::Tensor lo = to_torch(box.low), hi = to_torch(box.high);
    out.saturated += ((lin < lo) | (lin > hi)).sum().item<int>();
    torch::Tensor mut = lin;
    std::unique_ptr<TorchMlp> h;
    if (with_h) {
      h = std::make_unique<TorchMlp>(*actor.residual());
      const bool applied = cfg.residual_base == ResidualBase::Applied;
      const torch::Tensor base = !applied ? lin
                                 : cfg.clip_gradient == ClipGradient::Inward
                                     ? InwardClip::apply(lin, lo, hi)
                                     : torch::clamp(lin, lo, hi);
      mut = base + h->forward(torch::cat({to_torch(b.state_action.topRows(n_s)), base}, 0));
      for (const auto& leaf : h->leaves()) at.push_back(leaf);
    }
    const auto d = autograd((to_torch(G) * mut).sum(), at);

    std::vector<int64_t> regions = b.region;  // the batch's distinct regions, sorted
    std::sort(regions.begin(), regions.end());
    regions.erase(std::unique(regions.begin(), regions.end()), regions.end());
    EXPECT_EQ(grad.regions, regions);
    Eigen::MatrixXd want(m * n + m, static_cast<Eigen::Index>(regions.size()));
    for (std::size_t i = 0; i < regions.size(); ++i) {
      const Eigen::MatrixXd dF = to_eigen(d[2 * regions[i]]);  // column-major: vec(dF)
      want.col(static_cast<Eigen::Index>(i)) << dF.reshaped(), to_eigen(d[2 * regions[i] + 1]);
    }
    double e = std::max(rel_err(mu, to_eigen(mut)), rel_err(grad.params, want));
    if (with_h) {
      const std::vector<torch::Tensor> dh(d.begin() + 2 * R, d.end());
      e = std::max(e, rel_err(grad.h.cast<double>(), h->flat(dh)));
    } else {
      EXPECT_EQ(grad.h.size(), 0);
    }
    EXPECT_LE(e, tol);
    out.worst = std::max(out.worst, e);
  }
  return out;
}

// 6b. RegionActor without h: all in double, so double's tolerance.
TEST(LossGradient, RegionActorGradientEqualsAutograd) {
  OffPolicyConfig cfg = plcbc_defaults();
  cfg.residual_hidden = 0;
  record_worst(check_region_actor(cfg, 1e-12).worst);
}

// 6c. With h around the unclipped law (Affine): lin is not clipped before h.
TEST(LossGradient, RegionActorAffineResidualGradientEqualsAutogradToFloatRoundOff) {
  OffPolicyConfig cfg = plcbc_defaults();
  cfg.residual_hidden = 1;  // > 0: h on, its width drawn per case
  cfg.residual_base = ResidualBase::Affine;
  record_worst(check_region_actor(cfg, kFloatTol).worst);
}

// 6d. With h around the applied law clip(lin), through the clip by either rule; about a third
// of lin's entries are outside the box, so both sides of the clip are exercised.
TEST(LossGradient, RegionActorAppliedResidualGradientEqualsAutogradToFloatRoundOff) {
  for (const ClipGradient rule : {ClipGradient::Zero, ClipGradient::Inward}) {
    SCOPED_TRACE(to_string(rule));
    OffPolicyConfig cfg = plcbc_defaults();
    cfg.residual_hidden = 1;
    cfg.residual_base = ResidualBase::Applied;
    cfg.clip_gradient = rule;
    const RegionErrors e = check_region_actor(cfg, kFloatTol);
    EXPECT_GT(e.saturated, 100);
    record_worst(e.worst, std::string("worst_relative_error_") + to_string(rule));
  }
}

}  // namespace
}  // namespace plcbc::rl
