#pragma once
#include <string>

namespace plcbc {

/// Exclusive use of a directory by one process: an flock(2) on DIR/plcbc.lock, held for the
/// lifetime of the object and released by the kernel when the process ends in any way (kill -9
/// included), so a lock is never stale. The file records the holder (pid, start time, command
/// line); a second process trying to lock the same directory gets an InputError naming it.
/// The descriptor is close-on-exec: child processes do not inherit the lock.
class DirLock {
 public:
  /// Creates `dir` if needed and locks it; `what` describes the user ("train", "reproduce").
  DirLock(const std::string& dir, const std::string& what);
  ~DirLock();
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;

  static std::string lock_file(const std::string& dir);

 private:
  int fd_ = -1;
};

}  // namespace plcbc
