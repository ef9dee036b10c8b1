#include "experiments/run_process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <thread>
#include <vector>

#include "common/errors.h"
#include "common/mpi_environment.h"

extern char** environ;

namespace plcbc::exp {
namespace fs = std::filesystem;
namespace {

volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void note_stop_signal(int sig) { g_stop_signal = sig; }
struct sigaction g_old_int {}, g_old_term{};

}  // namespace

StopSignals::StopSignals() {
  g_stop_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = note_stop_signal;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGINT, &sa, &g_old_int);
  ::sigaction(SIGTERM, &sa, &g_old_term);
}

StopSignals::~StopSignals() {
  ::sigaction(SIGINT, &g_old_int, nullptr);
  ::sigaction(SIGTERM, &g_old_term, nullptr);
}

int StopSignals::received() { return g_stop_signal; }

pid_t start_run(const RunSpec& r, const std::string& run_dir, const std::string& binary) {
  fs::create_directories(run_dir);
  std::vector<std::string> args = {binary,       "train",
                                   "--env",      r.env,
                                   "--algo",     r.algo,
                                   "--episodes", std::to_string(r.episodes),
                                   "--seed",     std::to_string(r.seed),
                                   "--out",      run_dir};
  if (r.env == "quadcopter") {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", r.mass_error);
    args.insert(args.end(), {"--mass-error", buf});
  }
  if (!r.law_path.empty()) args.insert(args.end(), {"--law", r.law_path});
  if (!r.variant.empty()) args.insert(args.end(), {"--variant", r.variant});
  args.push_back("--resume");  // continues a started run (checked against its run.yaml), else fresh
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<char*> env;
  for (char** e = environ; *e != nullptr; ++e)
    if (!is_launcher_variable(*e)) env.push_back(*e);
  env.push_back(nullptr);

  const std::string log = (fs::path(run_dir) / "train.log").string();
  const int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (log_fd < 0 || ::access(binary.c_str(), X_OK) != 0) {
    if (log_fd >= 0) ::close(log_fd);
    throw InputError("cannot start '" + binary + "' for run " + run_dir);
  }
  // fork rather than posix_spawn, for PR_SET_PDEATHSIG: a rank or a reproduce killed with
  // SIGKILL (whose children mpirun does not end) takes its train process with it instead of
  // leaving it running, holding its run. The child makes system calls only, then execve.
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(128 + SIGTERM);  // the parent ended before the prctl
    ::dup2(log_fd, 1);
    ::dup2(log_fd, 2);
    ::execve(binary.c_str(), argv.data(), env.data());
    ::_exit(127);
  }
  ::close(log_fd);
  if (pid < 0) throw InputError("cannot start '" + binary + "' for run " + run_dir);
  return pid;
}

bool exited_cleanly(int wait_status) {
  return WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 0;
}

void poll_pause() { std::this_thread::sleep_for(std::chrono::milliseconds(50)); }

void stop_run(pid_t pid) {
  ::kill(pid, SIGTERM);
  int st = 0;
  while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {
  }
}

}  // namespace plcbc::exp
