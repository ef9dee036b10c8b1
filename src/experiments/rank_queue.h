#pragma once
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "experiments/study.h"

namespace plcbc::exp {

/// Messages between the ranks of an MPI job that share one run queue (apps/mpi_launch.h
/// provides it over MPI_COMM_WORLD). Rank 0 holds the queue (run_all) and hands out its runs;
/// every rank, rank 0 included, runs one run at a time as a `plcbc train` child.
class QueueLink {
 public:
  virtual ~QueueLink() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  virtual void send(int to, const std::string& message) = 0;
  /// A message that has arrived from any rank, with the sender's rank; nullopt if none has
  /// (never waits, so the caller can watch its child and its signals meanwhile).
  virtual std::optional<std::pair<int, std::string>> receive() = 0;
};

/// Rank 0's view of ranks 1..K-1, each running one run at a time. Each rank reports the end
/// of every run it is handed, and once that it has stopped (after which it starts nothing).
/// The destructor stops every rank and waits for their answers, so that no rank waits for a run
/// that will not come, also when rank 0 fails before or while its queue runs.
class RankRunners {
 public:
  /// What a rank reported: a run that ended there (`ok`: train exited 0), or that the rank has
  /// stopped (`stopped`; `signal` is the SIGINT / SIGTERM it received, 0 if it was told to),
  /// naming the run it stopped ("" if none).
  struct Report {
    int rank = 0;
    std::string run;
    bool stopped = false, ok = false;
    int signal = 0;
  };

  explicit RankRunners(QueueLink& link);
  ~RankRunners();
  RankRunners(const RankRunners&) = delete;
  RankRunners& operator=(const RankRunners&) = delete;

  int ranks() const { return link_.size(); }
  /// A rank free for a run, or -1 (none, or the ranks are being stopped).
  int idle() const;
  /// Some rank is running a run.
  bool busy() const;
  /// Hands `run` (its directory under `runs_dir`) to rank `rank`.
  void start(int rank, const RunSpec& run, const std::string& runs_dir);
  /// The next report of a rank, or nullopt if none has arrived.
  std::optional<Report> poll();
  /// Tells every rank to stop (a running child gets SIGTERM); each answers with a Report.
  void stop();
  /// Every rank has stopped and said so.
  bool all_stopped() const;

 private:
  QueueLink& link_;
  std::vector<std::string> running_;  // by rank: the run it has, "" if none
  std::vector<bool> stopped_;         // by rank: has said it stopped
  bool stopping_ = false;
};

/// A rank other than 0: runs each run that rank 0 hands out as `plcbc_binary train ...
/// --resume` (run_process.h) in its run directory and reports how it ended, until rank 0 says
/// stop. SIGINT or SIGTERM: its child gets SIGTERM and rank 0 hears of it, which stops the
/// queue. Returns the signal received, else 0.
int serve_runs(QueueLink& link, const std::string& plcbc_binary);

}  // namespace plcbc::exp
