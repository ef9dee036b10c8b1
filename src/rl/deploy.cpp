#include "rl/deploy.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "common/errors.h"
#include "pwa/export_c.h"
#include "pwa/locate.h"
#include "rl/c_literals.h"
#include "rl/deploy_filter.h"
#include "rl/mlp_actor.h"
#include "rl/region_actor.h"

namespace plcbc::rl {

namespace {

/// The C body of PREFIX_mpc_state(obs, x): the env's MPC parameter from its observation.
std::string state_map(const std::string& env) {
  if (env == "pendulum")
    // obs = (cos th, sin th, thdot) in float32; x = (th wrapped into [-pi, pi), thdot), as
    // angle_normalize_half_open. The float32 observation carries th and thdot to about 1e-7.
    return "  double a = atan2(obs[1], obs[0]);\n"
           "  if (a >= 3.141592653589793) a -= 2.0 * 3.141592653589793;\n"
           "  x[0] = a;\n"
           "  x[1] = obs[2];\n";
  if (env == "quadcopter")  // the observation is the MPC parameter (the tracking error)
    return "  int j;\n  for (j = 0; j < 12; ++j) x[j] = obs[j];\n";
  return "";
}

/// "; libm: ..." for what the header calls (atan2: the pendulum's state map; tanh: the MLP
/// actor's squash; sqrt: the dense QP's Householder steps).
std::string libm_note(bool atan2, bool tanh, bool sqrt) {
  std::string calls;
  for (auto [used, name] : {std::pair{atan2, "atan2"}, {tanh, "tanh"}, {sqrt, "sqrt"}})
    if (used) calls += (calls.empty() ? "" : ", ") + std::string(name);
  return calls.empty() ? "" : "; libm: " + calls;
}

/// `static inline void NAME(const float *in, float *out)`: the ReLU MLP `net` in float, with its
/// tables NAME_params and macros MACRO_LAYERS, MACRO_WIDTH.
std::string mlp_c(const nn::Mlp<float>& net, const std::string& name, const std::string& macro) {
  int width = 0;
  std::string sizes;
  for (std::size_t i = 0; i < net.sizes.size(); ++i) {
    width = std::max(width, net.sizes[i]);
    sizes += (i ? ", " : "") + std::to_string(net.sizes[i]);
  }
  std::ostringstream c;
  c << "/* " << name << ": layer l has weight (out x in, column-major) then bias; ReLU after\n"
    << " * every layer but the last. Layer sizes: " << sizes << ". */\n"
    << "#define " << macro << "_LAYERS " << net.layers() << "\n"
    << "#define " << macro << "_WIDTH " << width << "\n"
    << "static const float " << name << "_params[] = {" << c_table(net.params) << "};\n\n"
    << "static inline void " << name << "(const float *in, float *out) {\n"
    << "  float a[" << macro << "_WIDTH], b[" << macro << "_WIDTH];\n"
    << "  int i, j;\n"
    << "  for (j = 0; j < " << net.in() << "; ++j) a[j] = in[j];\n";
  // One block per layer with its sizes as literals (loops of known length vectorise at -O2).
  // Column by column: each output's sum still runs over j in order, the outputs' sums are
  // independent.
  for (int l = 0; l < net.layers(); ++l) {
    const int n_in = net.sizes[static_cast<std::size_t>(l)];
    const int n_out = net.sizes[static_cast<std::size_t>(l) + 1];
    const std::string no = std::to_string(n_out);
    c << "  { /* layer " << l << ": " << n_in << " -> " << n_out << " */\n"
      << "    const float *w = " << name << "_params + " << net.offset(l) << ", *bias = w + "
      << n_out * n_in << ";\n"
      << "    for (i = 0; i < " << no << "; ++i) b[i] = 0.0f;\n"
      << "    for (j = 0; j < " << n_in << "; ++j) {\n"
      << "      const float aj = a[j], *col = w + j * " << no << ";\n"
      << "      for (i = 0; i < " << no << "; ++i) b[i] += col[i] * aj;\n"
      << "    }\n"
      << "    for (i = 0; i < " << no << "; ++i) {\n"
      << "      const float s = b[i] + bias[i];\n"
      << (l + 1 < net.layers() ? "      a[i] = s < 0.0f ? 0.0f : s;\n" : "      a[i] = s;\n")
      << "    }\n  }\n";
  }
  c << "  for (i = 0; i < " << net.out() << "; ++i) out[i] = a[i];\n"
    << "}\n\n";
  return c.str();
}

/// PREFIX_control_state of a PLCBC run: the region's fine-tuned law, h, the clip, the filter.
std::string region_control_state(const DeployedPolicy& p, const std::string& P,
                                 const std::string& L, const std::string& U, bool filter) {
  const int n = p.x_dim, m = static_cast<int>(p.box.low.size());
  const bool h = p.residual.has_value();
  const bool h_obs = h && p.critic_input == CriticInput::Observation;
  std::ostringstream c;
  c << "static inline int " << P << "_control_state(const double *obs, const double *x, double *u) {\n"
    << "  double lin[" << U << "_U_DIM];\n"
    << "  int i, j, r;\n"
    << "  for (j = 0; j < " << U << "_X_DIM; ++j)\n"
    << "    if (!(x[j] - x[j] == 0.0)) return -1; /* NaN or infinite */\n";
  if (h_obs)
    c << "  for (j = 0; j < " << U << "_OBS_DIM; ++j)\n"
      << "    if (!(obs[j] - obs[j] == 0.0)) return -1;\n";
  else
    c << "  (void)obs;\n";
  c << "  r = " << L << "_safe_region(x, 0);\n"
    << "  if (r < 0) return -1;\n"
    << "  for (i = 0; i < " << U << "_U_DIM; ++i) {\n"
    << "    const double *f = &" << L << "_f0[(r * " << U << "_U_DIM + i) * " << U << "_X_DIM];\n"
    << "    double s = 0.0;\n"
    << "    for (j = 0; j < " << U << "_X_DIM; ++j) s += f[j] * x[j];\n"
    << "    lin[i] = s + " << L << "_g0[r * " << U << "_U_DIM + i];\n"
    << "  }\n";
  if (!h) {
    c << "  for (i = 0; i < " << U << "_U_DIM; ++i) u[i] = " << P << "_clip(i, lin[i]);\n";
  } else {
    const int s_dim = h_obs ? p.obs_dim : n;
    const std::string base = p.residual_base == ResidualBase::Applied
                                 ? "      lin[i] = " + P + "_clip(i, lin[i]); /* base */\n"
                                 : "";
    c << "  {\n"
      << "    float in[" << s_dim + m << "], out[" << U << "_U_DIM];\n"
      << "    for (j = 0; j < " << s_dim << "; ++j) in[j] = (float)" << (h_obs ? "obs" : "x")
      << "[j];\n"
      << "    for (i = 0; i < " << U << "_U_DIM; ++i) {\n"
      << base
      << "      in[" << s_dim << " + i] = (float)lin[i];\n"
      << "    }\n"
      << "    " << P << "_h(in, out);\n"
      << "    for (i = 0; i < " << U << "_U_DIM; ++i) u[i] = " << P
      << "_clip(i, lin[i] + (double)out[i]);\n"
      << "  }\n";
  }
  c << (filter ? "  " + P + "_filter(x, u);\n" : "") << "  return r;\n}\n\n";
  return c.str();
}

}  // namespace

DeployedPolicy deployed_policy(const FinishedRun& run) {
  const std::string run_file = run.dir + "/run.yaml";
  const Algo algo = run.options.algo;
  if (algo != Algo::Plcbc && algo != Algo::Ddpg && algo != Algo::Td3)
    throw InputError(run_file + ": field 'algo' is " + std::string(to_string(algo)) +
                     ": deploy takes a plcbc, ddpg or td3 run");
  const std::string env = run.env->name();
  if (state_map(env).empty())
    throw InputError(run_file + ": field 'env' is " + env +
                     ": the header maps only the pendulum's and the quadcopter's observation to "
                     "the MPC state");
  DeployedPolicy p;
  p.env_name = env;
  p.algo = to_string(algo);
  p.obs_dim = static_cast<int>(run.env->observation_low().size());
  p.x_dim = static_cast<int>(run.env->mpc_parameter().size());
  p.safety_filter = run.config.safety_filter;
  OffPolicy* off = run.agent->off_policy();
  if (algo != Algo::Plcbc) {
    const auto* mlp = off ? dynamic_cast<const MlpActor*>(off->actor.get()) : nullptr;
    if (!mlp) throw std::logic_error("deploy: a ddpg or td3 run without its MLP actor");
    p.actor = mlp->net();
    p.mid = mlp->mid();
    p.half = mlp->half();
    p.box = off->box;
    return p;
  }
  const auto* actor = off ? dynamic_cast<const RegionActor*>(off->actor.get()) : nullptr;
  if (!actor || !run.law) throw std::logic_error("deploy: a plcbc run without its region actor");
  p.law = *run.law;
  const int m = p.law.nu();
  for (std::size_t r = 0; r < p.law.regions.size(); ++r) {
    CriticalRegion& cr = p.law.regions[r];
    cr.F.topRows(m) = actor->weight(static_cast<int64_t>(r));
    cr.g.head(m) = actor->bias(static_cast<int64_t>(r));
  }
  p.box = off->box;
  if (actor->residual()) p.residual = *actor->residual();
  p.residual_base = run.config.off_policy.residual_base;
  p.critic_input = run.config.off_policy.critic_input;
  return p;
}

std::optional<OutputInterval> residual_bound(const DeployedPolicy& p, const Env& env,
                              const RetunedLawReport& report) {
  if (!p.residual) throw std::logic_error("residual_bound: the policy has no h");
  const bool obs = p.critic_input == CriticInput::Observation;
  const Eigen::VectorXd s_lo = obs ? env.observation_low() : p.law.problem.theta_min();
  const Eigen::VectorXd s_hi = obs ? env.observation_high() : p.law.problem.theta_max();
  const int m = static_cast<int>(p.box.low.size());
  Eigen::VectorXd b_lo = p.box.low, b_hi = p.box.high;
  if (p.residual_base == ResidualBase::Affine) {
    b_lo.setConstant(std::numeric_limits<double>::infinity());
    b_hi.setConstant(-std::numeric_limits<double>::infinity());
    for (const RetunedRegion& r : report.regions) {
      b_lo = b_lo.cwiseMin(r.u_low);
      b_hi = b_hi.cwiseMax(r.u_high);
    }
  }
  Eigen::VectorXd lo(s_lo.size() + m), hi(s_hi.size() + m);
  lo << s_lo, b_lo;
  hi << s_hi, b_hi;
  if (!lo.allFinite() || !hi.allFinite()) return std::nullopt;
  return interval_bound(*p.residual, lo, hi);
}

ExplicitFilterLaws solve_run_filter(const FinishedRun& run, const MpqpSettings& settings) {
  const SafetyFilter* filter = run.agent->safety_filter();
  if (!filter)
    throw InputError(run.dir + "/config.yaml: the run applies no safety filter");
  return solve_explicit_filter(*filter, settings);
}

std::string deploy_header(const DeployedPolicy& p, const std::string& prefix,
                          const std::string& origin) {
  const bool mlp = p.actor.has_value();
  CExportSettings settings;
  settings.prefix = prefix + "_law";
  settings.locator =
      mlp || default_locator(p.law) == Locator::Bst ? Locator::Bst : Locator::Sequential;
  const std::string law_c = mlp ? "" : export_c(p.law, settings);  // checks the prefix
  if (!is_c_identifier(prefix + "_law"))
    throw InputError("export: prefix '" + prefix + "' is not a C identifier");
  const std::string P = prefix, L = settings.prefix, U = c_upper(prefix);
  const int n = p.x_dim, m = static_cast<int>(p.box.low.size());
  const bool h = p.residual.has_value();
  const bool obs_used = mlp || (h && p.critic_input == CriticInput::Observation);
  const bool h_obs = h && p.critic_input == CriticInput::Observation;
  std::ostringstream c;
  c << "/* " << P << ": the evaluation policy of the " << p.algo << " run " << origin
    << ", written by `plcbc deploy` (do not edit).\n"
    << " *\n"
    << " *   int " << P << "_control(const double *obs, double *u);\n"
    << " *     obs: the env's observation (" << U << "_OBS_DIM values), mapped to the MPC state x\n"
    << " *     by " << P << "_mpc_state; u: " << U << "_U_DIM inputs. Returns "
    << (mlp ? "0" : "the region (>= 0)") << ", or\n"
    << " *     -1 with u untouched when a component of obs is NaN or infinite.\n"
    << " *   int " << P << "_control_state(const double *obs, const double *x, double *u);\n"
    << " *     the same from the MPC state x the trainer reads from the simulator\n"
    << " *     (Env::mpc_parameter); -1 for a NaN or infinite component of x"
    << (obs_used ? " or obs" : "") << ".\n"
    << " *\n";
  if (mlp)
    c << " * What it applies, as the trainer's evaluation (MlpActor::act):\n"
      << " *   u = mid + half * tanh(" << P << "_actor(obs)), the actor a ReLU MLP in float on\n"
      << " *   the observation (tanh in double keeps u in [" << U << "_u_low, " << U
      << "_u_high]).\n";
  else
    c << " * What it applies, as the trainer's evaluation (RegionActor::act):\n"
      << " *   r = the law's safe region of x (" << L << "_safe_region: tie rule in the domain,\n"
      << " *       clip to the parameter box and least violation outside it),\n"
      << " *   lin = F_r x + g_r (the fine-tuned laws, " << p.law.regions.size() << " regions),\n";
  if (h)
    c << " *   base = " << (p.residual_base == ResidualBase::Applied ? "clip(lin)" : "lin")
      << ", u = clip(base + h(" << (h_obs ? "obs" : "x") << ", base)), h a ReLU MLP in float.\n";
  else if (!mlp)
    c << " *   u = clip(lin), the clip to [" << U << "_u_low, " << U << "_u_high].\n";
  if (p.filter_laws && !p.filter_qp)
    throw std::logic_error("deploy: the explicit filter needs the run's filter (filter_qp)");
  const bool filter = p.safety_filter && p.filter_qp;
  c << " * Safety filter: ";
  if (filter && p.filter_laws)
    c << "u = " << P << "_filter(x, u), the run's MPC safety filter in explicit form (two\n"
      << " *   laws of the mpQP engine over (x, u): " << p.filter_laws->accept.regions.size()
      << " regions of the acceptance test, " << p.filter_laws->projection.regions.size()
      << " of the projection; beyond their box its dense QP), after the clip, as the trainer\n"
      << " *   evaluates.\n";
  else if (filter)
    c << "u = " << P << "_filter(x, u), the run's MPC safety filter as its dense QPs (the\n"
      << " *   online filter's algorithm on fixed-size arrays), after the clip, as the trainer\n"
      << " *   evaluates.\n";
  else if (p.safety_filter)
    c << "NOT INCLUDED. The run's evaluation passes u through the MPC safety filter (an\n"
         " *   online QP on the MPC's condensed constraints); this header gives the action "
         "before it.\n";
  else
    c << "none (the run did not use one).\n";
  c
    << " * Pure C99, no allocation"
    << libm_note(p.env_name == "pendulum", mlp, filter) << ". */\n"
    << "#ifndef " << U << "_CONTROL_H\n#define " << U << "_CONTROL_H\n";
  if (p.env_name == "pendulum" || mlp || filter) c << "#include <math.h>\n";
  c << law_c << "\n";
  c
    << "#define " << U << "_OBS_DIM " << p.obs_dim << "\n"
    << "#define " << U << "_X_DIM " << n << "\n"
    << "#define " << U << "_U_DIM " << m << "\n"
    << "#define " << U << "_HAS_RESIDUAL " << (h ? 1 : 0) << "\n"
    << "#define " << U << "_HAS_FILTER " << (filter ? 1 : 0)
    << (filter ? " /* the safety filter, " + P + "_filter */\n"
               : " /* the header holds no safety filter */\n")
    << "#define " << U << "_RUN_FILTER " << (p.safety_filter ? 1 : 0)
    << " /* the run's evaluation applied one */\n"
    << "static const double " << P << "_u_low[] = {" << c_table(p.box.low) << "};\n"
    << "static const double " << P << "_u_high[] = {" << c_table(p.box.high) << "};\n\n"
    << "static inline void " << P << "_mpc_state(const double *obs, double *x) {\n"
    << state_map(p.env_name) << "}\n\n"
    << "static inline double " << P << "_clip(int i, double v) {\n"
    << "  if (v > " << P << "_u_high[i]) v = " << P << "_u_high[i];\n"
    << "  if (v < " << P << "_u_low[i]) v = " << P << "_u_low[i];\n"
    << "  return v;\n}\n\n";
  if (h)
    c << "/* h: inputs (" << (h_obs ? "obs" : "x") << ", base) as float. */\n"
      << mlp_c(*p.residual, P + "_h", U + "_H");
  if (mlp)
    c << "static const double " << P << "_mid[] = {" << c_table(p.mid) << "};\n"
      << "static const double " << P << "_half[] = {" << c_table(p.half) << "};\n"
      << "/* the actor: input the observation as float, output z (u = mid + half tanh z) */\n"
      << mlp_c(*p.actor, P + "_actor", U + "_ACTOR");
  if (filter)
    c << (p.filter_laws ? explicit_filter_c(*p.filter_laws, *p.filter_qp, P)
                        : dense_filter_c(*p.filter_qp, P, P + "_filter"));
  if (mlp)
    c << "static inline int " << P
      << "_control_state(const double *obs, const double *x, double *u) {\n"
      << "  float in[" << U << "_OBS_DIM], z[" << U << "_U_DIM];\n"
      << "  int i, j;\n"
      << "  for (j = 0; j < " << U << "_X_DIM; ++j)\n"
      << "    if (!(x[j] - x[j] == 0.0)) return -1; /* NaN or infinite */\n"
      << "  for (j = 0; j < " << U << "_OBS_DIM; ++j) {\n"
      << "    if (!(obs[j] - obs[j] == 0.0)) return -1;\n"
      << "    in[j] = (float)obs[j];\n"
      << "  }\n"
      << "  " << P << "_actor(in, z);\n"
      << "  for (i = 0; i < " << U << "_U_DIM; ++i) u[i] = " << P << "_mid[i] + " << P
      << "_half[i] * tanh((double)z[i]);\n"
      << (filter ? "  " + P + "_filter(x, u);\n" : "  (void)x;\n") << "  return 0;\n}\n\n";
  else
    c << region_control_state(p, P, L, U, filter);
  c << "static inline int " << P << "_control(const double *obs, double *u) {\n"
    << "  double x[" << U << "_X_DIM];\n"
    << "  int j;\n"
    << "  for (j = 0; j < " << U << "_OBS_DIM; ++j)\n"
    << "    if (!(obs[j] - obs[j] == 0.0)) return -1; /* NaN or infinite */\n"
    << "  " << P << "_mpc_state(obs, x);\n"
    << "  return " << P << "_control_state(obs, x, u);\n"
    << "}\n\n"
    << "#endif /* " << U << "_CONTROL_H */\n";
  return c.str();
}

}  // namespace plcbc::rl
