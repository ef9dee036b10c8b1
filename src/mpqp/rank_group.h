#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mpqp/active_set_bits.h"

namespace plcbc {

/// The processes one explicit solve is split over (an MPI communicator; apps/mpi_launch.h
/// provides it). Every call is collective: each rank makes the same calls in the same order.
/// The solver holds no MPI code: it sees the ranks only through this.
class RankGroup {
 public:
  virtual ~RankGroup() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  /// Sends out[j] to rank j (out.size() == size()); returns what each rank sent here, by rank.
  virtual std::vector<std::vector<std::uint64_t>> exchange(
      const std::vector<std::vector<std::uint64_t>>& out) const = 0;
  /// The bytes this rank has sent to the others so far.
  virtual std::uint64_t bytes_sent() const = 0;
  /// The seconds this rank has spent in these calls so far: moving the data and waiting for
  /// the slowest rank to reach the call.
  virtual double seconds_in_calls() const = 0;
  /// Element-wise sum over the ranks, on every rank.
  virtual std::vector<std::uint64_t> sum(const std::vector<std::uint64_t>& v) const = 0;
  /// Every rank's value, by rank, on every rank.
  virtual std::vector<double> all_values(double v) const = 0;
  /// Rank 0 receives every rank's bytes, rank after rank (its own first), and hands each to
  /// `take` before it receives the next: it holds one rank's bytes at a time besides what
  /// `take` keeps. The others send theirs and receive nothing.
  virtual void gather_each(std::string mine,
                           const std::function<void(std::string& bytes)>& take) const = 0;
  /// Rank 0's bytes, on every rank.
  virtual void broadcast(std::string& bytes) const = 0;

  std::uint64_t total(std::uint64_t v) const { return sum({v})[0]; }
  bool any(bool v) const { return total(v ? 1 : 0) > 0; }
};

/// The rank that owns active set `b` among `ranks`: it classifies the set, keeps its region and
/// answers for it (a fixed hash, the same on every rank and machine).
inline int owner_of(const ActiveSetBits& b, int ranks) {
  return static_cast<int>(b.hash() % static_cast<std::size_t>(ranks));
}

}  // namespace plcbc
