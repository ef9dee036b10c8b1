#include "rl/deploy.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "common/errors.h"
#include "pwa/export_c.h"
#include "pwa/locate.h"
#include "rl/region_actor.h"

namespace plcbc::rl {

namespace {

// %.17e / %.9e: C compilers round decimal literals correctly, so the tables hold the exact bits
// (17 significant digits identify a double, 9 a float); the exponent form is a valid literal
// for every value, -0 included.
std::string number(double v) {
  if (!std::isfinite(v)) throw InputError("deploy: the trained policy holds a non-finite number");
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17e", v);
  return buf;
}
std::string number(float v) {
  if (!std::isfinite(v)) throw InputError("deploy: the residual network holds a non-finite number");
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9ef", static_cast<double>(v));
  return buf;
}

template <class V>
std::string table(const V& v) {
  std::string out;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (i) out += (i % 6 == 0) ? ",\n    " : ", ";
    out += number(v[i]);
  }
  return out;
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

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

}  // namespace

DeployedPolicy deployed_policy(const FinishedRun& run) {
  const std::string run_file = run.dir + "/run.yaml";
  const Algo algo = run.options.algo;
  if (algo == Algo::Ddpg || algo == Algo::Td3)
    throw InputError(run_file + ": field 'algo' is " + std::string(to_string(algo)) +
                     ": deploy exports PLCBC runs; the MLP actor of ddpg and td3 is not exported");
  if (algo != Algo::Plcbc)
    throw InputError(run_file + ": field 'algo' is " + std::string(to_string(algo)) +
                     ": deploy takes a plcbc run (ddpg and td3 are not exported)");
  const std::string env = run.env->name();
  if (state_map(env).empty())
    throw InputError(run_file + ": field 'env' is " + env +
                     ": the header maps only the pendulum's and the quadcopter's observation to "
                     "the MPC state");
  OffPolicy* off = run.agent->off_policy();
  const auto* actor = off ? dynamic_cast<const RegionActor*>(off->actor.get()) : nullptr;
  if (!actor || !run.law) throw std::logic_error("deploy: a plcbc run without its region actor");
  DeployedPolicy p;
  p.env_name = env;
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
  p.obs_dim = static_cast<int>(run.env->observation_low().size());
  p.safety_filter = run.config.safety_filter;
  return p;
}

std::string deploy_header(const DeployedPolicy& p, const std::string& prefix,
                          const std::string& origin) {
  CExportSettings settings;
  settings.prefix = prefix + "_law";
  settings.locator =
      default_locator(p.law) == Locator::Bst ? Locator::Bst : Locator::Sequential;
  const std::string law_c = export_c(p.law, settings);  // checks the prefix
  const std::string P = prefix, L = settings.prefix, U = upper(prefix);
  const int n = p.law.nx(), m = p.law.nu();
  const bool h = p.residual.has_value();
  const bool h_obs = h && p.critic_input == CriticInput::Observation;
  std::ostringstream c;
  c << "/* " << P << ": the evaluation policy of the PLCBC run " << origin
    << ", written by `plcbc deploy` (do not edit).\n"
    << " *\n"
    << " *   int " << P << "_control(const double *obs, double *u);\n"
    << " *     obs: the env's observation (" << U << "_OBS_DIM values), mapped to the MPC state x\n"
    << " *     by " << P << "_mpc_state; u: " << U << "_U_DIM inputs. Returns the region (>= 0), or\n"
    << " *     -1 with u untouched when a component of obs is NaN or infinite.\n"
    << " *   int " << P << "_control_state(const double *obs, const double *x, double *u);\n"
    << " *     the same from the MPC state x the trainer reads from the simulator\n"
    << " *     (Env::mpc_parameter); -1 for a NaN or infinite component of x"
    << (h_obs ? " or obs" : "") << ".\n"
    << " *\n"
    << " * What it applies, as the trainer's evaluation (RegionActor::act):\n"
    << " *   r = the law's safe region of x (" << L << "_safe_region: tie rule in the domain,\n"
    << " *       clip to the parameter box and least violation outside it),\n"
    << " *   lin = F_r x + g_r (the fine-tuned laws, " << p.law.regions.size() << " regions),\n";
  if (h)
    c << " *   base = " << (p.residual_base == ResidualBase::Applied ? "clip(lin)" : "lin")
      << ", u = clip(base + h(" << (h_obs ? "obs" : "x") << ", base)), h a ReLU MLP in float.\n";
  else
    c << " *   u = clip(lin), the clip to [" << U << "_u_low, " << U << "_u_high].\n";
  c << " * Safety filter: "
    << (p.safety_filter
            ? "NOT INCLUDED. The run's evaluation passes u through the MPC safety filter (an\n"
              " *   online QP on the MPC's condensed constraints); this header gives the action "
              "before it.\n"
            : "none (the run did not use one).\n")
    << " * Pure C99, no allocation" << (p.env_name == "pendulum" ? "; libm: atan2" : "")
    << ". */\n"
    << "#ifndef " << U << "_CONTROL_H\n#define " << U << "_CONTROL_H\n";
  if (p.env_name == "pendulum") c << "#include <math.h>\n";
  c << law_c << "\n"
    << "#define " << U << "_OBS_DIM " << p.obs_dim << "\n"
    << "#define " << U << "_X_DIM " << n << "\n"
    << "#define " << U << "_U_DIM " << m << "\n"
    << "#define " << U << "_HAS_RESIDUAL " << (h ? 1 : 0) << "\n"
    << "#define " << U << "_HAS_FILTER 0 /* the header holds no safety filter */\n"
    << "#define " << U << "_RUN_FILTER " << (p.safety_filter ? 1 : 0)
    << " /* the run's evaluation applied one */\n"
    << "static const double " << P << "_u_low[] = {" << table(p.box.low) << "};\n"
    << "static const double " << P << "_u_high[] = {" << table(p.box.high) << "};\n\n"
    << "static inline void " << P << "_mpc_state(const double *obs, double *x) {\n"
    << state_map(p.env_name) << "}\n\n"
    << "static inline double " << P << "_clip(int i, double v) {\n"
    << "  if (v > " << P << "_u_high[i]) v = " << P << "_u_high[i];\n"
    << "  if (v < " << P << "_u_low[i]) v = " << P << "_u_low[i];\n"
    << "  return v;\n}\n\n";
  if (h) {
    const auto& net = *p.residual;
    int width = 0;
    std::string sizes;
    for (std::size_t i = 0; i < net.sizes.size(); ++i) {
      width = std::max(width, net.sizes[i]);
      sizes += (i ? ", " : "") + std::to_string(net.sizes[i]);
    }
    c << "/* h: layer l has weight (out x in, column-major) then bias; ReLU after every layer but\n"
      << " * the last. Inputs: (" << (h_obs ? "obs" : "x") << ", base) as float. */\n"
      << "#define " << U << "_H_LAYERS " << net.layers() << "\n"
      << "#define " << U << "_H_WIDTH " << width << "\n"
      << "/* layer sizes: " << sizes << " */\n"
      << "static const float " << P << "_h_params[] = {" << table(net.params) << "};\n\n"
      << "static inline void " << P << "_h(const float *in, float *out) {\n"
      << "  float a[" << U << "_H_WIDTH], b[" << U << "_H_WIDTH];\n"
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
        << "    const float *w = " << P << "_h_params + " << net.offset(l) << ", *bias = w + "
        << n_out * n_in << ";\n"
        << "    for (i = 0; i < " << no << "; ++i) b[i] = 0.0f;\n"
        << "    for (j = 0; j < " << n_in << "; ++j) {\n"
        << "      const float aj = a[j], *col = w + j * " << no << ";\n"
        << "      for (i = 0; i < " << no << "; ++i) b[i] += col[i] * aj;\n"
        << "    }\n"
        << "    for (i = 0; i < " << no << "; ++i) {\n"
        << "      const float s = b[i] + bias[i];\n"
        << (l + 1 < net.layers() ? "      a[i] = s < 0.0f ? 0.0f : s;\n"
                                 : "      a[i] = s;\n")
        << "    }\n  }\n";
    }
    c << "  for (i = 0; i < " << net.out() << "; ++i) out[i] = a[i];\n"
      << "}\n\n";
  }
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
  c << "  return r;\n}\n\n"
    << "static inline int " << P << "_control(const double *obs, double *u) {\n"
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
