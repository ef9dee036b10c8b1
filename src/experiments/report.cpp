#include "experiments/report.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <map>
#include <sstream>

#include "common/atomic_file.h"

namespace plcbc::exp {
namespace fs = std::filesystem;
namespace {

std::string fmt(double v, int prec = 1) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream os;
  os << std::fixed << std::setprecision(prec) << v;
  return os.str();
}

std::string fmt_ci(const MeanCi& m, int prec = 1) {
  if (m.n == 0) return "n/a";
  return fmt(m.mean, prec) + (std::isfinite(m.half_width) ? " ± " + fmt(m.half_width, prec) : "");
}

const SeriesStats* find(const std::vector<SeriesStats>& st, const std::string& series) {
  for (const auto& s : st)
    if (s.series == series) return &s;
  return nullptr;
}

// a clearly above b: the intervals do not overlap (NaN half-widths count as zero).
bool clearly_above(const MeanCi& a, const MeanCi& b) {
  const double ha = std::isfinite(a.half_width) ? a.half_width : 0;
  const double hb = std::isfinite(b.half_width) ? b.half_width : 0;
  return a.mean - ha > b.mean + hb;
}

// Why `a` is not clearly above `b`, in measured figures ("" when it is): below, or above by
// less than the two half-widths together (a split between seeds shows as a wide interval).
std::string why_not_above(const std::string& a_name, const MeanCi& a, const std::string& b_name,
                          const MeanCi& b) {
  if (clearly_above(a, b)) return "";
  const double ha = std::isfinite(a.half_width) ? a.half_width : 0;
  const double hb = std::isfinite(b.half_width) ? b.half_width : 0;
  const double gap = a.mean - b.mean;
  if (gap <= 0)
    return a_name + " is not above " + b_name + " (" + fmt(-gap) + " below it)";
  return a_name + " is above " + b_name + " by " + fmt(gap) + ", less than the half-widths " +
         fmt(ha) + " + " + fmt(hb) + " together";
}

void add_reason(std::string& reasons, const std::string& r) {
  if (!r.empty()) reasons += (reasons.empty() ? "" : "; ") + r;
}

std::string with_reasons(std::string evidence, const std::string& reasons) {
  return reasons.empty() ? evidence : evidence + ". Not separated: " + reasons;
}

ClaimCheck claim(std::string text, bool testable, bool ok, std::string evidence) {
  return {std::move(text),
          !testable ? "not testable here"
          : ok      ? "supported"
                    : "not supported",
          std::move(evidence)};
}

bool is_traffic(const StudySpec& spec) {
  return spec.name == "traffic" || spec.name == "traffic-sumo";
}

/// The occupancy spread of a traffic trajectory (rollout_csv's columns occ1..occL): per step
/// the standard deviation of the link occupancies x_z / x_max,z, averaged over the steps
/// (docs/envs.md, "Balance"). NaN when the file has no occupancy columns or rows.
double occupancy_spread(const std::string& path) {
  std::istringstream in(read_file(path));
  auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    std::istringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    return cells;
  };
  std::string line;
  if (!std::getline(in, line)) return NAN;
  std::vector<std::size_t> occ;
  const std::vector<std::string> header = split(line);
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i].size() > 3 && header[i].rfind("occ", 0) == 0 &&
        std::isdigit(static_cast<unsigned char>(header[i][3])))
      occ.push_back(i);
  double total = 0;
  int steps = 0;
  while (std::getline(in, line) && !occ.empty()) {
    const std::vector<std::string> cells = split(line);
    double sum = 0, sq = 0;
    for (std::size_t i : occ) {
      const double v = i < cells.size() ? std::strtod(cells[i].c_str(), nullptr) : NAN;
      sum += v;
      sq += v * v;
    }
    const double n = static_cast<double>(occ.size()), mean = sum / n;
    total += std::sqrt(std::max(0.0, sq / n - mean * mean));
    ++steps;
  }
  return steps > 0 ? total / steps : NAN;
}

/// "Balances the occupancy": PLCBC's final episodes have a smaller occupancy spread than the
/// MPC's, over the seeds (intervals separated).
ClaimCheck balance_claim(const StudySpec& spec, const std::string& runs_dir) {
  std::vector<double> plcbc, mpc;
  for (const RunSpec& r : spec.runs) {
    if (!r.variant.empty() || (r.algo != "plcbc" && r.algo != "mpc")) continue;
    const fs::path csv = fs::path(runs_dir) / r.dir_name() / "final_episode.csv";
    if (fs::exists(csv)) (r.algo == "plcbc" ? plcbc : mpc).push_back(occupancy_spread(csv.string()));
  }
  const MeanCi p = mean_ci95(plcbc), m = mean_ci95(mpc);
  return claim("PLCBC balances the occupancy: a smaller spread of the link occupancies than the "
               "MPC in the final evaluation episode (intervals separated)",
               p.n > 0 && m.n > 0, clearly_above(m, p),
               "occupancy spread (per cycle, std of x_z / x_max over the links, averaged): PLCBC " +
                   fmt_ci(p, 3) + ", MPC " + fmt_ci(m, 3) + " (" + std::to_string(p.n) + " and " +
                   std::to_string(m.n) + " seeds)");
}

}  // namespace

std::vector<ClaimCheck> judge_claims(const StudySpec& spec, const std::vector<SeriesStats>& st) {
  std::vector<ClaimCheck> out;
  if (spec.by_mass_error) {
    const auto *m0 = find(st, "mpc@0"), *m1 = find(st, "mpc@0.1"), *m4 = find(st, "mpc@0.4");
    if (m0 && m1 && m4) {
      const double drop1 = m0->final_return.mean - m1->final_return.mean;
      const double drop4 = m0->final_return.mean - m4->final_return.mean;
      out.push_back(claim("MPC is robust to a slight model error (10 %) but degrades at 40 %", true,
                          drop4 > 0 && std::abs(drop1) < std::abs(drop4),
                          "MPC final return: eps 0 " + fmt_ci(m0->final_return) + ", eps 0.1 " +
                              fmt_ci(m1->final_return) + ", eps 0.4 " + fmt_ci(m4->final_return)));
    }
    for (const char* eps : {"0.1", "0.4"}) {
      const auto* p = find(st, std::string("plcbc@") + eps);
      const auto* m = find(st, std::string("mpc@") + eps);
      if (!p || !m) continue;
      out.push_back(claim(std::string("With mass error ") + eps +
                              ", PLCBC improves on its start and ends above MPC",
                          true,
                          p->final_return.mean > p->first_return.mean &&
                              p->final_return.mean > m->final_return.mean,
                          // The training return carries the exploration noise; the noise-free
                          // policy's evaluation tells whether the noise is what costs.
                          "PLCBC first " + fmt_ci(p->first_return) + " -> final " +
                              fmt_ci(p->final_return) + "; MPC final " + fmt_ci(m->final_return) +
                              "; last evaluation (noise-free) PLCBC " + fmt_ci(p->last_eval) +
                              ", MPC " + fmt_ci(m->last_eval)));
    }
    return out;
  }
  if (spec.name.find("ablation") != std::string::npos) {
    // Each variant against the form it varies: the filter's effect on violations, the other
    // parts' effect on the last evaluation.
    for (const auto& v : st) {
      const auto dash = v.series.find('-');
      if (dash == std::string::npos) continue;
      const auto* base = find(st, v.series.substr(0, dash));
      if (!base) continue;
      const std::string what = v.series.substr(dash + 1);
      if (what == "filter" || what == "no-filter") {
        // The series with the filter against the one without, whichever is the base.
        const SeriesStats& with = what == "filter" ? v : *base;
        const SeriesStats& without = what == "filter" ? *base : v;
        out.push_back(claim("The MPC safety filter lowers " + base->series +
                                "'s violations while learning (intervals separated)",
                            true, clearly_above(without.violations, with.violations),
                            "violations per run: with the filter (" + with.series + ") " +
                                fmt_ci(with.violations) + ", without (" + without.series + ") " +
                                fmt_ci(without.violations)));
      }
      // A variant of the recommended form (no-filter included): does the recommended end as well?
      if (what != "filter") {
        out.push_back(claim(base->series + " as recommended ends at least as well as " +
                                v.series + " (last evaluation not clearly below)",
                            true, !clearly_above(v.last_eval, base->last_eval),
                            "last evaluation: " + base->series + " " + fmt_ci(base->last_eval) +
                                ", " + v.series + " " + fmt_ci(v.last_eval)));
      }
    }
    return out;
  }
  const auto *p = find(st, "plcbc"), *m = find(st, "mpc"), *d = find(st, "ddpg");
  const auto *sp = find(st, "sp-ddpg"), *ppo = find(st, "dppo");
  if (p && m) {
    out.push_back(claim("PLCBC performs well without any training (it starts as the MPC)", true,
                        std::abs(p->first_eval.mean - m->first_eval.mean) <=
                            0.1 * std::abs(m->first_eval.mean) + 1e-9,
                        "evaluation before training: PLCBC " + fmt_ci(p->first_eval) + ", MPC " +
                            fmt_ci(m->first_eval)));
    out.push_back(claim(
        "PLCBC improves along the iterations", true, p->final_return.mean > p->first_return.mean,
        "PLCBC first " + fmt_ci(p->first_return) + " -> final " + fmt_ci(p->final_return) +
            " (MPC final " + fmt_ci(m->final_return) + "); noise-free evaluation " +
            fmt_ci(p->first_eval) + " -> " + fmt_ci(p->last_eval)));
  }
  if (p && d) {
    out.push_back(claim("DDPG needs many more episodes than PLCBC to reach a good return", true,
                        // "Many more": DDPG reaches the threshold in fewer seeds, or its interval
                        // of episodes lies wholly above PLCBC's (a lower mean alone is not enough).
                        p->seeds_reaching == p->seeds &&
                            (d->seeds_reaching < d->seeds ||
                             clearly_above(d->episodes_to_threshold, p->episodes_to_threshold)),
                        with_reasons(
                            "episodes to threshold: PLCBC " + fmt_ci(p->episodes_to_threshold) +
                                " (" + std::to_string(p->seeds_reaching) + "/" +
                                std::to_string(p->seeds) + " seeds), DDPG " +
                                fmt_ci(d->episodes_to_threshold) + " (" +
                                std::to_string(d->seeds_reaching) + "/" +
                                std::to_string(d->seeds) + " seeds)",
                            p->seeds_reaching < p->seeds || d->seeds_reaching < d->seeds
                                ? std::string()
                                : why_not_above("DDPG's count", d->episodes_to_threshold,
                                                "PLCBC's", p->episodes_to_threshold))));
    if (spec.name == "quadcopter") {
      out.push_back(claim(
          "DDPG converges to a worse solution than PLCBC", true,
          clearly_above(p->final_return, d->final_return),
          "final return: PLCBC " + fmt_ci(p->final_return) + ", DDPG " + fmt_ci(d->final_return)));
    }
  }
  // The learners from scratch (or from a supervised start) PLCBC is compared with.
  std::vector<const SeriesStats*> learners;
  for (const char* name : {"ddpg", "td3", "sp-ddpg", "dppo"})
    if (const auto* b = find(st, name)) learners.push_back(b);
  if (p && !learners.empty()) {
    for (const int e : {10, 20}) {
      const auto pe = p->eval_at.find(e);
      if (pe == p->eval_at.end()) continue;
      bool ok = true;
      std::string ev = "evaluation before episode " + std::to_string(e) + ": PLCBC " +
                       fmt_ci(pe->second), reasons;
      for (const auto* b : learners) {
        const auto be = b->eval_at.find(e);
        if (be == b->eval_at.end()) continue;
        ok = ok && clearly_above(pe->second, be->second);
        ev += ", " + b->series + " " + fmt_ci(be->second);
        add_reason(reasons, why_not_above("PLCBC", pe->second, b->series, be->second));
      }
      out.push_back(claim("PLCBC learns faster: after " + std::to_string(e) +
                              " episodes its evaluation is above every RL baseline's (intervals "
                              "separated)",
                          true, ok, with_reasons(ev, reasons)));
    }
    bool ends_ok = true;
    std::string ev = "last evaluation: PLCBC " + fmt_ci(p->last_eval);
    for (const auto* b : learners) {
      if (b->series != "ddpg" && b->series != "td3") continue;
      ends_ok = ends_ok && !clearly_above(b->last_eval, p->last_eval);
      ev += ", " + b->series + " " + fmt_ci(b->last_eval);
    }
    out.push_back(claim("PLCBC ends at least as well as DDPG and TD3 (its last evaluation is not "
                        "clearly below theirs)",
                        true, ends_ok, ev));
    bool safer = true;
    // Where they happen: from outside the MPC's feasible set the MPC has no plan to keep.
    // And whether the learnt policy itself still violates (noise-free, last evaluation).
    auto where = [](const SeriesStats& s) {
      std::string w;
      if (s.violations_infeasible.n > 0)
        w += fmt_ci(s.violations_infeasible) + " from outside the MPC's feasible set";
      if (s.last_eval_violations.n > 0)
        w += std::string(w.empty() ? "" : "; ") + "its last policy, noise-free: " +
             fmt_ci(s.last_eval_violations, 2) + " per episode";
      return w.empty() ? w : " (" + w + ")";
    };
    std::string sv = "violations per run: PLCBC " + fmt_ci(p->violations) + where(*p), reasons;
    for (const auto* b : learners) {
      if (b->series == "dppo") continue;
      safer = safer && clearly_above(b->violations, p->violations);
      sv += ", " + b->series + " " + fmt_ci(b->violations) + where(*b);
      add_reason(reasons, why_not_above(b->series + "'s count", b->violations, "PLCBC's",
                                        p->violations));
    }
    out.push_back(claim("PLCBC is safer while learning: fewer constraint violations than DDPG, "
                        "TD3 and SP+DDPG (intervals separated)",
                        true, safer, with_reasons(sv, reasons)));
  }
  if (p && m && spec.name == "quadcopter") {
    out.push_back(claim("PLCBC ends above the MPC (last evaluation, intervals separated)", true,
                        clearly_above(p->last_eval, m->last_eval),
                        with_reasons("last evaluation: PLCBC " + fmt_ci(p->last_eval) + ", MPC " +
                                         fmt_ci(m->last_eval),
                                     why_not_above("PLCBC", p->last_eval, "the MPC", m->last_eval))));
    out.push_back(claim("PLCBC never crashes while learning (no training episode ends early)",
                        p->early_terminations.n > 0,
                        p->early_terminations.n > 0 && p->early_terminations.mean == 0,
                        "training episodes ended by a crash, per run: PLCBC " +
                            fmt_ci(p->early_terminations) + ", MPC " +
                            fmt_ci(m->early_terminations)));
  }
  if (p && m && is_traffic(spec)) {
    out.push_back(claim("PLCBC is safer than the MPC: fewer jam violations (links above the jam "
                        "density) per episode in the last noise-free evaluation (intervals "
                        "separated)",
                        true, clearly_above(m->last_eval_violations, p->last_eval_violations),
                        with_reasons("jam violations per episode: PLCBC " +
                                         fmt_ci(p->last_eval_violations, 2) + ", MPC " +
                                         fmt_ci(m->last_eval_violations, 2),
                                     why_not_above("the MPC's count", m->last_eval_violations,
                                                   "PLCBC's", p->last_eval_violations))));
  }
  if (p && m && is_traffic(spec)) {
    out.push_back(claim("PLCBC ends above the MPC (final return, intervals separated)", true,
                        clearly_above(p->final_return, m->final_return),
                        with_reasons("final return: PLCBC " + fmt_ci(p->final_return) + ", MPC " +
                                         fmt_ci(m->final_return) +
                                         "; last evaluation (noise-free) PLCBC " +
                                         fmt_ci(p->last_eval) + ", MPC " + fmt_ci(m->last_eval),
                                     why_not_above("PLCBC", p->final_return, "the MPC",
                                                   m->final_return))));
  }
  if (sp && d) {
    out.push_back(claim(
        "Supervised pre-training (SP+DDPG) does not greatly improve DDPG", true,
        !clearly_above(sp->final_return, d->final_return) ||
            sp->seeds_reaching <= d->seeds_reaching,
        "final return: SP+DDPG " + fmt_ci(sp->final_return) + ", DDPG " + fmt_ci(d->final_return)));
  }
  if (p && ppo) {
    out.push_back(claim("DPPO learns from scratch and starts far below PLCBC", true,
                        clearly_above(p->first_eval, ppo->first_eval),
                        "evaluation before training: PLCBC " + fmt_ci(p->first_eval) + ", DPPO " +
                            fmt_ci(ppo->first_eval)));
  }
  return out;
}

StudyResult analyse_study(const StudySpec& spec, const std::string& out_dir,
                          const std::string& runs_dir, const std::string& source_dir) {
  StudyResult res;
  res.spec = spec;
  std::map<std::string, SeriesRuns> by_series;
  std::vector<std::string> order;
  for (const RunSpec& r : spec.runs) {
    const std::string s = r.series(spec.by_mass_error);
    if (!by_series.count(s)) order.push_back(s);
    by_series[s].series = s;
    const fs::path csv = fs::path(runs_dir) / r.dir_name() / "progress.csv";
    if (!fs::exists(csv)) {
      res.missing_runs.push_back(r.dir_name());
      continue;
    }
    std::vector<rl::ProgressRow> rows = rl::read_progress_csv(csv.string());
    const bool done = fs::exists(fs::path(runs_dir) / r.dir_name() / "DONE");
    if (!done || rows.size() != static_cast<std::size_t>(r.episodes)) {
      res.partial_runs.push_back(r.dir_name() + " (" + std::to_string(rows.size()) + " of " +
                                 std::to_string(r.episodes) + " episodes" +
                                 (done ? "" : ", not finished") + ")");
      continue;
    }
    by_series[s].seeds.push_back(std::move(rows));
  }
  std::vector<SeriesRuns> series;
  for (const auto& s : order) series.push_back(by_series[s]);
  const fs::path dir = fs::path(out_dir) / spec.name;
  fs::create_directories(dir);
  write_summary_csv(series, (dir / "summary.csv").string());

  // Threshold: within 20 % of the best final return any series reached in this study. (The MPC
  // is no reference on the pendulum: a linear MPC cannot swing it up, so "near the MPC" would be
  // reached by every learner at once.)
  double ref = -std::numeric_limits<double>::infinity();
  for (const auto& s : series) {
    const double f = series_stats(s, 0).final_return.mean;
    if (std::isfinite(f)) ref = std::max(ref, f);
  }
  res.threshold = std::isfinite(ref) ? ref - 0.2 * std::abs(ref) : 0.0;
  res.threshold_rule =
      "trailing 10-episode mean return >= the best series' final return - 20 % of its size";
  for (const auto& s : series) res.stats.push_back(series_stats(s, res.threshold));
  res.claims = judge_claims(spec, res.stats);
  if (const auto* p = find(res.stats, spec.by_mass_error ? "plcbc@0" : "plcbc")) {
    for (const auto& s : res.stats) {
      if (s.series.rfind("plcbc", 0) == 0 || s.final_return.n == 0) continue;
      if (s.final_return.mean > p->final_return.mean) {
        res.baselines_beating_plcbc.push_back(
            s.series + " ends above PLCBC: final return " + fmt_ci(s.final_return) + " vs " +
            fmt_ci(p->final_return) +
            (clearly_above(s.final_return, p->final_return) ? " (the intervals do not overlap)"
                                                            : " (within the intervals)"));
      }
    }
  }
  const std::string fig = (dir / spec.figure).string();
  const std::string cmd = "/usr/bin/python3 '" + source_dir + "/scripts/plot_study.py' '" +
                          (dir / "summary.csv").string() + "' '" + fig + "' '" + spec.title +
                          "' > '" + (dir / "plot.log").string() + "' 2>&1";
  if (std::system(cmd.c_str()) == 0) res.figures.push_back(spec.name + "/" + spec.figure);

  // Fig. 6 (traffic): link occupancy of seed 0's final evaluation episode, MPC vs PLCBC; and
  // the balance of the occupancies over every seed's final episode.
  if (is_traffic(spec)) {
    res.claims.push_back(balance_claim(spec, runs_dir));
    const fs::path mpc_csv = fs::path(runs_dir) / (spec.name + "__mpc__s0") / "final_episode.csv";
    const fs::path plcbc_csv = fs::path(runs_dir) / (spec.name + "__plcbc__s0") / "final_episode.csv";
    if (fs::exists(mpc_csv) && fs::exists(plcbc_csv)) {
      const std::string occ = "/usr/bin/python3 '" + source_dir + "/scripts/plot_occupancy.py' '" +
                              mpc_csv.string() + "' '" + plcbc_csv.string() + "' '" +
                              (dir / "fig6_occupancy.png").string() + "' >> '" +
                              (dir / "plot.log").string() + "' 2>&1";
      if (std::system(occ.c_str()) == 0) res.figures.push_back(spec.name + "/fig6_occupancy.png");
    }
  }
  return res;
}

namespace {

std::string study_section(const StudyResult& s, const std::string& command_line) {
  std::ostringstream md;
  md << "\n## " << s.spec.title << " (`" << s.spec.name << "`)\n\nCommand: `" << command_line
     << "`\n\n";
  if (!s.missing_runs.empty()) {
    md << "**Missing runs** (no progress.csv): ";
    for (const auto& r : s.missing_runs) md << "`" << r << "` ";
    md << "\n\n";
  }
  if (!s.partial_runs.empty()) {
    md << "**Partial runs, not in the summary** (every series is summarised over runs of "
       << (s.spec.runs.empty() ? 0 : s.spec.runs.front().episodes) << " episodes only): ";
    for (const auto& r : s.partial_runs) md << "`" << r << "` ";
    md << "\n\n";
  }
  md << "Threshold: " << s.threshold_rule << " = " << fmt(s.threshold) << ".\n\n"
     << "| series | seeds | eval, first | eval after 10 / 20 | eval, last | return, episode 1 | "
        "final return | episodes to threshold | violations during training | of which outside "
        "the MPC's feasible set | crashes | filter interventions | wall time (s) |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  auto at = [](const SeriesStats& st, int e) {
    const auto it = st.eval_at.find(e);
    return it == st.eval_at.end() ? std::string("n/a") : fmt_ci(it->second);
  };
  for (const auto& st : s.stats) {
    md << "| " << st.series << " | " << st.seeds << " | " << fmt_ci(st.first_eval) << " | "
       << at(st, 10) << " / " << at(st, 20) << " | " << fmt_ci(st.last_eval) << " | "
       << fmt_ci(st.first_return) << " | " << fmt_ci(st.final_return) << " | "
       << fmt_ci(st.episodes_to_threshold) << " (" << st.seeds_reaching << "/" << st.seeds
       << ") | " << fmt_ci(st.violations) << " | " << fmt_ci(st.violations_infeasible) << " | "
       << fmt_ci(st.early_terminations) << " | "
       << fmt_ci(st.interventions) << " | " << fmt_ci(st.seconds) << " |\n";
  }
  md << "\n";
  for (const auto& f : s.figures) md << "![" << s.spec.title << "](" << f << ")\n\n";
  md << "Claims of the paper:\n\n";
  for (const auto& c : s.claims) {
    md << "- *" << c.claim << "*: **" << c.verdict << "** (" << c.evidence << ")\n";
  }
  if (s.baselines_beating_plcbc.empty()) {
    md << "\nNo baseline ends above PLCBC here.\n";
  } else {
    md << "\nBaselines that beat PLCBC here:\n\n";
    for (const auto& b : s.baselines_beating_plcbc) md << "- " << b << "\n";
  }
  return md.str();
}

}  // namespace

void write_report(const std::vector<StudyResult>& studies, const std::string& out_dir,
                  const std::string& command_line) {
  // Each study keeps its section in DIR/<study>/report_section.md, so separate `reproduce`
  // calls into one DIR (quadcopter, then quadcopter-mass-error) add up in REPORT.md.
  for (const auto& s : studies) {
    fs::create_directories(fs::path(out_dir) / s.spec.name);
    write_file_atomic((fs::path(out_dir) / s.spec.name / "report_section.md").string(),
                      study_section(s, command_line));
  }
  std::ostringstream md;
  md << "# PLCBC reproduction report\n\n"
     << "Returns are per-episode cumulative rewards of the training episodes (exploration on);"
     << " ± is the 95 % confidence half-width across seeds (Student t). \"Final\" is the mean of"
     << " the last 10 % of episodes. \"Eval\" is the mean return of deterministic episodes on"
     << " fixed seeds, before training (first) and at the last evaluation (last).\n";
  for (const auto& spec : make_studies("all", 1)) {
    const fs::path section = fs::path(out_dir) / spec.name / "report_section.md";
    if (fs::exists(section)) md << read_file(section.string());
  }
  write_file_atomic((fs::path(out_dir) / "REPORT.md").string(), md.str());
}

}  // namespace plcbc::exp
