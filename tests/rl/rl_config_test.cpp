#include "rl/rl_config.h"

#include <gtest/gtest.h>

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
}

}  // namespace
}  // namespace plcbc::rl

#include <filesystem>

#include "common/atomic_file.h"

namespace plcbc::rl {
namespace {

TEST(RlConfig, ShippedPerEnvConfigsParseAndValidate) {
  const auto root = std::filesystem::path(PLCBC_SOURCE_DIR) / "configs" / "rl";
  int files = 0;
  int variants = 0;
  for (const auto& env : std::filesystem::directory_iterator(root))
    for (const auto& f : std::filesystem::directory_iterator(env.path())) {
      if (f.is_directory()) {  // variants/: named overrides, valid over any algorithm's defaults
        for (const auto& v : std::filesystem::directory_iterator(f.path())) {
          TrainConfig c = default_config(Algo::Plcbc);
          apply_yaml(c, read_file(v.path().string()), v.path().string());
          validate(c);
          ++variants;
        }
        continue;
      }
      const std::string algo = f.path().stem().string();
      TrainConfig c = default_config(parse_algo(algo));
      apply_yaml(c, read_file(f.path().string()), f.path().string());
      validate(c);
      ++files;
    }
  EXPECT_EQ(files, 18);  // 3 envs x (plcbc, ddpg, td3, sp-ddpg, dppo, mpc)
  EXPECT_GT(variants, 0);
}

}  // namespace
}  // namespace plcbc::rl
