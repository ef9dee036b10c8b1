#pragma once
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "common/run_lock.h"

namespace plcbc::test {

/// How many train processes that locked a run directory under `runs` are still alive (read
/// from the lock files' holder notes; probing with a lock of our own could refuse a child).
inline int runs_locked(const std::filesystem::path& runs) {
  if (!std::filesystem::exists(runs)) return 0;
  int alive = 0;
  for (const auto& e : std::filesystem::directory_iterator(runs)) {
    std::ifstream in(DirLock::lock_file(e.path().string()));
    std::string word;
    long pid = 0;
    if (in >> word >> pid && word == "pid" && pid > 0 && ::kill(static_cast<pid_t>(pid), 0) == 0)
      ++alive;
  }
  return alive;
}

}  // namespace plcbc::test
