// The build with MPI: `plcbc solve` and `plcbc reproduce` started by mpirun run on
// MPI_COMM_WORLD's ranks.
#include <mpi.h>

#include <algorithm>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "apps/mpi_launch.h"
#include "common/mpi_environment.h"

namespace plcbc::cli {
namespace {

int as_count(std::size_t n) {
  if (n > static_cast<std::size_t>(INT_MAX))
    throw std::runtime_error("a message between ranks exceeds MPI's 2^31-element count");
  return static_cast<int>(n);
}

// Displacements of consecutive blocks of the given counts.
std::vector<int> offsets(const std::vector<int>& counts) {
  std::vector<int> out(counts.size(), 0);
  std::size_t at = 0;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    out[i] = as_count(at);
    at += static_cast<std::size_t>(counts[i]);
  }
  as_count(at);
  return out;
}

class MpiRankGroup final : public RankGroup {
 public:
  MpiRankGroup() {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::uint64_t bytes_sent() const override { return sent_; }
  double seconds_in_calls() const override { return seconds_; }

  std::vector<std::vector<std::uint64_t>> exchange(
      const std::vector<std::vector<std::uint64_t>>& out) const override {
    const Timed timed(seconds_);
    const std::size_t k = static_cast<std::size_t>(size_);
    std::vector<int> send_counts(k), recv_counts(k);
    std::vector<std::uint64_t> send;
    for (std::size_t r = 0; r < k; ++r) {
      send_counts[r] = as_count(out[r].size());
      send.insert(send.end(), out[r].begin(), out[r].end());
      if (static_cast<int>(r) != rank_) sent_ += out[r].size() * sizeof(std::uint64_t);
    }
    MPI_Alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
    const std::vector<int> send_at = offsets(send_counts), recv_at = offsets(recv_counts);
    std::size_t total = 0;
    for (int c : recv_counts) total += static_cast<std::size_t>(c);
    std::vector<std::uint64_t> recv(total);
    MPI_Alltoallv(send.data(), send_counts.data(), send_at.data(), MPI_UINT64_T, recv.data(),
                  recv_counts.data(), recv_at.data(), MPI_UINT64_T, MPI_COMM_WORLD);
    std::vector<std::vector<std::uint64_t>> in(k);
    for (std::size_t r = 0; r < k; ++r) {
      in[r].assign(recv.begin() + recv_at[r], recv.begin() + recv_at[r] + recv_counts[r]);
    }
    return in;
  }

  std::vector<std::uint64_t> sum(const std::vector<std::uint64_t>& v) const override {
    const Timed timed(seconds_);
    std::vector<std::uint64_t> out(v.size());
    MPI_Allreduce(v.data(), out.data(), as_count(v.size()), MPI_UINT64_T, MPI_SUM,
                  MPI_COMM_WORLD);
    return out;
  }

  std::vector<double> all_values(double v) const override {
    const Timed timed(seconds_);
    std::vector<double> out(static_cast<std::size_t>(size_));
    MPI_Allgather(&v, 1, MPI_DOUBLE, out.data(), 1, MPI_DOUBLE, MPI_COMM_WORLD);
    return out;
  }

  void gather_each(std::string mine,
                   const std::function<void(std::string& bytes)>& take) const override {
    if (rank_ != 0) {
      const Timed timed(seconds_);
      std::uint64_t n = mine.size();
      MPI_Send(&n, 1, MPI_UINT64_T, 0, kGatherTag, MPI_COMM_WORLD);
      for (std::size_t at = 0; at < mine.size(); at += kGatherChunk) {
        MPI_Send(mine.data() + at, as_count(std::min(kGatherChunk, mine.size() - at)), MPI_CHAR, 0,
                 kGatherTag, MPI_COMM_WORLD);
      }
      sent_ += mine.size();
      return;
    }
    take(mine);
    mine = std::string();
    for (int from = 1; from < size_; ++from) {
      std::string part;
      {
        const Timed timed(seconds_);
        std::uint64_t n = 0;
        MPI_Recv(&n, 1, MPI_UINT64_T, from, kGatherTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        part.resize(static_cast<std::size_t>(n));
        for (std::size_t at = 0; at < part.size(); at += kGatherChunk) {
          MPI_Recv(part.data() + at, as_count(std::min(kGatherChunk, part.size() - at)), MPI_CHAR,
                   from, kGatherTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        }
      }
      take(part);
    }
  }

  void broadcast(std::string& bytes) const override {
    const Timed timed(seconds_);
    std::uint64_t n = bytes.size();
    MPI_Bcast(&n, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
    bytes.resize(static_cast<std::size_t>(n));
    MPI_Bcast(bytes.data(), as_count(bytes.size()), MPI_CHAR, 0, MPI_COMM_WORLD);
    if (rank_ == 0) sent_ += bytes.size() * static_cast<std::size_t>(size_ - 1);
  }

 private:
  // Adds the time from its construction to its end to seconds_.
  class Timed {
   public:
    explicit Timed(double& total) : total_(total), t0_(MPI_Wtime()) {}
    ~Timed() { total_ += MPI_Wtime() - t0_; }

   private:
    double& total_;
    double t0_;
  };

  // gather_each's messages: in pieces of at most 1 GiB (MPI's counts are ints).
  static constexpr int kGatherTag = 1;
  static constexpr std::size_t kGatherChunk = std::size_t{1} << 30;
  int rank_ = 0, size_ = 1;
  mutable std::uint64_t sent_ = 0;
  mutable double seconds_ = 0.0;
};

// Point-to-point messages of `plcbc reproduce`'s run queue (the solve's collectives do not
// use tags; this one keeps the queue's messages apart from anything else).
class MpiQueueLink final : public exp::QueueLink {
 public:
  explicit MpiQueueLink(const RankGroup& ranks) : ranks_(ranks) {}
  int rank() const override { return ranks_.rank(); }
  int size() const override { return ranks_.size(); }
  void send(int to, const std::string& message) override {
    MPI_Send(message.data(), as_count(message.size()), MPI_CHAR, to, kTag, MPI_COMM_WORLD);
  }
  std::optional<std::pair<int, std::string>> receive() override {
    int arrived = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, kTag, MPI_COMM_WORLD, &arrived, &st);
    if (!arrived) return std::nullopt;
    int n = 0;
    MPI_Get_count(&st, MPI_CHAR, &n);
    std::string message(static_cast<std::size_t>(n), '\0');
    MPI_Recv(message.data(), n, MPI_CHAR, st.MPI_SOURCE, kTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    return std::pair{st.MPI_SOURCE, std::move(message)};
  }

 private:
  static constexpr int kTag = 1;
  const RankGroup& ranks_;
};

std::unique_ptr<MpiRankGroup> g_group;

// The commands that run on the ranks together.
bool runs_on_ranks(const char* command) {
  return std::strcmp(command, "solve") == 0 || std::strcmp(command, "reproduce") == 0;
}

}  // namespace

MpiLaunch::MpiLaunch(int& argc, char**& argv) {
  if (!started_by_mpirun()) return;
  if (argc < 2 || !runs_on_ranks(argv[1])) {
    if (launcher_rank() == 0) {
      std::cerr << "error: under mpirun only 'plcbc solve' and 'plcbc reproduce' run (on the "
                   "ranks together); run '"
                << (argc >= 2 ? argv[1] : "plcbc") << "' without mpirun\n";
    }
    refused_ = 2;
    return;
  }
  int provided = 0;
  // MPI is called from the main thread only; TBB's workers never call it.
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  initialised_ = true;
  g_group = std::make_unique<MpiRankGroup>();
  if (g_group->rank() != 0) {
    // The others would repeat rank 0's messages (usage, bad input, status); a failure of their
    // own they print to stderr directly.
    std::cout.rdbuf(nullptr);
    std::cerr.rdbuf(nullptr);
  }
}

MpiLaunch::~MpiLaunch() {
  if (!initialised_) return;
  g_group.reset();
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}

int MpiLaunch::finish(int status) {
  if (!initialised_) return status;
  int all = status;
  MPI_Allreduce(&status, &all, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  g_group.reset();
  MPI_Finalize();
  return all;
}

const RankGroup* rank_group() { return g_group.get(); }

std::unique_ptr<exp::QueueLink> queue_link() {
  if (!g_group) return nullptr;
  return std::make_unique<MpiQueueLink>(*g_group);
}

void abort_ranks(int status) {
  if (g_group) MPI_Abort(MPI_COMM_WORLD, status);
  std::exit(status);
}

}  // namespace plcbc::cli
