#include "rl/replay_buffer.h"

#include <torch/torch.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>
#include <vector>

#include "common/errors.h"
#include "rl/archive.h"


namespace plcbc::rl {

ReplayBuffer make_replay_buffer(int64_t n, int64_t m, int64_t n_regions,
                                int64_t capacity_per_region, int64_t n_x) {
  if (n < 1 || m < 1 || n_regions < 1 || capacity_per_region < 1 || n_x < 0)
    throw InputError("replay buffer: sizes must be positive");
  ReplayBuffer b;
  b.n = n;
  b.m = m;
  b.n_x = n_x;
  b.capacity_per_region = capacity_per_region;
  b.pool = torch::zeros({std::min<int64_t>(1024, n_regions * capacity_per_region), b.width()},
                        torch::kDouble);
  b.rows.assign(static_cast<std::size_t>(n_regions), {});
  b.next_overwrite.assign(static_cast<std::size_t>(n_regions), 0);
  return b;
}

namespace {

/// Pool rows `rows` into the batch's columns.
void gather(const ReplayBuffer& buf, const int64_t* rows, int64_t count, Batch& b) {
  const int64_t n = buf.n, m = buf.m, n_x = buf.n_x;
  b.state_action.resize(n + m, count);
  b.next_state.resize(n, count);
  b.reward.resize(count);
  b.not_done.resize(count);
  b.action.resize(m, count);
  b.x.resize(n_x, count);
  b.next_x.resize(n_x, count);
  b.region.resize(static_cast<std::size_t>(count));
  b.next_region.resize(static_cast<std::size_t>(count));
  const double* pool = buf.pool.data_ptr<double>();
  for (int64_t k = 0; k < count; ++k) {
    // Row layout (see the header): [s | u | r | s' | not_done | region | next_region | x | x'].
    const double* p = pool + rows[k] * buf.width();
    for (int64_t i = 0; i < n + m; ++i) b.state_action(i, k) = static_cast<float>(p[i]);
    for (int64_t i = 0; i < m; ++i) b.action(i, k) = p[n + i];
    p += n + m;
    b.reward[k] = static_cast<float>(*p++);
    for (int64_t i = 0; i < n; ++i) b.next_state(i, k) = static_cast<float>(*p++);
    b.not_done[k] = static_cast<float>(*p++);
    b.region[static_cast<std::size_t>(k)] = static_cast<int64_t>(*p++);
    b.next_region[static_cast<std::size_t>(k)] = static_cast<int64_t>(*p++);
    for (int64_t i = 0; i < n_x; ++i) b.x(i, k) = *p++;
    for (int64_t i = 0; i < n_x; ++i) b.next_x(i, k) = *p++;
  }
}

}  // namespace

void add(ReplayBuffer& buf, const Transition& t) {
  if (t.region < 0 || t.region >= static_cast<int64_t>(buf.rows.size()) || t.next_region < 0 ||
      t.next_region >= static_cast<int64_t>(buf.rows.size()))
    throw InputError("replay buffer: region index out of range");
  if (t.state.size() != buf.n || t.next_state.size() != buf.n || t.action.size() != buf.m ||
      t.x.size() != buf.n_x || t.next_x.size() != buf.n_x)
    throw InputError("replay buffer: transition has the wrong state or action size");
  auto& own = buf.rows[static_cast<std::size_t>(t.region)];
  int64_t row;
  if (static_cast<int64_t>(own.size()) < buf.capacity_per_region) {
    if (buf.used == buf.pool.size(0)) {  // grow the shared pool by doubling
      auto bigger = torch::zeros({2 * buf.pool.size(0), buf.width()}, torch::kDouble);
      bigger.narrow(0, 0, buf.used).copy_(buf.pool);
      buf.pool = bigger;
    }
    row = buf.used++;
    own.push_back(row);
  } else {
    auto& pos = buf.next_overwrite[static_cast<std::size_t>(t.region)];
    row = own[static_cast<std::size_t>(pos)];
    pos = (pos + 1) % buf.capacity_per_region;
  }
  double* p = buf.pool.data_ptr<double>() + row * buf.width();
  for (int64_t i = 0; i < buf.n; ++i) *p++ = t.state[i];
  for (int64_t i = 0; i < buf.m; ++i) *p++ = t.action[i];
  *p++ = t.reward;
  for (int64_t i = 0; i < buf.n; ++i) *p++ = t.next_state[i];
  *p++ = t.terminal ? 0.0 : 1.0;
  *p++ = static_cast<double>(t.region);
  *p++ = static_cast<double>(t.next_region);
  for (int64_t i = 0; i < buf.n_x; ++i) *p++ = t.x[i];
  for (int64_t i = 0; i < buf.n_x; ++i) *p++ = t.next_x[i];
}

void sample(const ReplayBuffer& buf, int64_t count, std::mt19937_64& rng, Batch& out) {
  if (buf.used == 0) throw InputError("replay buffer: sampling from an empty buffer");
  thread_local std::vector<int64_t> rows;
  rows.resize(static_cast<std::size_t>(count));
  // Modulo of a 64-bit draw: portable across standard libraries (the bias is < 2^-40).
  for (auto& r : rows) r = static_cast<int64_t>(rng() % static_cast<uint64_t>(buf.used));
  gather(buf, rows.data(), count, out);
}

Batch region_contents(const ReplayBuffer& buf, int64_t region) {
  const auto& own = buf.rows.at(static_cast<std::size_t>(region));
  Batch b;
  gather(buf, own.data(), static_cast<int64_t>(own.size()), b);
  return b;
}

void save_buffer(torch::serialize::OutputArchive& ar, const std::string& key,
                 const ReplayBuffer& buf) {
  torch::serialize::OutputArchive sub;
  sub.write("pool", buf.pool.narrow(0, 0, buf.used).clone());
  std::vector<int64_t> lengths, flat;
  for (const auto& r : buf.rows) {
    lengths.push_back(static_cast<int64_t>(r.size()));
    flat.insert(flat.end(), r.begin(), r.end());
  }
  sub.write("lengths", torch::tensor(lengths, torch::kLong));
  sub.write("rows", torch::tensor(flat, torch::kLong));
  sub.write("next_overwrite", torch::tensor(buf.next_overwrite, torch::kLong));
  ar.write(key, sub);
}

namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// Every size and index of a loaded buffer against the others and the buffer made from the
/// config (`buf`: n, m, regions, capacity); an InputError naming what is wrong otherwise.
/// Indices are used unchecked by add() and sample(), so a bad one would be a crash.
void check_loaded(const ReplayBuffer& buf, const std::string& key, const torch::Tensor& pool,
                  const torch::Tensor& lengths, const torch::Tensor& flat,
                  const torch::Tensor& next) {
  auto bad = [&](const std::string& what) {
    return InputError("checkpoint: replay buffer '" + key + "': " + what);
  };
  const auto n_regions = static_cast<int64_t>(buf.rows.size());
  if (pool.scalar_type() != torch::kDouble || pool.dim() != 2 || pool.size(1) != buf.width())
    throw bad("the pool is not a float64 [rows, " + std::to_string(buf.width()) +
              "] table (state size " + std::to_string(buf.n) + ", action size " +
              std::to_string(buf.m) + " in this config)");
  for (const auto& [t, name, count] : {std::tuple{&lengths, "lengths", n_regions},
                                       {&next, "next_overwrite", n_regions},
                                       {&flat, "rows", pool.size(0)}})
    if (t->scalar_type() != torch::kLong || t->dim() != 1 || t->numel() != count)
      throw bad("'" + std::string(name) + "' must hold " + std::to_string(count) +
                " integers (one per " + (count == n_regions ? "region" : "pool row") +
                "), it holds " + std::to_string(t->numel()));
  const auto* lp = lengths.data_ptr<int64_t>();
  const auto* np = next.data_ptr<int64_t>();
  const auto* fp = flat.data_ptr<int64_t>();
  const int64_t used = pool.size(0);
  int64_t total = 0;
  for (int64_t r = 0; r < n_regions; ++r) {
    if (lp[r] < 0 || lp[r] > buf.capacity_per_region)
      throw bad("region " + std::to_string(r) + " holds " + std::to_string(lp[r]) +
                " transitions, outside [0, " + std::to_string(buf.capacity_per_region) +
                "] (off_policy.buffer_size)");
    const int64_t limit = lp[r] == buf.capacity_per_region ? buf.capacity_per_region : 1;
    if (np[r] < 0 || np[r] >= limit)
      throw bad("region " + std::to_string(r) + "'s write position " + std::to_string(np[r]) +
                " is outside [0, " + std::to_string(limit) + ")");
    total += lp[r];
  }
  if (total != used)
    throw bad("the regions hold " + std::to_string(total) + " transitions but the pool has " +
              std::to_string(used) + " rows");
  // Each pool row in exactly one region's list, and its stored region columns consistent.
  std::vector<char> seen(static_cast<std::size_t>(used), 0);
  const auto* pp = pool.data_ptr<double>();
  // Row layout (see the header): [s | u | r | s' | not_done | region | next_region | x | x'].
  const int64_t w = buf.width(), c_region = 2 * buf.n + buf.m + 2;
  for (int64_t r = 0, at = 0; r < n_regions; ++r) {
    for (int64_t k = 0; k < lp[r]; ++k, ++at) {
      const int64_t row = fp[at];
      if (row < 0 || row >= used || seen[static_cast<std::size_t>(row)]++)
        throw bad("region " + std::to_string(r) + " lists pool row " + std::to_string(row) +
                  (row < 0 || row >= used ? " outside [0, " + std::to_string(used) + ")"
                                          : " that another entry lists too"));
      const double* p = pp + row * w;
      const double nd = p[c_region - 1], reg = p[c_region], next_reg = p[c_region + 1];
      if (reg != static_cast<double>(r) || !(next_reg >= 0 && next_reg < n_regions) ||
          next_reg != std::floor(next_reg) || (nd != 0.0 && nd != 1.0))
        throw bad("pool row " + std::to_string(row) + " of region " + std::to_string(r) +
                  " has region " + number(reg) + ", next region " + number(next_reg) +
                  ", not_done " + number(nd) + " (regions must be in [0, " +
                  std::to_string(n_regions) + "), not_done 0 or 1)");
    }
  }
}

}  // namespace

void load_buffer(torch::serialize::InputArchive& ar, const std::string& key, ReplayBuffer& buf) {
  torch::serialize::InputArchive sub;
  ar.read(key, sub);
  torch::Tensor pool, lengths, flat, next;
  sub.read("pool", pool);
  sub.read("lengths", lengths);
  sub.read("rows", flat);
  sub.read("next_overwrite", next);
  pool = pool.contiguous();
  lengths = lengths.contiguous();
  flat = flat.contiguous();
  next = next.contiguous();
  check_loaded(buf, key, pool, lengths, flat, next);
  buf.used = pool.size(0);
  buf.pool = torch::zeros({std::max<int64_t>(1024, 2 * buf.used), buf.width()}, torch::kDouble);
  buf.pool.narrow(0, 0, buf.used).copy_(pool);
  const auto* lp = lengths.data_ptr<int64_t>();
  const auto* fp = flat.data_ptr<int64_t>();
  const auto* np = next.data_ptr<int64_t>();
  for (std::size_t r = 0; r < buf.rows.size(); ++r) {
    buf.rows[r].assign(fp, fp + lp[r]);
    fp += lp[r];
    buf.next_overwrite[r] = np[r];
  }
}

}  // namespace plcbc::rl
