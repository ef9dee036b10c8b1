#include "rl/archive.h"

#include <torch/torch.h>

#include <cstring>

#include "common/errors.h"

namespace plcbc::rl {

namespace {

torch::Tensor read_tensor(torch::serialize::InputArchive& ar, const std::string& key) {
  // A fresh tensor per key: InputArchive::read into a defined tensor calls set_() on it.
  torch::Tensor t;
  ar.read(key, t);
  return t.contiguous();
}

void check(const torch::Tensor& t, torch::ScalarType type, const std::vector<int64_t>& shape,
           const std::string& key) {
  if (t.scalar_type() != type || !t.sizes().equals(shape))
    throw InputError("checkpoint: '" + key + "' has the wrong type or shape (a different config?)");
}

}  // namespace

void save_int(torch::serialize::OutputArchive& ar, const std::string& key, int64_t v) {
  ar.write(key, torch::tensor({v}, torch::kLong));
}

int64_t load_int(torch::serialize::InputArchive& ar, const std::string& key) {
  const auto t = read_tensor(ar, key);
  check(t, torch::kLong, {1}, key);
  return t.item<int64_t>();
}

void save_string(torch::serialize::OutputArchive& ar, const std::string& key,
                 const std::string& s) {
  // Stored as bytes in a uint8 tensor: exact for any content.
  auto t = torch::empty({static_cast<int64_t>(s.size())}, torch::kUInt8);
  if (!s.empty()) std::memcpy(t.data_ptr(), s.data(), s.size());
  ar.write(key, t);
}

std::string load_string(torch::serialize::InputArchive& ar, const std::string& key) {
  const auto t = read_tensor(ar, key);
  if (t.scalar_type() != torch::kUInt8 || t.dim() != 1)
    throw InputError("checkpoint: '" + key + "' is not a string");
  return std::string(static_cast<const char*>(t.data_ptr()), static_cast<std::size_t>(t.numel()));
}

void save_array(torch::serialize::OutputArchive& ar, const std::string& key,
                const nn::Mat<double>& a) {
  // Column-major [rows, cols] is row-major [cols, rows].
  ar.write(key, torch::from_blob(const_cast<double*>(a.data()), {a.cols(), a.rows()},
                                 torch::kDouble).clone());
}

void save_array(torch::serialize::OutputArchive& ar, const std::string& key,
                const nn::Vec<float>& a) {
  ar.write(key, torch::from_blob(const_cast<float*>(a.data()), {a.size()}, torch::kFloat).clone());
}

void save_array(torch::serialize::OutputArchive& ar, const std::string& key,
                const std::vector<int64_t>& a) {
  ar.write(key, torch::tensor(a, torch::kLong));
}

void load_array(torch::serialize::InputArchive& ar, const std::string& key, nn::Mat<double>& a) {
  const auto t = read_tensor(ar, key);
  check(t, torch::kDouble, {a.cols(), a.rows()}, key);
  std::memcpy(a.data(), t.data_ptr<double>(), sizeof(double) * static_cast<std::size_t>(a.size()));
}

void load_array(torch::serialize::InputArchive& ar, const std::string& key, nn::Vec<float>& a) {
  const auto t = read_tensor(ar, key);
  check(t, torch::kFloat, {a.size()}, key);
  std::memcpy(a.data(), t.data_ptr<float>(), sizeof(float) * static_cast<std::size_t>(a.size()));
}

void load_array(torch::serialize::InputArchive& ar, const std::string& key,
                std::vector<int64_t>& a) {
  const auto t = read_tensor(ar, key);
  check(t, torch::kLong, {static_cast<int64_t>(a.size())}, key);
  std::memcpy(a.data(), t.data_ptr<int64_t>(), sizeof(int64_t) * a.size());
}

void save_net(torch::serialize::OutputArchive& ar, const std::string& key,
              const nn::Mlp<float>& n) {
  save_array(ar, key, n.params);
}

void load_net(torch::serialize::InputArchive& ar, const std::string& key, nn::Mlp<float>& n) {
  load_array(ar, key, n.params);
}

void save_adam(torch::serialize::OutputArchive& ar, const std::string& key,
               const nn::Adam<float>& o) {
  save_int(ar, key + ".step", o.step);
  save_array(ar, key + ".m", o.m);
  save_array(ar, key + ".v", o.v);
}

void load_adam(torch::serialize::InputArchive& ar, const std::string& key, nn::Adam<float>& o) {
  o.step = load_int(ar, key + ".step");
  if (o.step < 0) throw InputError("checkpoint: '" + key + ".step' is negative");
  load_array(ar, key + ".m", o.m);
  load_array(ar, key + ".v", o.v);
}

}  // namespace plcbc::rl
