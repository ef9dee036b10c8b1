// DirLock: one holder per directory, the second gets an InputError naming the first; released
// when the holder goes away, however it ends.
#include "common/run_lock.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "common_test_dir.h"

namespace plcbc {
namespace {

using test::ScratchDir;

/// Whether a child process (a separate flock owner) can lock `dir`: its exit status 0 or 1.
bool other_process_can_lock(const std::string& dir) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    try {
      const DirLock l(dir, "test");
      std::_Exit(0);
    } catch (const InputError&) {
      std::_Exit(1);
    }
  }
  int st = 0;
  ::waitpid(pid, &st, 0);
  return WIFEXITED(st) && WEXITSTATUS(st) == 0;
}

TEST(DirLock, ASecondHolderIsRefusedWithTheFirstNamed) {
  ScratchDir d("lock");
  const std::string dir = d.file("run");
  {
    const DirLock held(dir, "train");
    EXPECT_FALSE(other_process_can_lock(dir));
    // The holder note: this process's pid.
    EXPECT_NE(read_file(DirLock::lock_file(dir)).find("pid " + std::to_string(::getpid())),
              std::string::npos);
    // Within one process a second open file description does not share the flock either.
    try {
      const DirLock again(dir, "train");
      ADD_FAILURE() << "second lock taken";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("in use by another plcbc train"), std::string::npos) << msg;
      EXPECT_NE(msg.find("pid " + std::to_string(::getpid())), std::string::npos) << msg;
    }
  }
  EXPECT_TRUE(other_process_can_lock(dir));  // released with the object
}

TEST(DirLock, AKilledHolderLeavesNoStaleLock) {
  ScratchDir d("killed");
  const std::string dir = d.file("run");
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const DirLock l(dir, "train");
    (void)!::write(ready[1], "x", 1);
    ::pause();  // until killed
    std::_Exit(0);
  }
  char c;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  EXPECT_FALSE(other_process_can_lock(dir));
  ::kill(pid, SIGKILL);
  int st = 0;
  ::waitpid(pid, &st, 0);
  EXPECT_TRUE(other_process_can_lock(dir));
  ::close(ready[0]);
  ::close(ready[1]);
}

}  // namespace
}  // namespace plcbc
