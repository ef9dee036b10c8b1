#pragma once
// Checkpoint fields in a torch archive (the checkpoint's container format, rl/checkpoint_file.h):
// numbers, strings and the learners' Eigen arrays. A loaded array must have the shape the config
// gives (InputError naming the key otherwise), so a checkpoint of another config is refused.
#include <torch/serialize/archive.h>

#include <cstdint>
#include <string>
#include <vector>

#include "rl/nn.h"

namespace plcbc::rl {

void save_int(torch::serialize::OutputArchive& ar, const std::string& key, int64_t v);
int64_t load_int(torch::serialize::InputArchive& ar, const std::string& key);
void save_string(torch::serialize::OutputArchive& ar, const std::string& key, const std::string& s);
std::string load_string(torch::serialize::InputArchive& ar, const std::string& key);

void save_array(torch::serialize::OutputArchive& ar, const std::string& key, const nn::Mat<double>& a);
void save_array(torch::serialize::OutputArchive& ar, const std::string& key, const nn::Vec<float>& a);
void save_array(torch::serialize::OutputArchive& ar, const std::string& key,
                const std::vector<int64_t>& a);
/// Loads into `a`, whose size is the expected one.
void load_array(torch::serialize::InputArchive& ar, const std::string& key, nn::Mat<double>& a);
void load_array(torch::serialize::InputArchive& ar, const std::string& key, nn::Vec<float>& a);
void load_array(torch::serialize::InputArchive& ar, const std::string& key,
                std::vector<int64_t>& a);

/// A network's parameters, and an Adam state (step and moments).
void save_net(torch::serialize::OutputArchive& ar, const std::string& key, const nn::Mlp<float>& n);
void load_net(torch::serialize::InputArchive& ar, const std::string& key, nn::Mlp<float>& n);
void save_adam(torch::serialize::OutputArchive& ar, const std::string& key, const nn::Adam<float>& o);
void load_adam(torch::serialize::InputArchive& ar, const std::string& key, nn::Adam<float>& o);

}  // namespace plcbc::rl
