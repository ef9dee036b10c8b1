#include "experiments/study.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "experiments/report.h"
#include "experiments/run_queue.h"
#include "experiments/study_laws.h"
#include "rl/rl_config.h"

namespace plcbc::exp {
namespace {

TEST(Study, TrafficOnSumoByNameOnly) {
  const auto s = make_studies("traffic-sumo", 2);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].runs.size(), 5u * 2);  // ddpg, td3, mpc, plcbc, dppo x 2 seeds
  EXPECT_EQ(s[0].runs[0].env, "traffic-sumo");
  EXPECT_EQ(s[0].runs[0].episodes, 300);
  EXPECT_EQ(s[0].runs[2 * 2].dir_name(), "traffic-sumo__mpc__s0");
  for (const auto& study : make_studies("all", 1)) EXPECT_NE(study.name, "traffic-sumo");
}

TEST(Study, PaperSettings) {
  const auto s = make_studies("all", 2);
  ASSERT_EQ(s.size(), 6u);
  EXPECT_EQ(s[0].runs.size(), 6u * 2);  // 6 learners x 2 seeds
  EXPECT_EQ(s[0].runs[0].episodes, 200);
  EXPECT_EQ(s[1].runs[0].episodes, 300);
  EXPECT_EQ(s[2].runs.size(), 2u * 3 * 2);  // mpc, plcbc x 3 mass errors x 2 seeds
  EXPECT_EQ(s[3].runs.size(), 5u * 2);
  // The ablation: PLCBC and six variants; DDPG with and without the filter and the price on
  // violations; TD3 with and without the filter.
  EXPECT_EQ(s[4].runs.size(), 12u * 2);
  EXPECT_EQ(s[4].runs[2].series(false), "plcbc-no-residual");
  EXPECT_EQ(s[4].runs[2].algo, "plcbc");
  EXPECT_EQ(s[4].runs[4].series(false), "plcbc-no-violation-cost");
  EXPECT_EQ(s[4].runs[12].series(false), "plcbc-plain-clip");
  EXPECT_EQ(s[4].runs[18].series(false), "ddpg-violation-cost");
  EXPECT_EQ(s[4].runs[18].algo, "ddpg");
  // The quadcopter ablation: PLCBC, two filter variants, no residual and the tight KL weight;
  // DDPG and TD3 with and without the filter.
  EXPECT_EQ(s[5].runs.size(), 9u * 2);
  EXPECT_EQ(s[5].runs[8].series(false), "plcbc-tight-kl");
  EXPECT_EQ(s[5].runs[0].episodes, 300);
  // The eps = 0 quadcopter runs of Fig. 4 are those of Fig. 3b.
  std::set<std::string> fig3b;
  for (const auto& r : s[1].runs) fig3b.insert(r.dir_name());
  int shared = 0;
  for (const auto& r : s[2].runs) shared += static_cast<int>(fig3b.count(r.dir_name()));
  EXPECT_EQ(shared, 2 * 2);
  EXPECT_EQ(make_studies("pendulum", 1, 7)[0].runs[0].episodes, 7);
  EXPECT_THROW(make_studies("cartpole", 1), InputError);
  EXPECT_THROW(make_studies("pendulum", 0), InputError);
}

// Every run names an algorithm of `plcbc train --algo` and, for a variant, a file of
// configs/rl/<env>/variants/ (`train --variant`).
TEST(Study, RunsNameAlgorithmsAndVariantsThatExist) {
  for (const auto& st : make_studies("all", 1))
    for (const auto& r : st.runs) {
      EXPECT_NO_THROW(rl::parse_algo(r.algo)) << r.algo;
      if (r.variant.empty()) continue;
      const auto file = std::filesystem::path(PLCBC_SOURCE_DIR) / "configs" / "rl" / r.env /
                        "variants" / (r.variant + ".yaml");
      EXPECT_TRUE(std::filesystem::exists(file)) << file;
    }
}

TEST(Study, ClaimsSayPlainlyWhenABaselineWins) {
  StudySpec spec = make_studies("pendulum", 1)[0];
  auto stats = [](std::string name, double first, double final_, int reach, double viol) {
    SeriesStats s;
    s.series = std::move(name);
    s.seeds = 2;
    s.first_return = {first, 1.0, 2};
    s.first_eval = {first, 1.0, 2};
    s.last_eval = {final_, 1.0, 2};
    s.final_return = {final_, 1.0, 2};
    s.episodes_to_threshold = {reach > 0 ? 10.0 : std::nan(""), 0.0, reach};
    s.seeds_reaching = reach;
    s.violations = {viol, 0.0, 2};
    return s;
  };
  // DDPG ends far above PLCBC, which never improves.
  const std::vector<SeriesStats> st = {stats("plcbc", -200, -200, 2, 0),
                                       stats("mpc", -200, -200, 2, 0),
                                       stats("ddpg", -1000, -100, 2, 5)};
  const auto claims = judge_claims(spec, st);
  bool improves_checked = false;
  for (const auto& c : claims) {
    if (c.claim.rfind("PLCBC improves along the iterations", 0) == 0) {
      EXPECT_EQ(c.verdict, "not supported");
      improves_checked = true;
    }
    if (c.claim.find("without any training") != std::string::npos) {
      EXPECT_EQ(c.verdict, "supported");
    }
  }
  EXPECT_TRUE(improves_checked);
}

TEST(Study, ManyMoreEpisodesNeedsSeparatedIntervals) {
  StudySpec spec = make_studies("pendulum", 1)[0];
  auto verdict = [&](MeanCi plcbc_eps, MeanCi ddpg_eps, int ddpg_reach) {
    SeriesStats p, d;
    p.series = "plcbc";
    d.series = "ddpg";
    p.seeds = d.seeds = p.seeds_reaching = 5;
    d.seeds_reaching = ddpg_reach;
    p.episodes_to_threshold = plcbc_eps;
    d.episodes_to_threshold = ddpg_eps;
    for (const auto& c : judge_claims(spec, {p, d}))
      if (c.claim.rfind("DDPG needs many more episodes", 0) == 0) return c.verdict;
    return std::string("missing");
  };
  EXPECT_EQ(verdict({37.0, 17.5, 5}, {40.2, 8.4, 5}, 5), "not supported");  // overlapping
  EXPECT_EQ(verdict({12.0, 2.0, 5}, {40.2, 8.4, 5}, 5), "supported");
  EXPECT_EQ(verdict({37.0, 17.5, 5}, {40.2, 8.4, 3}, 3), "supported");  // DDPG fails 2 seeds
}

TEST(Study, TrafficSaferMeansFewerJamViolationsThanTheMpc) {
  for (const char* name : {"traffic", "traffic-sumo"}) {
    StudySpec spec = make_studies(name, 1)[0];
    auto verdict = [&](MeanCi plcbc, MeanCi mpc) {
      SeriesStats p, m;
      p.series = "plcbc";
      m.series = "mpc";
      p.last_eval_violations = plcbc;
      m.last_eval_violations = mpc;
      for (const auto& c : judge_claims(spec, {p, m}))
        if (c.claim.rfind("PLCBC is safer than the MPC", 0) == 0) return c.verdict;
      return std::string("missing");
    };
    EXPECT_EQ(verdict({20.0, 3.0, 5}, {42.0, 5.0, 5}), "supported") << name;
    EXPECT_EQ(verdict({40.0, 3.0, 5}, {42.0, 5.0, 5}), "not supported") << name;  // overlapping
  }
}

// A separation claim that fails says why in figures: the 5-seed pendulum report's episode-20
// evaluations (PLCBC -138.9 +- 45.4, DDPG -583.1 +- 603.0: DDPG's seeds split) are 444.2 apart,
// less than 45.4 + 603.0; a baseline above PLCBC is named as such.
TEST(Study, AFailedSeparationGivesTheMeasuredReason) {
  StudySpec spec = make_studies("pendulum", 1)[0];
  SeriesStats p, d, t;
  p.series = "plcbc";
  d.series = "ddpg";
  t.series = "td3";
  p.eval_at[20] = {-138.9, 45.4, 5};
  d.eval_at[20] = {-583.1, 603.0, 5};
  t.eval_at[20] = {-100.0, 5.0, 5};
  std::string evidence;
  for (const auto& c : judge_claims(spec, {p, d, t}))
    if (c.claim.find("after 20 episodes") != std::string::npos) {
      EXPECT_EQ(c.verdict, "not supported");
      evidence = c.evidence;
    }
  EXPECT_NE(evidence.find("PLCBC is above ddpg by 444.2, less than the half-widths 45.4 + 603.0"),
            std::string::npos)
      << evidence;
  EXPECT_NE(evidence.find("PLCBC is not above td3 (38.9 below it)"), std::string::npos) << evidence;
  p.eval_at[20] = {-100.0, 1.0, 5};
  d.eval_at[20] = {-500.0, 10.0, 5};
  t.eval_at[20] = {-400.0, 10.0, 5};
  for (const auto& c : judge_claims(spec, {p, d, t}))
    if (c.claim.find("after 20 episodes") != std::string::npos) {
      EXPECT_EQ(c.verdict, "supported");
      EXPECT_EQ(c.evidence.find("Not separated"), std::string::npos) << c.evidence;
    }
}

// The queue runs a stand-in for `plcbc train`, marks success with DONE, skips DONE runs on a
// second call, and reports a failing run without marking it.
TEST(RunQueue, RunsSkipsAndReportsFailures) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "plcbc_queue_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path fake = dir / "fake_plcbc.sh";
  {
    std::ofstream f(fake);
    f << "#!/bin/sh\n"
         "# args: train --env E --algo A --episodes M --seed S --out DIR\n"
         "out=${11}\n"
         "[ \"$5\" = fail ] && exit 1\n"
         "echo $* >> \"$out/calls\"\n"
         "printf 'episode,return\\n1,-1\\n' > \"$out/progress.csv\"\n";
  }
  fs::permissions(fake, fs::perms::owner_all);
  std::vector<RunSpec> runs = {
      {"pendulum", "ddpg", 0, 0, 3}, {"pendulum", "ddpg", 0, 1, 3}, {"pendulum", "fail", 0, 0, 3}};
  const QueueResult a = run_all(runs, (dir / "runs").string(), fake.string(), 2);
  EXPECT_EQ(a.finished, 2);
  ASSERT_EQ(a.failed.size(), 1u);
  EXPECT_EQ(a.failed[0], "pendulum__fail__s0");
  EXPECT_TRUE(fs::exists(dir / "runs" / "pendulum__ddpg__s1" / "DONE"));
  EXPECT_FALSE(fs::exists(dir / "runs" / "pendulum__fail__s0" / "DONE"));
  const QueueResult b = run_all(runs, (dir / "runs").string(), fake.string(), 2);
  EXPECT_EQ(b.skipped, 2);
  EXPECT_EQ(b.finished, 0);
  EXPECT_EQ(b.failed.size(), 1u);
}

/// An empty directory under the system temp dir.
std::filesystem::path fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  return dir;
}

TEST(StudyLaws, EachEnvSolvedOnceAndPassedToTheRunsThatNeedIt) {
  namespace fs = std::filesystem;
  const fs::path dir = fresh_dir("plcbc_study_laws_test");
  std::vector<RunSpec> runs = {{"pendulum", "plcbc", 0, 0, 3, ""},
                               {"pendulum", "mpc", 0, 1, 3, ""},
                               {"pendulum", "ddpg", 0, 0, 3, ""}};
  prepare_laws(runs, dir.string(), 1);
  const fs::path law = dir / "laws" / "pendulum.bin";
  ASSERT_TRUE(fs::exists(law));
  EXPECT_EQ(runs[0].law_path, law.string());
  EXPECT_EQ(runs[1].law_path, law.string());
  EXPECT_TRUE(runs[2].law_path.empty());  // DDPG does not use the law
  // A second call (an interrupted reproduce started again) reuses the file.
  const auto written = fs::last_write_time(law);
  prepare_laws(runs, dir.string(), 1);
  EXPECT_EQ(fs::last_write_time(law), written);
  fs::remove_all(dir);
}

TEST(Report, SeparateCallsIntoOneDirAddUp) {
  namespace fs = std::filesystem;
  const fs::path dir = fresh_dir("plcbc_report_test");
  StudyResult quad, mass;
  quad.spec = make_studies("quadcopter", 1)[0];
  mass.spec = make_studies("quadcopter-mass-error", 1)[0];
  write_report({quad}, dir.string(), "plcbc reproduce quadcopter");
  write_report({mass}, dir.string(), "plcbc reproduce quadcopter-mass-error");
  const std::string md = read_file((dir / "REPORT.md").string());
  const auto a = md.find(quad.spec.title), b = md.find(mass.spec.title);
  EXPECT_NE(a, std::string::npos) << md;
  EXPECT_NE(b, std::string::npos) << md;
  EXPECT_LT(a, b);  // the paper's order
  EXPECT_NE(md.find("Command: `plcbc reproduce quadcopter`"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace plcbc::exp
