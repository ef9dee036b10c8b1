#pragma once
// Small dense networks with their backward pass written out, for the learners' MLPs (64x64 and
// the like). At these sizes a framework's per-call dispatch costs more than the arithmetic, so
// every buffer is sized once and reused: a forward, a backward and an Adam step allocate nothing
// once the batch size is fixed. Columns are samples (X is inputs x batch).
#include <Eigen/Dense>
#include <cstdint>
#include <random>
#include <type_traits>
#include <vector>

namespace plcbc::rl::nn {

template <class T>
using Mat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
template <class T>
using Vec = Eigen::Matrix<T, Eigen::Dynamic, 1>;
/// T in a position that takes no part in template deduction (so nullptr can be passed).
template <class T>
using Same = typename std::common_type<T>::type;

/// A ReLU MLP (ReLU after every layer but the last, which is linear) whose parameters live in
/// ONE flat vector: layer by layer the weight (out x in, column-major), then the bias. One
/// vector per network keeps Adam, the soft target update and a checkpoint at one operation each.
template <class T>
struct Mlp {
  std::vector<int> sizes;  // {in, hidden..., out}
  Vec<T> params;

  int layers() const { return static_cast<int>(sizes.size()) - 1; }
  int in() const { return sizes.front(); }
  int out() const { return sizes.back(); }
  /// Offset of layer l's weight in params (its bias follows the weight).
  Eigen::Index offset(int l) const;
};

/// PyTorch's default Linear initialisation: weights and biases U(-1/sqrt(fan_in), 1/sqrt(fan_in)),
/// drawn layer by layer (weights column by column, then the bias) from `rng`.
template <class T>
Mlp<T> make_mlp(const std::vector<int>& sizes, std::mt19937_64& rng);

/// The activations of one forward pass (what backward needs) and backward's work space.
template <class T>
struct Tape {
  std::vector<Mat<T>> act;    // act[0] = X, act[l + 1] = output of layer l (after its ReLU)
  std::vector<Mat<T>> delta;  // dL/d(pre-activation) of each layer, filled by backward
};

/// Y = MLP(X), X [in, B]; returns tape.act.back() [out, B].
template <class T>
const Mat<T>& forward(const Mlp<T>& net, const Mat<T>& X, Tape<T>& tape);
/// The same for one input (acting), without a tape.
template <class T>
Vec<T> forward_one(const Mlp<T>& net, const Vec<T>& x);
/// Backward of the forward pass in `tape` from dY = dL/dY [out, B]: writes dL/dparams into
/// *grad (same layout as params) when grad is given, and dL/dX [in, B] into *dX when given.
template <class T>
void backward(const Mlp<T>& net, Tape<T>& tape, const Mat<T>& dY, Same<Vec<T>>* grad,
              Same<Mat<T>>* dX);

/// Threads of the matrix products (OpenBLAS); a learner runs on one, as the studies run one
/// learner per core.
void set_blas_threads(int threads);

/// Adam (Kingma & Ba) exactly as torch.optim.Adam without weight decay or amsgrad.
template <class T>
struct Adam {
  double lr = 1e-3, beta1 = 0.9, beta2 = 0.999, eps = 1e-8;
  std::int64_t step = 0;
  Vec<T> m, v;  // first and second moments
};
template <class T>
Adam<T> make_adam(Eigen::Index size, double lr);
/// params -= lr * mhat / (sqrt(vhat) + eps), one step.
template <class T>
void adam_step(Adam<T>& opt, Vec<T>& params, const Vec<T>& grad);
/// The same step on one block of parameters p with its own moments m, v and its own step count
/// t (already advanced, >= 1), with opt's hyper-parameters: for PLCBC's per-region Adam.
template <class T>
void adam_update(const Adam<T>& opt, std::int64_t t, Eigen::Ref<Same<Vec<T>>> p, Eigen::Ref<Same<Vec<T>>> m,
                 Eigen::Ref<Same<Vec<T>>> v, const Eigen::Ref<const Same<Vec<T>>>& g);

/// target <- tau * online + (1 - tau) * target.
template <class T>
void soft_update(Vec<T>& target, const Vec<T>& online, double tau) {
  target += static_cast<T>(tau) * (online - target);
}

}  // namespace plcbc::rl::nn
