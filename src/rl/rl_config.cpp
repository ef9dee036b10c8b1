#include "rl/rl_config.h"

#include <cmath>
#include <yaml-cpp/yaml.h>

#include <sstream>
#include <type_traits>
#include <variant>

#include "common/errors.h"
#include "common/yaml_keys.h"

namespace plcbc::rl {

namespace {

struct AlgoName {
  Algo algo;
  const char* name;
};
constexpr AlgoName kAlgoNames[] = {{Algo::Plcbc, "plcbc"},
                                   {Algo::Ddpg, "ddpg"},
                                   {Algo::Td3, "td3"},
                                   {Algo::SpDdpg, "sp-ddpg"},
                                   {Algo::Dppo, "dppo"},
                                   {Algo::Mpc, "mpc"}};

/// The YAML names of the enum keys, in declaration order.
template <class E>
struct EnumNames;
template <>
struct EnumNames<KlReference> {
  static constexpr const char* names[] = {"initial", "previous"};
};
template <>
struct EnumNames<CriticInput> {
  static constexpr const char* names[] = {"observation", "mpc_parameter"};
};
template <>
struct EnumNames<ClipGradient> {
  static constexpr const char* names[] = {"zero", "inward"};
};

template <>
struct EnumNames<ResidualBase> {
  static constexpr const char* names[] = {"affine", "applied"};
};

template <>
struct EnumNames<FilterOutside> {
  static constexpr const char* names[] = {"pass", "least_violation"};
};

template <class E>
const char* enum_name(E e) {
  return EnumNames<E>::names[static_cast<int>(e)];
}

template <class E>
E parse_enum(const std::string& text, const std::string& where) {
  std::string all;
  int i = 0;
  for (const char* n : EnumNames<E>::names) {
    if (text == n) return static_cast<E>(i);
    all += std::string(i++ ? ", " : "") + "'" + n + "'";
  }
  throw InputError(where + ": must be one of " + all + " (got '" + text + "')");
}

/// One configurable key: its section, name and the field it writes.
struct Field {
  const char* section;
  const char* key;
  std::variant<int*, double*, std::uint64_t*, bool*, KlReference*, CriticInput*, ClipGradient*,
               ResidualBase*, FilterOutside*>
      target;
};

std::vector<Field> fields(TrainConfig& c) {
  auto& o = c.off_policy;
  auto& s = c.supervised;
  auto& p = c.ppo;
  return {
      {"train", "eval_every", &c.eval_every},
      {"train", "eval_episodes", &c.eval_episodes},
      {"train", "eval_seed", &c.eval_seed},
      {"train", "checkpoint_every", &c.checkpoint_every},
      {"train", "safety_filter", &c.safety_filter},
      {"train", "filter_box", &c.filter_box},
      {"train", "filter_outside", &c.filter_outside},
      {"train", "violation_cost", &c.violation_cost},
      {"off_policy", "hidden", &o.hidden},
      {"off_policy", "batch_size", &o.batch_size},
      {"off_policy", "buffer_size", &o.buffer_size},
      {"off_policy", "gamma", &o.gamma},
      {"off_policy", "tau", &o.tau},
      {"off_policy", "actor_lr", &o.actor_lr},
      {"off_policy", "critic_lr", &o.critic_lr},
      {"off_policy", "noise_std", &o.noise_std},
      {"off_policy", "random_steps", &o.random_steps},
      {"off_policy", "learning_starts", &o.learning_starts},
      {"off_policy", "updates_per_step", &o.updates_per_step},
      {"off_policy", "n_critics", &o.n_critics},
      {"off_policy", "policy_delay", &o.policy_delay},
      {"off_policy", "target_noise", &o.target_noise},
      {"off_policy", "target_noise_clip", &o.target_noise_clip},
      {"off_policy", "kl_lambda", &o.kl_lambda},
      {"off_policy", "kl_sigma", &o.kl_sigma},
      {"off_policy", "kl_reference", &o.kl_reference},
      {"off_policy", "critic_input", &o.critic_input},
      {"off_policy", "clip_gradient", &o.clip_gradient},
      {"off_policy", "residual_hidden", &o.residual_hidden},
      {"off_policy", "residual_lr", &o.residual_lr},
      {"off_policy", "residual_base", &o.residual_base},
      {"off_policy", "residual_start", &o.residual_start},
      {"supervised", "rollout_episodes", &s.rollout_episodes},
      {"supervised", "sampled_states", &s.sampled_states},
      {"supervised", "epochs", &s.epochs},
      {"supervised", "batch_size", &s.batch_size},
      {"supervised", "lr", &s.lr},
      {"ppo", "workers", &p.workers},
      {"ppo", "hidden", &p.hidden},
      {"ppo", "lr", &p.lr},
      {"ppo", "gamma", &p.gamma},
      {"ppo", "gae_lambda", &p.gae_lambda},
      {"ppo", "clip", &p.clip},
      {"ppo", "epochs", &p.epochs},
      {"ppo", "minibatch", &p.minibatch},
      {"ppo", "value_coef", &p.value_coef},
      {"ppo", "entropy_coef", &p.entropy_coef},
      {"ppo", "max_grad_norm", &p.max_grad_norm},
      {"ppo", "init_log_std", &p.init_log_std},
  };
}

void set_field(const Field& f, const YAML::Node& v, const std::string& where) {
  try {
    std::visit(
        [&](auto* ptr) {
          using T = std::remove_pointer_t<decltype(ptr)>;
          if (!v.IsScalar()) throw InputError(where + ": expected a scalar");
          if constexpr (std::is_enum_v<T>)
            *ptr = parse_enum<T>(v.Scalar(), where);
          else
            *ptr = v.as<T>();
        },
        f.target);
  } catch (const YAML::Exception&) {
    throw InputError(where + ": value '" + (v.IsScalar() ? v.Scalar() : "<non-scalar>") +
                     "' has the wrong type");
  }
}

void require(bool ok, const std::string& key, const std::string& why) {
  if (!ok) throw InputError("config: " + key + " " + why);
}

std::string shortest(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

/// The largest accepted learning rate of any learner (the shipped configs use 1e-4 to 3e-3).
constexpr double kMaxLearningRate = 1.0;

}  // namespace

const char* to_string(KlReference r) { return enum_name(r); }
const char* to_string(CriticInput c) { return enum_name(c); }
const char* to_string(ClipGradient g) { return enum_name(g); }
const char* to_string(ResidualBase b) { return enum_name(b); }

Algo parse_algo(const std::string& name) {
  for (const auto& a : kAlgoNames)
    if (name == a.name) return a.algo;
  std::string all;
  for (const auto& a : kAlgoNames) all += std::string(all.empty() ? "" : "|") + a.name;
  throw InputError("unknown algorithm '" + name + "' (expected " + all + ")");
}

const char* to_string(Algo a) {
  for (const auto& x : kAlgoNames)
    if (x.algo == a) return x.name;
  return "?";
}

bool needs_law(Algo algo) {
  return algo == Algo::Plcbc || algo == Algo::SpDdpg || algo == Algo::Mpc;
}

std::vector<std::string> algo_names() {
  std::vector<std::string> out;
  for (const auto& a : kAlgoNames) out.emplace_back(a.name);
  return out;
}

OffPolicyConfig ddpg_defaults() { return {}; }

OffPolicyConfig td3_defaults() {
  OffPolicyConfig c;
  c.n_critics = 2;
  c.policy_delay = 2;
  c.target_noise = 0.2;
  c.target_noise_clip = 0.5;
  return c;
}

OffPolicyConfig plcbc_defaults() {
  OffPolicyConfig c;
  c.random_steps = 0;  // random actions would throw away the MPC initialisation
  c.learning_starts = c.batch_size;
  return c;
}

TrainConfig default_config(Algo algo) {
  TrainConfig c;
  c.algo = algo;
  if (algo == Algo::Plcbc) c.off_policy = plcbc_defaults();
  if (algo == Algo::Td3) c.off_policy = td3_defaults();
  if (algo == Algo::SpDdpg) c.off_policy.random_steps = 0;  // act with the pre-trained actor
  return c;
}

void apply_yaml(TrainConfig& cfg, const std::string& yaml_text, const std::string& origin) {
  YAML::Node root;
  try {
    root = load_yaml_bounded(yaml_text, origin);
  } catch (const YAML::Exception& e) {
    throw InputError(origin + ": not valid YAML: " + e.what());
  }
  if (root.IsNull()) return;
  if (!root.IsMap()) throw InputError(origin + ": expected a mapping of sections");
  reject_duplicate_keys(root, origin);
  const auto table = fields(cfg);
  for (const auto& sec : root) {
    const std::string section = sec.first.as<std::string>();
    bool known_section = false;
    for (const auto& f : table) known_section |= section == f.section;
    if (!known_section)
      throw InputError(origin + ": unknown section '" + section +
                       "' (expected train, off_policy, supervised, ppo)");
    if (!sec.second.IsMap()) throw InputError(origin + ": section '" + section + "' is not a map");
    for (const auto& kv : sec.second) {
      const std::string key = kv.first.as<std::string>();
      const Field* hit = nullptr;
      for (const auto& f : table)
        if (section == f.section && key == f.key) hit = &f;
      if (!hit) throw InputError(origin + ": unknown key '" + excerpt(section + "." + key) + "'");
      set_field(*hit, kv.second, origin + ": " + section + "." + key);
    }
  }
}

namespace {

// Every real-valued field is finite (".inf" and ".nan" parse as doubles), and every step size
// (a key ending in "lr") is at most kMaxLearningRate: beyond it Adam's first step already
// moves each weight by more than its whole initial range.
void require_finite_reals(const TrainConfig& c) {
  TrainConfig copy = c;  // fields() hands out pointers into a mutable config
  for (const Field& f : fields(copy)) {
    const auto* v = std::get_if<double*>(&f.target);
    if (!v) continue;
    const std::string name = std::string(f.section) + "." + f.key;
    require(std::isfinite(**v), name, "must be finite");
    const std::string key = f.key;
    if (key.size() >= 2 && key.compare(key.size() - 2, 2, "lr") == 0)
      require(**v <= kMaxLearningRate, name, "must be <= " + shortest(kMaxLearningRate));
  }
}

}  // namespace

void validate(const TrainConfig& c) {
  require_finite_reals(c);
  const auto& o = c.off_policy;
  require(c.eval_every >= 1, "train.eval_every", "must be >= 1");
  require(c.eval_episodes >= 1, "train.eval_episodes", "must be >= 1");
  require(c.checkpoint_every >= 1, "train.checkpoint_every", "must be >= 1");
  require(std::isfinite(c.violation_cost) && c.violation_cost >= 0, "train.violation_cost",
          "must be finite and >= 0");
  require(o.hidden >= 1, "off_policy.hidden", "must be >= 1");
  require(o.batch_size >= 1, "off_policy.batch_size", "must be >= 1");
  require(o.buffer_size >= 1, "off_policy.buffer_size", "must be >= 1");
  require(o.gamma >= 0 && o.gamma <= 1, "off_policy.gamma", "must be in [0, 1]");
  require(o.tau >= 0 && o.tau <= 1, "off_policy.tau", "must be in [0, 1]");
  require(o.actor_lr > 0 && o.critic_lr > 0, "off_policy.actor_lr/critic_lr", "must be > 0");
  require(o.noise_std >= 0, "off_policy.noise_std", "must be >= 0");
  require(o.random_steps >= 0, "off_policy.random_steps", "must be >= 0");
  require(o.learning_starts >= 1, "off_policy.learning_starts", "must be >= 1");
  require(o.updates_per_step >= 0, "off_policy.updates_per_step", "must be >= 0");
  require(o.n_critics == 1 || o.n_critics == 2, "off_policy.n_critics", "must be 1 or 2");
  require(o.policy_delay >= 1, "off_policy.policy_delay", "must be >= 1");
  require(o.target_noise >= 0 && o.target_noise_clip >= 0, "off_policy.target_noise", ">= 0");
  require(o.kl_lambda >= 0, "off_policy.kl_lambda", "must be >= 0");
  require(o.kl_sigma > 0, "off_policy.kl_sigma", "must be > 0");
  require(o.residual_hidden >= 0, "off_policy.residual_hidden", "must be >= 0 (0 = no residual)");
  require(o.residual_lr > 0, "off_policy.residual_lr", "must be > 0");
  require(o.residual_start >= 0, "off_policy.residual_start", "must be >= 0 (actor updates)");
  const auto& s = c.supervised;
  require(s.rollout_episodes >= 0 && s.sampled_states >= 0, "supervised.*", "must be >= 0");
  require(s.rollout_episodes + s.sampled_states > 0, "supervised", "needs some data");
  require(s.epochs >= 0 && s.batch_size >= 1 && s.lr > 0, "supervised.epochs/batch_size/lr",
          "out of range");
  const auto& p = c.ppo;
  require(p.workers >= 1 && p.workers <= 64, "ppo.workers", "must be in [1, 64]");
  require(p.hidden >= 1 && p.epochs >= 1 && p.minibatch >= 1, "ppo.hidden/epochs/minibatch",
          "must be >= 1");
  require(p.lr > 0 && p.clip > 0, "ppo.lr/clip", "must be > 0");
  require(p.gamma >= 0 && p.gamma <= 1 && p.gae_lambda >= 0 && p.gae_lambda <= 1,
          "ppo.gamma/gae_lambda", "must be in [0, 1]");
}

std::string to_yaml(const TrainConfig& cfg) {
  TrainConfig copy = cfg;
  std::ostringstream out;
  out << "# resolved training config (algo " << to_string(cfg.algo) << ")\n";
  std::string section;
  out.precision(17);
  for (const auto& f : fields(copy)) {
    if (section != f.section) {
      section = f.section;
      out << section << ":\n";
    }
    out << "  " << f.key << ": ";
    std::visit(
        [&](auto* ptr) {
          using T = std::remove_pointer_t<decltype(ptr)>;
          if constexpr (std::is_enum_v<T>)
            out << '"' << enum_name(*ptr) << '"';
          else if constexpr (std::is_same_v<T, bool>)
            out << (*ptr ? "true" : "false");
          else
            out << *ptr;
        },
        f.target);
    out << "\n";
  }
  return out.str();
}

}  // namespace plcbc::rl
