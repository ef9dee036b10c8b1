#include "experiments/run_queue.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>

#include "common/atomic_file.h"
#include "common/errors.h"

extern char** environ;

namespace plcbc::exp {
namespace fs = std::filesystem;
namespace {

bool has_checkpoint(const fs::path& dir) {
  if (!fs::exists(dir)) return false;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename().string().rfind("checkpoint", 0) == 0) return true;
  }
  return false;
}

pid_t spawn_run(const RunSpec& r, const fs::path& dir, const std::string& binary) {
  fs::create_directories(dir);
  std::vector<std::string> args = {binary,       "train",
                                   "--env",      r.env,
                                   "--algo",     r.algo,
                                   "--episodes", std::to_string(r.episodes),
                                   "--seed",     std::to_string(r.seed),
                                   "--out",      dir.string()};
  if (r.env == "quadcopter") {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", r.mass_error);
    args.insert(args.end(), {"--mass-error", buf});
  }
  if (!r.law_path.empty()) args.insert(args.end(), {"--law", r.law_path});
  if (!r.variant.empty()) args.insert(args.end(), {"--variant", r.variant});
  if (has_checkpoint(dir)) args.push_back("--resume");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  const std::string log = (dir / "train.log").string();
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, binary.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw InputError("cannot start '" + binary + "' for run " + dir.string());
  return pid;
}

}  // namespace

std::string self_executable() { return fs::read_symlink("/proc/self/exe").string(); }

QueueResult run_all(const std::vector<RunSpec>& runs, const std::string& runs_dir,
                    const std::string& plcbc_binary, int jobs) {
  QueueResult res;
  std::vector<const RunSpec*> todo;
  for (const RunSpec& r : runs) {
    if (fs::exists(fs::path(runs_dir) / r.dir_name() / "DONE")) {
      ++res.skipped;
    } else {
      todo.push_back(&r);
    }
  }
  std::map<pid_t, const RunSpec*> running;
  std::size_t next = 0;
  const std::size_t total = todo.size();
  while (next < total || !running.empty()) {
    while (next < total && static_cast<int>(running.size()) < std::max(1, jobs)) {
      const RunSpec* r = todo[next++];
      running[spawn_run(*r, fs::path(runs_dir) / r->dir_name(), plcbc_binary)] = r;
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) break;
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const RunSpec* r = it->second;
    running.erase(it);
    const fs::path dir = fs::path(runs_dir) / r->dir_name();
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
      write_file_atomic((dir / "DONE").string(), "ok\n");
      ++res.finished;
    } else {
      res.failed.push_back(r->dir_name());
    }
    std::cout << "[" << (res.finished + res.failed.size()) << "/" << total << "] " << r->dir_name()
              << (res.failed.empty() || res.failed.back() != r->dir_name()
                      ? " done"
                      : " FAILED (see " + (dir / "train.log").string() + ")")
              << std::endl;
  }
  return res;
}

}  // namespace plcbc::exp
