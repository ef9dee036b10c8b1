#include "experiments/study_laws.h"

#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>

#include "common/errors.h"
#include "envs/make_env.h"
#include "pwa/law_io.h"
#include "rl/rl_config.h"

namespace plcbc::exp {
namespace fs = std::filesystem;

void prepare_laws(std::vector<RunSpec>& runs, const std::string& out_dir, int threads) {
  std::map<std::string, std::string> path_of;  // env -> law file
  for (RunSpec& r : runs) {
    if (!rl::needs_law(rl::parse_algo(r.algo))) continue;
    auto it = path_of.find(r.env);
    if (it == path_of.end()) {
      const fs::path path = fs::path(out_dir) / "laws" / (r.env + ".bin");  // binary: loads ~10x faster (pwa/law_binary.h)
      if (!fs::exists(path)) {
        fs::create_directories(path.parent_path());
        const auto env = make_env(r.env);
        std::cerr << "solving the explicit MPC of " << r.env << " once for all its runs ("
                  << threads << " threads)..." << std::endl;
        MpqpSettings settings;
        settings.threads = threads;
        settings.time_limit_s = 3600;
        const PwaLaw law = solve_complete_law(env->mpc_problem(), r.env, settings);
        std::cerr << "  " << law.regions.size() << " regions in " << law.info.solve_time_s
                  << " s -> " << path.string() << std::endl;
        save_law(law, path.string());
      }
      it = path_of.emplace(r.env, path.string()).first;
    }
    r.law_path = it->second;
  }
}

}  // namespace plcbc::exp
