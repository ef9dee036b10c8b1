#include "rl/progress.h"

#include <unistd.h>

#include <cstdio>
#include <sstream>

#include "common/atomic_file.h"
#include "common/errors.h"

namespace plcbc::rl {

std::string progress_header() {
  return "episode,steps,return,eval_return,violations,seconds,eval_violations,updates,"
         "interventions,outside,violations_infeasible";
}

namespace {

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
std::string opt(const std::optional<double>& v) { return v ? num(*v) : ""; }

}  // namespace

std::string progress_csv(const std::vector<ProgressRow>& rows) {
  std::string out = progress_header() + "\n";
  for (const auto& r : rows)
    out += std::to_string(r.episode) + "," + std::to_string(r.steps) + "," + num(r.ret) + "," +
           opt(r.eval_return) + "," + std::to_string(r.violations) + "," + num(r.seconds) + "," +
           opt(r.eval_violations) + "," + std::to_string(r.updates) + "," +
           std::to_string(r.interventions) + "," + std::to_string(r.outside) + "," +
           std::to_string(r.violations_infeasible) + "\n";
  return out;
}

std::vector<ProgressRow> parse_progress_csv(const std::string& text, const std::string& origin) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  if (line != progress_header())
    throw InputError(origin + ":1: unexpected header '" + line + "' (expected '" +
                     progress_header() + "')");
  std::vector<ProgressRow> rows;
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    const std::string where = origin + ":" + std::to_string(lineno);
    std::vector<std::string> f;
    std::string cell;
    std::istringstream ls(line);
    while (std::getline(ls, cell, ',')) f.push_back(cell);
    if (!line.empty() && line.back() == ',') f.emplace_back();
    if (f.size() != 11)
      throw InputError(where + ": expected 11 cells, got " + std::to_string(f.size()));
    try {
      ProgressRow r;
      r.episode = std::stoll(f[0]);
      r.steps = std::stoll(f[1]);
      r.ret = std::stod(f[2]);
      if (!f[3].empty()) r.eval_return = std::stod(f[3]);
      r.violations = std::stoll(f[4]);
      r.seconds = std::stod(f[5]);
      if (!f[6].empty()) r.eval_violations = std::stod(f[6]);
      r.updates = std::stoll(f[7]);
      r.interventions = std::stoll(f[8]);
      r.outside = std::stoll(f[9]);
      r.violations_infeasible = std::stoll(f[10]);
      rows.push_back(r);
    } catch (const std::logic_error&) {
      throw InputError(where + ": bad number in row '" + line + "'");
    }
  }
  return rows;
}

std::vector<ProgressRow> read_progress_csv(const std::string& path) {
  return parse_progress_csv(read_file(path), path);
}

ProgressDisplay make_display(bool enabled, int64_t total) {
  return {enabled, enabled && ::isatty(STDERR_FILENO) == 1, total};
}

void show(const ProgressDisplay& d, const ProgressRow& r, std::optional<double> last_eval) {
  if (!d.enabled) return;
  const int64_t done = r.episode + 1;
  const std::string eval = last_eval ? num(*last_eval).substr(0, 10) : "-";
  if (d.terminal) {
    constexpr int kWidth = 30;
    const int filled = d.total > 0 ? static_cast<int>(kWidth * done / d.total) : kWidth;
    std::fprintf(stderr, "\r[%s%s] %lld/%lld return %.1f eval %s viol %lld %.0fs ",
                 std::string(static_cast<std::size_t>(filled), '#').c_str(),
                 std::string(static_cast<std::size_t>(kWidth - filled), '.').c_str(),
                 static_cast<long long>(done), static_cast<long long>(d.total), r.ret, eval.c_str(),
                 static_cast<long long>(r.violations), r.seconds);
  } else {
    std::fprintf(
        stderr, "episode %lld/%lld return %.3f eval %s violations %lld updates %lld %.1fs\n",
        static_cast<long long>(done), static_cast<long long>(d.total), r.ret, eval.c_str(),
        static_cast<long long>(r.violations), static_cast<long long>(r.updates), r.seconds);
  }
  std::fflush(stderr);
}

void finish(const ProgressDisplay& d) {
  if (d.enabled && d.terminal) std::fprintf(stderr, "\n");
}

}  // namespace plcbc::rl
