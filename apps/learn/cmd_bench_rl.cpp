// plcbc bench rl: steps and gradient updates per CPU-second of the off-policy learners.
// `bench` is a shared parent subcommand; other benchmarks add themselves beside `rl`.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/cli_limits.h"
#include "apps/command.h"
#include "rl/bench_rl.h"

namespace {

static plcbc::cli::Registrar reg([](CLI::App& root) {
  CLI::App* bench = nullptr;
  try {
    bench = root.get_subcommand("bench");
  } catch (const CLI::OptionNotFound&) {
    bench = root.add_subcommand("bench", plcbc::cli::learn_description("bench"));
    bench->require_subcommand(1);
  }
  auto* s = bench->add_subcommand("rl", "TD3 / DDPG / PLCBC-DDPG steps and updates per CPU-second");
  auto json = std::make_shared<bool>(false);
  auto opts = std::make_shared<plcbc::rl::BenchOptions>();
  s->add_flag("--json", *json, "print JSON instead of a table");
  s->add_option("--episodes", opts->episodes, "timed 200-step episodes per case (default 5)")
      ->check(CLI::Range(1, 100000));
  s->add_option("--matched-seeds", opts->matched_seeds,
                "seeds of the matched TD3 case, a 20,000-step run each (default 3; 0 skips it)")
      ->check(CLI::Range(0, 100));
  s->add_option("--pendulum-law", opts->pendulum_law, "law JSON (default: solve)");
  s->add_option("--quadcopter-law", opts->quadcopter_law, "law JSON (default: solve)");
  s->add_option("--law-time-limit", opts->law_time_limit,
                "seconds to solve a law not given (then a partial law is used; default 60)")
      ->check(plcbc::cli::positive_at_most(plcbc::cli::kMaxTimeLimitSeconds));
  s->callback([json, opts] {
    const auto cases = plcbc::rl::bench_rl(*opts);
    if (*json) {
      nlohmann::json j;
      j["threads"] = 1;
      for (const auto& c : cases)
        j["cases"].push_back({{"name", c.name},
                              {"regions", c.regions},
                              {"steps", c.steps},
                              {"updates", c.updates},
                              {"seconds", c.seconds},
                              {"cpu_seconds", c.cpu_seconds},
                              {"steps_per_cpu_second", c.steps_per_cpu_second},
                              {"updates_per_cpu_second", c.updates_per_cpu_second},
                              {"update_only_per_cpu_second", c.update_only_per_cpu_second},
                              {"final_return", c.final_return},
                              {"law_seconds", c.law_seconds},
                              {"law_status", c.law_status},
                              {"error", c.error}});
      std::cout << j.dump(2) << "\n";
    } else {
      std::printf("%-30s %7s %7s %7s %8s %11s %13s %11s %9s\n", "case", "regions", "steps",
                  "updates", "CPU-s", "steps/CPU-s", "updates/CPU-s", "update only", "return");
      for (const auto& c : cases)
        if (!c.error.empty())
          std::printf("%-30s unavailable: %s\n", c.name.c_str(), c.error.c_str());
        else
          std::printf("%-30s %7lld %7lld %7lld %8.3f %11.1f %13.1f %11.1f %9.1f\n", c.name.c_str(),
                      static_cast<long long>(c.regions), static_cast<long long>(c.steps),
                      static_cast<long long>(c.updates), c.cpu_seconds, c.steps_per_cpu_second,
                      c.updates_per_cpu_second, c.update_only_per_cpu_second, c.final_return);
    }
    plcbc::cli::set_exit_status(0);
  });
});

}  // namespace
