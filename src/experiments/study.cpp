#include "experiments/study.h"

#include <cstdio>

#include "common/errors.h"

namespace plcbc::exp {
namespace {

std::string eps_tag(double eps) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", eps);
  return buf;
}

/// A series of a study: an algorithm in its default form, or a named variant of it.
struct Series {
  std::string algo, variant;
  Series(const char* a) : algo(a) {}  // NOLINT: a plain algorithm name
  Series(const char* a, const char* v) : algo(a), variant(v) {}
};

StudySpec study(const std::string& name, const std::string& env, int episodes,
                const std::vector<Series>& series, const std::vector<double>& mass_errors,
                int seeds) {
  StudySpec s;
  s.name = name;
  s.by_mass_error = mass_errors.size() > 1;
  for (double eps : mass_errors) {
    for (const Series& x : series) {
      for (int seed = 0; seed < seeds; ++seed) {
        s.runs.push_back(RunSpec{env, x.algo, eps, seed, episodes, "", x.variant});
      }
    }
  }
  return s;
}

}  // namespace

std::string RunSpec::dir_name() const {
  return env + "__" + (variant.empty() ? algo : variant) + (env == "quadcopter" ? "__eps" + eps_tag(mass_error) : "") + "__s" +
         std::to_string(seed);
}

std::string RunSpec::series(bool by_mass_error) const {
  const std::string name = variant.empty() ? algo : variant;
  return by_mass_error || mass_error != 0.0 ? name + "@" + eps_tag(mass_error) : name;
}

std::vector<StudySpec> make_studies(const std::string& name, int seeds, int episodes) {
  if (seeds < 1) throw InputError("--seeds must be at least 1");
  // Every study: the baselines in their default forms, PLCBC as recommended (its per-env config),
  // and the variants that show what each part of the recommended form contributes.
  const std::vector<Series> all = {"ddpg", "td3", "mpc", "sp-ddpg", "plcbc", "dppo"};
  auto m = [&](int paper) { return episodes > 0 ? episodes : paper; };
  std::vector<StudySpec> out;
  auto want = [&](const std::string& n) { return name == n || name == "all"; };
  if (want("pendulum")) {
    out.push_back(study("pendulum", "pendulum", m(200), all, {0.0}, seeds));
    out.back().figure = "fig3a_pendulum.png";
    out.back().title = "Fig. 3a: pendulum";
  }
  if (want("quadcopter")) {
    out.push_back(study("quadcopter", "quadcopter", m(300), all, {0.0}, seeds));
    out.back().figure = "fig3b_quadcopter.png";
    out.back().title = "Fig. 3b: quadcopter tracking";
  }
  if (want("quadcopter-mass-error")) {
    out.push_back(study("quadcopter-mass-error", "quadcopter", m(300), {"mpc", "plcbc"},
                        {0.0, 0.1, 0.4}, seeds));
    out.back().figure = "fig4_mass_error.png";
    out.back().title = "Fig. 4: quadcopter with mass error";
  }
  if (want("traffic")) {
    out.push_back(
        study("traffic", "traffic", m(300), {"ddpg", "td3", "mpc", "plcbc", "dppo"}, {0.0}, seeds));
    out.back().figure = "fig5b_traffic.png";
    out.back().title = "Fig. 5b: 5-junction traffic network";
  }
  if (name == "traffic-sumo") {
    // The same study on SUMO (env traffic-sumo, docs/envs.md): the MPC's store-and-forward
    // model is not the plant. Not in "all": it needs a build with libsumo.
    out.push_back(study("traffic-sumo", "traffic-sumo", m(300),
                        {"ddpg", "td3", "mpc", "plcbc", "dppo"}, {0.0}, seeds));
    out.back().figure = "fig5b_traffic_sumo.png";
    out.back().title = "Fig. 5b on SUMO: 5-junction traffic network (mesoscopic SUMO)";
  }
  if (want("pendulum-ablation")) {
    // What each part contributes: PLCBC as recommended against its variants (each differs from
    // configs/rl/pendulum/plcbc.yaml in one setting), and the baselines with the safety filter
    // and with PLCBC's price on violations.
    out.push_back(study("pendulum-ablation", "pendulum", m(200),
                        {"plcbc", {"plcbc", "plcbc-no-residual"},
                         {"plcbc", "plcbc-no-violation-cost"}, {"plcbc", "plcbc-affine-residual"},
                         {"plcbc", "plcbc-no-filter"}, {"plcbc", "plcbc-observation-critic"},
                         {"plcbc", "plcbc-plain-clip"}, "ddpg", {"ddpg", "ddpg-filter"},
                         {"ddpg", "ddpg-violation-cost"}, "td3", {"td3", "td3-filter"}},
                        {0.0}, seeds));
    out.back().figure = "ablation_pendulum.png";
    out.back().title = "Pendulum ablation: the parts of PLCBC and the safety filter";
  }
  if (want("quadcopter-ablation")) {
    // The safety filter on the quadcopter, whose MPC model is the plant: PLCBC as recommended
    // (filter keeping the law's box) against the filter without the box and no filter; PLCBC
    // without h and with the tight KL weight (kl_lambda 10); the baselines with and without
    // the filter.
    out.push_back(study("quadcopter-ablation", "quadcopter", m(300),
                        {"plcbc", {"plcbc", "plcbc-no-box"}, {"plcbc", "plcbc-no-filter"},
                         {"plcbc", "plcbc-no-residual"}, {"plcbc", "plcbc-tight-kl"}, "ddpg",
                         {"ddpg", "ddpg-filter"}, "td3", {"td3", "td3-filter"}},
                        {0.0}, seeds));
    out.back().figure = "ablation_quadcopter.png";
    out.back().title = "Quadcopter ablation: the safety filter";
  }
  if (out.empty()) {
    throw InputError("unknown experiment '" + name +
                     "' (pendulum, pendulum-ablation, quadcopter, quadcopter-ablation, "
                     "quadcopter-mass-error, traffic, traffic-sumo, "
                     "all)");
  }
  return out;
}

}  // namespace plcbc::exp
