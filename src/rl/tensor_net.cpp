#include "rl/tensor_net.h"

#include <torch/torch.h>

#include <cmath>

#include "common/errors.h"

namespace plcbc::rl {

FlatMlp make_mlp(const std::vector<int64_t>& sizes) {
  if (sizes.size() < 2) throw InputError("mlp: needs at least input and output sizes");
  int64_t total = 0;
  for (std::size_t l = 0; l + 1 < sizes.size(); ++l) total += sizes[l + 1] * (sizes[l] + 1);
  FlatMlp net{sizes, torch::empty({total}, torch::kFloat)};
  int64_t off = 0;
  torch::NoGradGuard no_grad;
  for (std::size_t l = 0; l + 1 < sizes.size(); ++l) {
    const int64_t count = sizes[l + 1] * (sizes[l] + 1);
    const double bound = 1.0 / std::sqrt(static_cast<double>(sizes[l]));
    net.flat.narrow(0, off, count).uniform_(-bound, bound);
    off += count;
  }
  net.flat.set_requires_grad(true);
  return net;
}

torch::Tensor mlp_forward(const FlatMlp& net, const torch::Tensor& params, const torch::Tensor& x) {
  torch::Tensor h = x;
  int64_t off = 0;
  const std::size_t layers = net.sizes.size() - 1;
  for (std::size_t l = 0; l < layers; ++l) {
    const int64_t in = net.sizes[l], out = net.sizes[l + 1];
    const auto w = params.narrow(0, off, out * in).view({out, in});
    const auto b = params.narrow(0, off + out * in, out);
    off += out * (in + 1);
    h = torch::addmm(b, h, w.t());
    if (l + 1 < layers) h = torch::relu(h);
  }
  return h;
}

AdamState make_adam(const std::vector<torch::Tensor>& params, double lr) {
  AdamState o;
  o.lr = lr;
  for (const auto& p : params) {
    o.m.push_back(torch::zeros_like(p, torch::MemoryFormat::Contiguous).detach());
    o.v.push_back(torch::zeros_like(p, torch::MemoryFormat::Contiguous).detach());
  }
  return o;
}

void adam_step(AdamState& o, const std::vector<torch::Tensor>& params,
               const std::vector<torch::Tensor>& grads) {
  torch::NoGradGuard no_grad;
  ++o.step;
  const double bc1 = 1.0 - std::pow(o.beta1, static_cast<double>(o.step));
  const double bc2 = 1.0 - std::pow(o.beta2, static_cast<double>(o.step));
  for (std::size_t i = 0; i < params.size(); ++i) {
    o.m[i].lerp_(grads[i], 1.0 - o.beta1);
    o.v[i].mul_(o.beta2).addcmul_(grads[i], grads[i], 1.0 - o.beta2);
    const auto denom = (o.v[i] / bc2).sqrt_().add_(o.eps);
    auto p = params[i];
    p.addcdiv_(o.m[i], denom, -o.lr / bc1);
  }
}

void assign(torch::Tensor& dst, const torch::Tensor& src, const std::string& what) {
  if (!dst.sizes().equals(src.sizes()))
    throw InputError("checkpoint: '" + what + "' has the wrong shape (a different config?)");
  torch::NoGradGuard no_grad;
  dst.copy_(src);
}

void save_mlp(torch::serialize::OutputArchive& ar, const std::string& key, const FlatMlp& net) {
  ar.write(key, net.flat.detach());
}

void load_mlp(torch::serialize::InputArchive& ar, const std::string& key, FlatMlp& net) {
  torch::Tensor t;
  ar.read(key, t);
  assign(net.flat, t, key);
}

void save_adam(torch::serialize::OutputArchive& ar, const std::string& key, const AdamState& o) {
  torch::serialize::OutputArchive sub;
  save_int(sub, "step", o.step);
  for (std::size_t i = 0; i < o.m.size(); ++i) {
    sub.write("m" + std::to_string(i), o.m[i]);
    sub.write("v" + std::to_string(i), o.v[i]);
  }
  ar.write(key, sub);
}

void load_adam(torch::serialize::InputArchive& ar, const std::string& key, AdamState& o) {
  torch::serialize::InputArchive sub;
  ar.read(key, sub);
  o.step = load_int(sub, "step");
  for (std::size_t i = 0; i < o.m.size(); ++i) {
    torch::Tensor m, v;
    sub.read("m" + std::to_string(i), m);
    sub.read("v" + std::to_string(i), v);
    assign(o.m[i], m, key + ".m");
    assign(o.v[i], v, key + ".v");
  }
}

}  // namespace plcbc::rl
