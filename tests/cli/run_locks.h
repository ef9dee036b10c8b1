#pragma once
#include <sys/types.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "common/run_lock.h"

namespace plcbc::test {

/// True if process `pid` exists and has not ended (a zombie, ended but not yet reaped by its
/// parent, holds no lock and runs nothing).
inline bool running(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat;
  if (!std::getline(in, stat)) return false;
  const auto paren = stat.rfind(')');  // the state follows the command name in parentheses
  return paren != std::string::npos && paren + 2 < stat.size() && stat[paren + 2] != 'Z';
}

/// How many train processes that locked a run directory under `runs` are still alive (read
/// from the lock files' holder notes; probing with a lock of our own could refuse a child).
inline int runs_locked(const std::filesystem::path& runs) {
  if (!std::filesystem::exists(runs)) return 0;
  int alive = 0;
  for (const auto& e : std::filesystem::directory_iterator(runs)) {
    std::ifstream in(DirLock::lock_file(e.path().string()));
    std::string word;
    long pid = 0;
    if (in >> word >> pid && word == "pid" && pid > 0 && running(static_cast<pid_t>(pid))) ++alive;
  }
  return alive;
}

}  // namespace plcbc::test
