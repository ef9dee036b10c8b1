#include "rl/nn.h"

#include <cblas.h>

#include <cmath>

#include "common/errors.h"
#include "rl/rl_random.h"

namespace plcbc::rl::nn {

template <class T>
Eigen::Index Mlp<T>::offset(int l) const {
  Eigen::Index off = 0;
  for (int k = 0; k < l; ++k) off += static_cast<Eigen::Index>(sizes[k + 1]) * (sizes[k] + 1);
  return off;
}

template <class T>
Mlp<T> make_mlp(const std::vector<int>& sizes, std::mt19937_64& rng) {
  if (sizes.size() < 2) throw InputError("mlp: needs at least input and output sizes");
  Mlp<T> net;
  net.sizes = sizes;
  net.params.resize(net.offset(net.layers()));
  Eigen::Index p = 0;
  for (int l = 0; l < net.layers(); ++l) {
    const double bound = 1.0 / std::sqrt(static_cast<double>(sizes[l]));
    const Eigen::Index count = static_cast<Eigen::Index>(sizes[l + 1]) * (sizes[l] + 1);
    for (Eigen::Index i = 0; i < count; ++i)
      net.params[p++] = static_cast<T>(bound * (2.0 * uniform01(rng) - 1.0));
  }
  return net;
}

void set_blas_threads(int threads) { openblas_set_num_threads(threads); }

namespace {

/// C = op(A) op(B) (+ C when accumulate), column-major, through OpenBLAS: its kernels are chosen
/// for the CPU at run time (AVX-512 here), where Eigen's are fixed by the compile flags.
template <class A, class B, class C>
void gemm(bool trans_a, const A& a, bool trans_b, const B& b, C& c) {
  using T = typename C::Scalar;
  const int m = static_cast<int>(c.rows()), n = static_cast<int>(c.cols());
  const int k = static_cast<int>(trans_a ? a.rows() : a.cols());
  const auto ta = trans_a ? CblasTrans : CblasNoTrans, tb = trans_b ? CblasTrans : CblasNoTrans;
  const int lda = static_cast<int>(a.outerStride()), ldb = static_cast<int>(b.outerStride());
  const int ldc = static_cast<int>(c.outerStride());
  if constexpr (std::is_same_v<T, float>)
    cblas_sgemm(CblasColMajor, ta, tb, m, n, k, 1.0f, a.data(), lda, b.data(), ldb, 0.0f,
                c.data(), ldc);
  else
    cblas_dgemm(CblasColMajor, ta, tb, m, n, k, 1.0, a.data(), lda, b.data(), ldb, 0.0,
                c.data(), ldc);
}

template <class T>
struct Layer {
  Eigen::Map<const Mat<T>> W;
  Eigen::Map<const Vec<T>> b;
};
template <class T>
Layer<T> layer(const Mlp<T>& net, int l) {
  const int in = net.sizes[l], out = net.sizes[l + 1];
  const T* p = net.params.data() + net.offset(l);
  return {Eigen::Map<const Mat<T>>(p, out, in), Eigen::Map<const Vec<T>>(p + out * in, out)};
}
}  // namespace

template <class T>
const Mat<T>& forward(const Mlp<T>& net, const Mat<T>& X, Tape<T>& tape) {
  if (X.rows() != net.in()) throw InputError("mlp: input size differs from the network's");
  const int L = net.layers();
  tape.act.resize(static_cast<std::size_t>(L + 1));
  tape.act[0] = X;
  for (int l = 0; l < L; ++l) {
    const auto [W, b] = layer(net, l);
    Mat<T>& y = tape.act[static_cast<std::size_t>(l + 1)];
    y.resize(W.rows(), X.cols());
    gemm(false, W, false, tape.act[static_cast<std::size_t>(l)], y);
    y.colwise() += b;
    if (l + 1 < L) y = y.cwiseMax(T(0));
  }
  return tape.act.back();
}

template <class T>
Vec<T> forward_one(const Mlp<T>& net, const Vec<T>& x) {
  if (x.size() != net.in()) throw InputError("mlp: input size differs from the network's");
  Vec<T> h = x;
  for (int l = 0; l < net.layers(); ++l) {
    const auto [W, b] = layer(net, l);
    Vec<T> y = W * h + b;
    if (l + 1 < net.layers()) y = y.cwiseMax(T(0));
    h = std::move(y);
  }
  return h;
}

template <class T>
void backward(const Mlp<T>& net, Tape<T>& tape, const Mat<T>& dY, Same<Vec<T>>* grad,
              Same<Mat<T>>* dX) {
  const int L = net.layers();
  tape.delta.resize(static_cast<std::size_t>(L));
  if (grad) grad->resize(net.params.size());
  for (int l = L - 1; l >= 0; --l) {
    const auto [W, b] = layer(net, l);
    // dL/d(pre-activation) of layer l: dY for the last layer, else what layer l + 1 wrote.
    const Mat<T>& d = l == L - 1 ? dY : tape.delta[static_cast<std::size_t>(l)];
    const Mat<T>& x = tape.act[static_cast<std::size_t>(l)];
    if (grad) {
      T* g = grad->data() + net.offset(l);
      Eigen::Map<Mat<T>> gW(g, W.rows(), W.cols());
      Eigen::Map<Vec<T>> gb(g + W.size(), W.rows());
      gemm(false, d, true, x, gW);
      gb = d.col(0);  // the sum of the columns, column by column (contiguous)
      for (Eigen::Index k = 1; k < d.cols(); ++k) gb += d.col(k);
    }
    if (l > 0) {  // through layer l - 1's ReLU: its output x is positive exactly where it passed
      Mat<T>& prev = tape.delta[static_cast<std::size_t>(l - 1)];
      prev.resize(W.cols(), d.cols());
      gemm(true, W, false, d, prev);
      prev.array() *= (x.array() > T(0)).template cast<T>();
    } else if (dX) {
      dX->resize(W.cols(), d.cols());
      gemm(true, W, false, d, *dX);
    }
  }
}

template <class T>
Adam<T> make_adam(Eigen::Index size, double lr) {
  Adam<T> o;
  o.lr = lr;
  o.m = Vec<T>::Zero(size);
  o.v = Vec<T>::Zero(size);
  return o;
}

template <class T>
void adam_update(const Adam<T>& o, std::int64_t t, Eigen::Ref<Same<Vec<T>>> p, Eigen::Ref<Same<Vec<T>>> m,
                 Eigen::Ref<Same<Vec<T>>> v, const Eigen::Ref<const Same<Vec<T>>>& g) {
  const double bc1 = 1.0 - std::pow(o.beta1, static_cast<double>(t));
  const double bc2 = 1.0 - std::pow(o.beta2, static_cast<double>(t));
  m = static_cast<T>(o.beta1) * m + static_cast<T>(1.0 - o.beta1) * g;
  v = static_cast<T>(o.beta2) * v + static_cast<T>(1.0 - o.beta2) * g.cwiseProduct(g);
  const T step = static_cast<T>(o.lr / bc1), inv_sqrt_bc2 = static_cast<T>(1.0 / std::sqrt(bc2));
  p.array() -= step * m.array() / (v.array().sqrt() * inv_sqrt_bc2 + static_cast<T>(o.eps));
}

template <class T>
void adam_step(Adam<T>& o, Vec<T>& p, const Vec<T>& g) {
  adam_update(o, ++o.step, p, o.m, o.v, g);
}

#define PLCBC_NN_INSTANTIATE(T)                                                            \
  template struct Mlp<T>;                                                                  \
  template Mlp<T> make_mlp<T>(const std::vector<int>&, std::mt19937_64&);                  \
  template const Mat<T>& forward<T>(const Mlp<T>&, const Mat<T>&, Tape<T>&);               \
  template Vec<T> forward_one<T>(const Mlp<T>&, const Vec<T>&);                            \
  template void backward<T>(const Mlp<T>&, Tape<T>&, const Mat<T>&, Vec<T>*, Mat<T>*);      \
  template Adam<T> make_adam<T>(Eigen::Index, double);                                     \
  template void adam_step<T>(Adam<T>&, Vec<T>&, const Vec<T>&);                          \
  template void adam_update<T>(const Adam<T>&, std::int64_t, Eigen::Ref<Vec<T>>,           \
                               Eigen::Ref<Vec<T>>, Eigen::Ref<Vec<T>>,                     \
                               const Eigen::Ref<const Vec<T>>&);
PLCBC_NN_INSTANTIATE(float)
PLCBC_NN_INSTANTIATE(double)
#undef PLCBC_NN_INSTANTIATE

}  // namespace plcbc::rl::nn
