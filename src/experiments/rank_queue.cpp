#include "experiments/rank_queue.h"

#include <sys/wait.h>

#include <exception>
#include <nlohmann/json.hpp>

#include "experiments/run_process.h"

namespace plcbc::exp {
namespace {

using nlohmann::json;

// The messages, one JSON object each. Rank 0 to a rank: {"run": RunSpec, "dir": run dir} or
// {"stop": true}. A rank to rank 0: {"ended": name, "ok": bool} or
// {"stopped": name or "", "signal": n}.
json run_json(const RunSpec& r) {
  return {{"env", r.env},           {"algo", r.algo},         {"mass_error", r.mass_error},
          {"seed", r.seed},         {"episodes", r.episodes}, {"law_path", r.law_path},
          {"variant", r.variant}};
}

RunSpec run_from_json(const json& j) {
  RunSpec r;
  r.env = j.at("env");
  r.algo = j.at("algo");
  r.mass_error = j.at("mass_error");
  r.seed = j.at("seed");
  r.episodes = j.at("episodes");
  r.law_path = j.at("law_path");
  r.variant = j.at("variant");
  return r;
}

}  // namespace

RankRunners::RankRunners(QueueLink& link)
    : link_(link),
      running_(static_cast<std::size_t>(link.size())),
      stopped_(static_cast<std::size_t>(link.size()), false) {
  stopped_[0] = true;  // rank 0 is this process
}

RankRunners::~RankRunners() {
  try {
    stop();
    while (!all_stopped()) {
      if (!poll()) poll_pause();
    }
  } catch (const std::exception&) {
    // A rank that cannot be reached is ended with the job by the launcher.
  }
}

int RankRunners::idle() const {
  if (stopping_) return -1;
  for (std::size_t r = 1; r < running_.size(); ++r)
    if (running_[r].empty() && !stopped_[r]) return static_cast<int>(r);
  return -1;
}

bool RankRunners::busy() const {
  for (const std::string& r : running_)
    if (!r.empty()) return true;
  return false;
}

void RankRunners::start(int rank, const RunSpec& run, const std::string& runs_dir) {
  const std::string dir = runs_dir + "/" + run.dir_name();
  link_.send(rank, json{{"run", run_json(run)}, {"dir", dir}}.dump());
  running_[static_cast<std::size_t>(rank)] = run.dir_name();
}

std::optional<RankRunners::Report> RankRunners::poll() {
  const auto m = link_.receive();
  if (!m) return std::nullopt;
  const json j = json::parse(m->second);
  Report rep;
  rep.rank = m->first;
  const std::size_t r = static_cast<std::size_t>(rep.rank);
  if (j.contains("ended")) {
    rep.run = j.at("ended");
    rep.ok = j.at("ok");
  } else {
    rep.stopped = true;
    rep.run = j.at("stopped");
    rep.signal = j.at("signal");
    stopped_[r] = true;
  }
  running_[r].clear();
  return rep;
}

void RankRunners::stop() {
  if (stopping_) return;
  stopping_ = true;
  for (int r = 1; r < link_.size(); ++r) link_.send(r, json{{"stop", true}}.dump());
}

bool RankRunners::all_stopped() const {
  for (bool s : stopped_)
    if (!s) return false;
  return true;
}

int serve_runs(QueueLink& link, const std::string& plcbc_binary) {
  const StopSignals signals;
  pid_t child = 0;
  std::string run;  // the child's run
  bool answered = false;
  // The one "stopped" report: after it, this rank starts nothing and waits to be told to end.
  auto say_stopped = [&](int signal) {
    if (child > 0) stop_run(child);
    link.send(0, json{{"stopped", child > 0 ? run : ""}, {"signal", signal}}.dump());
    child = 0;
    answered = true;
  };
  for (;;) {
    if (StopSignals::received() != 0 && !answered) say_stopped(StopSignals::received());
    if (const auto m = link.receive()) {
      const json j = json::parse(m->second);
      if (j.contains("stop")) {
        if (!answered) say_stopped(0);
        return StopSignals::received();
      }
      if (answered) continue;  // handed out before rank 0 heard that this rank stopped
      const RunSpec r = run_from_json(j.at("run"));
      run = r.dir_name();
      try {
        child = start_run(r, j.at("dir"), plcbc_binary);
      } catch (const std::exception&) {
        link.send(0, json{{"ended", run}, {"ok", false}}.dump());
      }
      continue;
    }
    int status = 0;
    if (child > 0 && ::waitpid(child, &status, WNOHANG) == child) {
      link.send(0, json{{"ended", run}, {"ok", exited_cleanly(status)}}.dump());
      child = 0;
      continue;
    }
    poll_pause();
  }
}

}  // namespace plcbc::exp
