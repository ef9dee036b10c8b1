#include "rl/region_actor.h"

#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "common/errors.h"
#include "rl/archive.h"

namespace plcbc::rl {

Eigen::VectorXd critic_state(CriticInput which, const Eigen::VectorXd& obs,
                             const Eigen::VectorXd& x) {
  return which == CriticInput::MpcParameter ? x : obs;
}

RegionActor::RegionActor(const OffPolicyConfig& cfg, const ActionBox& box,
                         const PlcbcNetwork& clone, std::shared_ptr<const PointLocator> locator,
                         int critic_state_size, std::mt19937_64& init)
    : cfg_(cfg), box_(box), locator_(std::move(locator)) {
  n_ = clone->n_inputs();
  m_ = clone->n_outputs();
  const int64_t regions = clone->n_regions();
  // The clone's policy: weight [N_p, m, n] and bias [N_p, m], row-major.
  const auto W = clone->policy->weight.detach().to(torch::kDouble).contiguous();
  const auto b = clone->policy->bias.detach().to(torch::kDouble).contiguous();
  const double* wp = W.data_ptr<double>();
  const double* bp = b.data_ptr<double>();
  params_.resize(m_ * n_ + m_, regions);
  for (int64_t r = 0; r < regions; ++r) {
    for (int64_t i = 0; i < m_; ++i) {
      for (int64_t j = 0; j < n_; ++j) params_(j * m_ + i, r) = wp[(r * m_ + i) * n_ + j];
      params_(m_ * n_ + i, r) = bp[r * m_ + i];
    }
  }
  target_ = reference_ = params_;
  adam_m_ = adam_v_ = Params::Zero(params_.rows(), regions);
  steps_.assign(static_cast<std::size_t>(regions), 0);
  synced_at_.assign(static_cast<std::size_t>(regions), 0);
  residual_ = cfg.residual_hidden > 0;
  if (residual_) {
    const int s_in = critic_state_size + static_cast<int>(m_), hid = cfg.residual_hidden;
    h_ = nn::make_mlp<float>({s_in, hid, hid, static_cast<int>(m_)}, init);
    h_.params.tail(m_ * (hid + 1)).setZero();  // the output layer: h = 0, the MPC exactly
    h_target_ = h_reference_ = h_;
    h_opt_ = nn::make_adam<float>(h_.params.size(), cfg.residual_lr);
  }
}

Observation RegionActor::observe(const Env& env, const Eigen::VectorXd& obs) {
  Observation o;
  o.x = env.mpc_parameter();
  o.obs = critic_state(cfg_.critic_input, obs, o.x);
  o.region = locator_->safe_region(o.x);
  return o;
}

Eigen::MatrixXd RegionActor::weight(int64_t r) const {
  return Eigen::Map<const Eigen::MatrixXd>(params_.col(r).data(), m_, n_);
}

void RegionActor::set_law(Copy which, int64_t r, const Eigen::MatrixXd& F,
                          const Eigen::VectorXd& g) {
  if (r < 0 || r >= params_.cols() || F.rows() != m_ || F.cols() != n_ || g.size() != m_)
    throw InputError("region actor: set_law's region or law size is out of range");
  Params& P = which == Copy::Online ? params_ : which == Copy::Target ? target_ : reference_;
  P.col(r).head(m_ * n_) = Eigen::Map<const Eigen::VectorXd>(F.data(), F.size());
  P.col(r).tail(m_) = g;
}

Eigen::VectorXd RegionActor::bias(int64_t r) const { return params_.col(r).tail(m_); }

void RegionActor::affine(const Params& P, const nn::Mat<double>& x,
                         const std::vector<int64_t>& region, nn::Mat<double>& lin) const {
  lin.resize(m_, x.cols());
  for (Eigen::Index k = 0; k < x.cols(); ++k) {
    const double* p = P.col(region[static_cast<std::size_t>(k)]).data();
    lin.col(k) = Eigen::Map<const Eigen::MatrixXd>(p, m_, n_) * x.col(k) +
                 Eigen::Map<const Eigen::VectorXd>(p + m_ * n_, m_);
  }
}

Eigen::VectorXd RegionActor::act(const Observation& o) {
  const double* p = params_.col(o.region).data();
  const Eigen::VectorXd lin = Eigen::Map<const Eigen::MatrixXd>(p, m_, n_) * o.x +
                              Eigen::Map<const Eigen::VectorXd>(p + m_ * n_, m_);
  if (!residual_) return box_.clip(lin);
  const Eigen::VectorXd base = cfg_.residual_base == ResidualBase::Applied ? box_.clip(lin) : lin;
  nn::Vec<float> in(o.obs.size() + m_);
  in << o.obs.cast<float>(), base.cast<float>();
  return box_.clip(base + nn::forward_one(h_, in).cast<double>());
}

void RegionActor::add_residual(const nn::Mlp<float>* h, const nn::Mat<float>& s,
                               nn::Mat<double>& lin, nn::Tape<float>& tape, nn::Mat<double>& mu) {
  if (!residual_) {
    mu = lin;
    return;
  }
  base_ = lin;
  if (cfg_.residual_base == ResidualBase::Applied) clip_columns(box_, base_);
  h_in_.resize(s.rows() + m_, s.cols());
  h_in_.topRows(s.rows()) = s;
  h_in_.bottomRows(m_) = base_.cast<float>();
  mu = base_ + nn::forward(*h, h_in_, tape).cast<double>();
}

void RegionActor::sync_targets(const std::vector<int64_t>& regions) {
  for (const int64_t r : regions) {
    auto& at = synced_at_[static_cast<std::size_t>(r)];
    if (at == clock_) continue;
    const double decay = std::pow(1.0 - cfg_.tau, static_cast<double>(clock_ - at));
    target_.col(r) = params_.col(r) + decay * (target_.col(r) - params_.col(r));
    at = clock_;
  }
}

namespace {
/// The distinct regions of a batch, sorted.
std::vector<int64_t> distinct(std::vector<int64_t> regions) {
  std::sort(regions.begin(), regions.end());
  regions.erase(std::unique(regions.begin(), regions.end()), regions.end());
  return regions;
}
}  // namespace

void RegionActor::target_actions(const Batch& b, nn::Mat<double>& u2) {
  sync_targets(distinct(b.next_region));
  nn::Mat<double> lin;
  affine(target_, b.next_x, b.next_region, lin);
  add_residual(&h_target_, b.next_state, lin, scratch_tape_, u2);
  clip_columns(box_, u2);
}

const nn::Mat<double>& RegionActor::mean(const Batch& b) {
  region_ = b.region;
  x_ = b.x;
  s_ = b.state_action.topRows(b.state_action.rows() - m_);
  affine(params_, x_, region_, lin_);
  add_residual(&h_, s_, lin_, tape_, mu_);
  return mu_;
}

const nn::Mat<double>* RegionActor::reference_mean(const Batch&) {
  if (cfg_.kl_lambda <= 0) return nullptr;
  nn::Mat<double> lin;
  affine(reference_, x_, region_, lin);
  add_residual(&h_reference_, s_, lin, scratch_tape_, mu_old_);
  return &mu_old_;
}

const RegionActor::Gradient& RegionActor::gradient(const nn::Mat<double>& dmu) {
  // Through h: mu = base + h(s, base), so dL/dbase = dmu + (dh/dbase)^T dmu.
  nn::Mat<double> dlin = dmu;
  if (residual_) {
    const nn::Mat<float> dh = dmu.cast<float>();
    nn::backward(h_, tape_, dh, &grad_.h, &dh_in_);
    dlin += dh_in_.bottomRows(m_).cast<double>();
    if (cfg_.residual_base == ResidualBase::Applied)
      clip_backward(box_, cfg_.clip_gradient, lin_, dlin);
  }
  // Each region's gradient from its own samples: dF_r = sum_k dlin_k x_k^T, dg_r = sum_k dlin_k.
  grad_.regions = distinct(region_);
  const auto& regions = grad_.regions;
  grad_.params.setZero(params_.rows(), static_cast<Eigen::Index>(regions.size()));
  for (Eigen::Index k = 0; k < x_.cols(); ++k) {
    const auto slot = std::lower_bound(regions.begin(), regions.end(),
                                       region_[static_cast<std::size_t>(k)]) - regions.begin();
    auto col = grad_.params.col(slot);
    Eigen::Map<Eigen::MatrixXd>(col.data(), m_, n_) += dlin.col(k) * x_.col(k).transpose();
    col.tail(m_) += dlin.col(k);
  }
  return grad_;
}

void RegionActor::learn(const nn::Mat<double>& dmu) {
  const Gradient& g = gradient(dmu);
  if (residual_ && clock_ >= cfg_.residual_start) {  // h frozen before residual_start
    nn::adam_step(h_opt_, h_.params, g.h);
    nn::soft_update(h_target_.params, h_.params, cfg_.tau);
  }
  // Per-region Adam, with each region's own bias-correction step count.
  sync_targets(g.regions);  // the targets at the clock, with the parameters they have had
  nn::Adam<double> hyper;
  hyper.lr = cfg_.actor_lr;
  for (std::size_t i = 0; i < g.regions.size(); ++i) {
    const int64_t r = g.regions[i];
    nn::adam_update(hyper, ++steps_[static_cast<std::size_t>(r)], params_.col(r), adam_m_.col(r),
                    adam_v_.col(r), g.params.col(static_cast<Eigen::Index>(i)));
  }
  // This update's soft step: every region's target moves toward its parameters; for the regions
  // not in the batch that step is deferred to their next sync.
  ++clock_;
  sync_targets(g.regions);
}

void RegionActor::begin_episode() {
  if (cfg_.kl_reference != KlReference::Previous) return;
  reference_ = params_;
  if (residual_) h_reference_ = h_;
}

void RegionActor::save(torch::serialize::OutputArchive& ar) const {
  save_array(ar, "plcbc.params", params_);
  save_array(ar, "plcbc.target", target_);
  save_array(ar, "plcbc.reference", reference_);
  save_array(ar, "plcbc.adam_m", adam_m_);
  save_array(ar, "plcbc.adam_v", adam_v_);
  save_array(ar, "plcbc.adam_steps", steps_);
  save_array(ar, "plcbc.synced_at", synced_at_);
  save_int(ar, "plcbc.clock", clock_);
  if (!residual_) return;
  save_net(ar, "residual", h_);
  save_net(ar, "residual_target", h_target_);
  save_net(ar, "residual_reference", h_reference_);
  save_adam(ar, "residual_opt", h_opt_);
}

void RegionActor::load(torch::serialize::InputArchive& ar) {
  load_array(ar, "plcbc.params", params_);
  load_array(ar, "plcbc.target", target_);
  load_array(ar, "plcbc.reference", reference_);
  load_array(ar, "plcbc.adam_m", adam_m_);
  load_array(ar, "plcbc.adam_v", adam_v_);
  load_array(ar, "plcbc.adam_steps", steps_);
  load_array(ar, "plcbc.synced_at", synced_at_);
  clock_ = load_int(ar, "plcbc.clock");
  // Indices and counts are used unchecked by the update: a bad one is refused here.
  for (std::size_t r = 0; r < steps_.size(); ++r)
    if (steps_[r] < 0 || synced_at_[r] < 0 || synced_at_[r] > clock_)
      throw InputError("checkpoint: region " + std::to_string(r) +
                       "'s Adam step count or target clock is out of range");
  if (!residual_) return;
  load_net(ar, "residual", h_);
  load_net(ar, "residual_target", h_target_);
  load_net(ar, "residual_reference", h_reference_);
  load_adam(ar, "residual_opt", h_opt_);
}

}  // namespace plcbc::rl
