#include "rl/rl_config.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>

#include "common/atomic_file.h"
#include "common/errors.h"

namespace plcbc::rl {
namespace {

TEST(RlConfig, DdpgIsTd3WithOneCriticNoDelayNoSmoothing) {
  const auto d = ddpg_defaults(), t = td3_defaults();
  EXPECT_EQ(d.n_critics, 1);
  EXPECT_EQ(d.policy_delay, 1);
  EXPECT_EQ(d.target_noise, 0.0);
  EXPECT_EQ(t.n_critics, 2);
  EXPECT_EQ(t.policy_delay, 2);
  EXPECT_GT(t.target_noise, 0.0);
}

TEST(RlConfig, YamlOverridesKnownKeys) {
  TrainConfig c = default_config(Algo::Plcbc);
  EXPECT_EQ(c.off_policy.random_steps, 0);  // PLCBC never acts at random
  apply_yaml(c, "train: {eval_every: 3}\noff_policy: {kl_lambda: 2.5, kl_reference: previous}\n",
             "t.yaml");
  EXPECT_EQ(c.eval_every, 3);
  EXPECT_EQ(c.off_policy.kl_lambda, 2.5);
  EXPECT_EQ(c.off_policy.kl_reference, KlReference::Previous);
  validate(c);
  apply_yaml(c, "off_policy: {critic_input: mpc_parameter, residual_hidden: 32}\n"
                "train: {safety_filter: true}\n", "t.yaml");
  EXPECT_EQ(c.off_policy.critic_input, CriticInput::MpcParameter);
  EXPECT_EQ(c.off_policy.residual_hidden, 32);
  EXPECT_TRUE(c.safety_filter);
  apply_yaml(c, "off_policy: {clip_gradient: inward}\n", "t.yaml");
  EXPECT_EQ(c.off_policy.clip_gradient, ClipGradient::Inward);
  EXPECT_EQ(c.filter_outside, FilterOutside::Pass);
  apply_yaml(c, "train: {filter_outside: least_violation}\n", "t.yaml");
  EXPECT_EQ(c.filter_outside, FilterOutside::LeastViolation);
  EXPECT_THROW(apply_yaml(c, "train: {filter_outside: brake}\n", "k.yaml"), InputError);
  EXPECT_EQ(c.off_policy.residual_base, ResidualBase::Affine);
  apply_yaml(c, "off_policy: {residual_base: applied}\n", "t.yaml");
  EXPECT_EQ(c.off_policy.residual_base, ResidualBase::Applied);
  EXPECT_THROW(apply_yaml(c, "off_policy: {residual_base: clipped}\n", "k.yaml"), InputError);
}

TEST(RlConfig, EnumKeysRejectUnknownNamesListingTheValidOnes) {
  TrainConfig c = default_config(Algo::Plcbc);
  try {
    apply_yaml(c, "off_policy: {kl_reference: mpc}\n", "k.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("off_policy.kl_reference"), std::string::npos) << m;
    EXPECT_NE(m.find("'previous'"), std::string::npos) << m;
  }
  EXPECT_THROW(apply_yaml(c, "off_policy: {critic_input: all}\n", "k.yaml"), InputError);
  EXPECT_THROW(apply_yaml(c, "train: {safety_filter: maybe}\n", "k.yaml"), InputError);
}

TEST(RlConfig, Td3DefaultsAreTd3s) {
  EXPECT_EQ(parse_algo("td3"), Algo::Td3);
  const TrainConfig c = default_config(Algo::Td3);
  EXPECT_EQ(c.off_policy.n_critics, 2);
  EXPECT_EQ(c.off_policy.policy_delay, 2);
}

TEST(RlConfig, UnknownKeyOrSectionIsAnInputErrorNamingIt) {
  TrainConfig c;
  try {
    apply_yaml(c, "off_policy: {kl_lamda: 1}\n", "h.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("off_policy.kl_lamda"), std::string::npos) << e.what();
  }
  EXPECT_THROW(apply_yaml(c, "offpolicy: {gamma: 0.9}\n", "h.yaml"), InputError);
  EXPECT_THROW(apply_yaml(c, "ppo: {workers: many}\n", "h.yaml"), InputError);
}

// Settings the learner does not offer (docs/tuning.md measures them) are unknown keys like any
// other, and critic_input has no value `both`.
TEST(RlConfig, SettingsNotOfferedAreRefusedNamingThem) {
  for (const std::string key :
       {"off_policy.region_start", "off_policy.region_lr_warmup", "off_policy.kl_lambda_start",
        "off_policy.kl_decay_updates", "train.filter_box_scale"}) {
    const std::string section = key.substr(0, key.find('.')), name = key.substr(key.find('.') + 1);
    TrainConfig c = default_config(Algo::Plcbc);
    try {
      apply_yaml(c, section + ": {" + name + ": 5}\n", "t.yaml");
      ADD_FAILURE() << "accepted " << key;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("t.yaml: unknown key '" + key + "'"),
                std::string::npos)
          << e.what();
    }
  }
  TrainConfig c = default_config(Algo::Plcbc);
  try {
    apply_yaml(c, "off_policy: {critic_input: both}\n", "t.yaml");
    FAIL() << "accepted critic_input: both";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("off_policy.critic_input: must be one of 'observation', 'mpc_parameter'"),
              std::string::npos)
        << m;
  }
}

// A document with no keys (empty, or only a comment) leaves the config as it is.
TEST(RlConfig, ADocumentWithNoKeysChangesNothing) {
  const TrainConfig d = default_config(Algo::Mpc);
  for (const std::string yaml : {"", "\n", "# mpc runs on its defaults\n"}) {
    TrainConfig c = d;
    apply_yaml(c, yaml, "empty.yaml");
    EXPECT_EQ(to_yaml(c), to_yaml(d)) << "'" << yaml << "'";
  }
}

// ".inf" and "1e300" parse as doubles: every real field must be finite, a step size <= 1.
TEST(RlConfig, NonFiniteRealsAndHugeStepSizesAreRejected) {
  for (const std::string yaml : {"off_policy: {critic_lr: .inf}\n", "ppo: {lr: 1e300}\n",
                                 "off_policy: {noise_std: .nan}\n", "supervised: {lr: 2}\n"}) {
    TrainConfig c;
    apply_yaml(c, yaml, "h.yaml");
    const std::string field = yaml.substr(0, yaml.find(':')) + "." +
                              yaml.substr(yaml.find('{') + 1, yaml.find(':', yaml.find('{')) -
                                                                  yaml.find('{') - 1);
    try {
      validate(c);
      ADD_FAILURE() << "accepted " << yaml;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
  TrainConfig c;
  apply_yaml(c, "off_policy: {critic_lr: 1}\n", "h.yaml");
  EXPECT_NO_THROW(validate(c));
}

TEST(RlConfig, ValidateRejectsOutOfRange) {
  TrainConfig c;
  c.off_policy.tau = 1.5;
  EXPECT_THROW(validate(c), InputError);
  c = TrainConfig{};
  c.off_policy.kl_sigma = 0.0;  // the KL term's sigma is explicit now, never 0
  EXPECT_THROW(validate(c), InputError);
  c = TrainConfig{};
  c.off_policy.residual_hidden = -1;
  EXPECT_THROW(validate(c), InputError);
}

TEST(RlConfig, ResolvedYamlRoundTrips) {
  TrainConfig c = default_config(Algo::Dppo);
  c.ppo.clip = 0.123456789012345;
  c.eval_seed = 42;
  TrainConfig back = default_config(Algo::Dppo);
  apply_yaml(back, to_yaml(c), "resolved");
  EXPECT_EQ(back.ppo.clip, c.ppo.clip);
  EXPECT_EQ(back.eval_seed, 42u);
  EXPECT_EQ(to_yaml(back), to_yaml(c));
}

TEST(RlConfig, AlgoNames) {
  EXPECT_EQ(parse_algo("sp-ddpg"), Algo::SpDdpg);
  EXPECT_THROW(parse_algo("sac"), InputError);
  for (const Algo a : {Algo::Plcbc, Algo::SpDdpg, Algo::Mpc}) EXPECT_TRUE(needs_law(a));
  for (const Algo a : {Algo::Ddpg, Algo::Td3, Algo::Dppo}) EXPECT_FALSE(needs_law(a));
}

/// The algorithm a variant file modifies: the longest algorithm name its name starts with
/// (plcbc-no-box -> plcbc).
Algo variant_algo(const std::string& variant) {
  std::string best;
  for (const auto& a : algo_names())
    if (variant.rfind(a + "-", 0) == 0 && a.size() > best.size()) best = a;
  if (best.empty()) throw InputError("variant '" + variant + "' names no algorithm");
  return parse_algo(best);
}

/// Each key of the YAML file at `path`, as a one-key document.
std::vector<std::pair<std::string, std::string>> one_key_documents(const std::string& path) {
  std::vector<std::pair<std::string, std::string>> out;
  const YAML::Node root = YAML::Load(read_file(path));
  if (root.IsNull()) return out;
  for (const auto& sec : root)
    for (const auto& kv : sec.second) {
      YAML::Node doc;
      doc[sec.first.as<std::string>()][kv.first.as<std::string>()] = kv.second;
      YAML::Emitter e;
      e << doc;
      out.emplace_back(sec.first.as<std::string>() + "." + kv.first.as<std::string>(), e.c_str());
    }
  return out;
}

// configs/rl/<env>/<algo>.yaml holds only keys whose value differs from the algorithm's default,
// and a variant only keys that change the per-env config it is applied over (`train --variant`).
TEST(RlConfig, ShippedConfigsValidateAndChangeEveryKeyTheyName) {
  const auto root = std::filesystem::path(PLCBC_SOURCE_DIR) / "configs" / "rl";
  int files = 0;
  int variants = 0;
  const auto expect_every_key_changes = [](const TrainConfig& base, const std::string& path) {
    for (const auto& [key, doc] : one_key_documents(path)) {
      TrainConfig c = base;
      apply_yaml(c, doc, path);
      EXPECT_TRUE(to_yaml(c) != to_yaml(base)) << path << ": " << key << " restates its value";
    }
  };
  const auto per_env = [](const std::filesystem::path& env_dir, Algo algo) {
    TrainConfig c = default_config(algo);
    const auto f = env_dir / (std::string(to_string(algo)) + ".yaml");
    if (std::filesystem::exists(f)) apply_yaml(c, read_file(f.string()), f.string());
    return c;
  };
  for (const auto& env : std::filesystem::directory_iterator(root))
    for (const auto& f : std::filesystem::directory_iterator(env.path())) {
      if (f.is_directory()) {  // variants/
        for (const auto& v : std::filesystem::directory_iterator(f.path())) {
          const TrainConfig base = per_env(env.path(), variant_algo(v.path().stem().string()));
          TrainConfig c = base;
          apply_yaml(c, read_file(v.path().string()), v.path().string());
          validate(c);
          expect_every_key_changes(base, v.path().string());
          ++variants;
        }
        continue;
      }
      const TrainConfig base = default_config(parse_algo(f.path().stem().string()));
      TrainConfig c = base;
      apply_yaml(c, read_file(f.path().string()), f.path().string());
      validate(c);
      expect_every_key_changes(base, f.path().string());
      ++files;
    }
  EXPECT_GT(files, 0);
  EXPECT_GT(variants, 0);
}

}  // namespace
}  // namespace plcbc::rl
