#include "rl/replay_buffer.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <sstream>
#include <string>

#include "common/errors.h"

namespace plcbc::rl {
namespace {

Transition make(double x, int64_t region, int64_t next_region) {
  Transition t;
  t.state = Eigen::VectorXd::Constant(2, x);
  t.action = Eigen::VectorXd::Constant(1, -x);
  t.reward = 10 * x;
  t.next_state = Eigen::VectorXd::Constant(2, x + 0.5);
  t.region = region;
  t.next_region = next_region;
  return t;
}

TEST(ReplayBuffer, TransitionsGoToTheBufferOfTheirRegion) {
  auto buf = make_replay_buffer(2, 1, 3, 100);
  for (int i = 0; i < 30; ++i) add(buf, make(i, i % 3, (i + 1) % 3));
  EXPECT_EQ(buf.size(), 30);
  for (int64_t r = 0; r < 3; ++r) {
    ASSERT_EQ(buf.region_size(r), 10);
    const Batch b = region_contents(buf, r);
    for (int64_t i = 0; i < 10; ++i) {
      EXPECT_EQ(b.region[i], r);
      const double x = b.state_action(0, i);
      EXPECT_EQ(static_cast<int64_t>(x) % 3, r);
      EXPECT_EQ(b.reward[i], static_cast<float>(10 * x));
      EXPECT_EQ(b.action(0, i), -x);
      EXPECT_EQ(b.next_region[i], (static_cast<int64_t>(x) + 1) % 3);
    }
  }
}

TEST(ReplayBuffer, FullRegionReplacesItsOwnOldestOnly) {
  auto buf = make_replay_buffer(2, 1, 2, 4);
  for (int i = 0; i < 4; ++i) add(buf, make(100 + i, 1, 1));
  for (int i = 0; i < 6; ++i) add(buf, make(i, 0, 0));  // region 0 overflows by 2
  EXPECT_EQ(buf.region_size(0), 4);
  EXPECT_EQ(buf.region_size(1), 4);
  const Batch b0 = region_contents(buf, 0);
  std::vector<double> xs;
  for (int64_t i = 0; i < 4; ++i) xs.push_back(b0.state_action(0, i));
  std::sort(xs.begin(), xs.end());
  EXPECT_EQ(xs, (std::vector<double>{2, 3, 4, 5}));
  const Batch b1 = region_contents(buf, 1);
  for (int64_t i = 0; i < 4; ++i) EXPECT_GE(b1.state_action(0, i), 100);
}

TEST(ReplayBuffer, TerminalMeansNoBootstrap) {
  auto buf = make_replay_buffer(2, 1, 1, 8);
  auto t = make(1, 0, 0);
  t.terminal = true;
  add(buf, t);
  std::mt19937_64 rng(1);
  Batch b;
  sample(buf, 4, rng, b);
  EXPECT_EQ(b.not_done.sum(), 0.0f);
}

TEST(ReplayBuffer, CheckpointRoundTripSamplesTheSame) {
  auto buf = make_replay_buffer(2, 1, 2, 900);
  for (int i = 0; i < 2000; ++i) add(buf, make(i, i % 2, 0));  // grows the pool, wraps regions
  torch::serialize::OutputArchive out;
  save_buffer(out, "b", buf);
  std::ostringstream bytes;
  out.save_to(bytes);
  std::istringstream in_bytes(bytes.str());
  torch::serialize::InputArchive in;
  in.load_from(in_bytes);
  auto back = make_replay_buffer(2, 1, 2, 900);
  load_buffer(in, "b", back);
  std::mt19937_64 r1(5), r2(5);
  Batch b1, b2;
  sample(buf, 16, r1, b1);
  sample(back, 16, r2, b2);
  EXPECT_EQ(b1.state_action, b2.state_action);
  EXPECT_EQ(b1.region, b2.region);
  add(buf, make(-1, 1, 0));
  add(back, make(-1, 1, 0));
  EXPECT_EQ(region_contents(buf, 1).state_action, region_contents(back, 1).state_action);
}

/// A saved buffer's four tensors, to be altered one at a time and loaded back.
struct SavedBuffer {
  torch::Tensor pool, lengths, rows, next;

  explicit SavedBuffer(const ReplayBuffer& buf) {
    torch::serialize::OutputArchive out;
    save_buffer(out, "b", buf);
    std::ostringstream bytes;
    out.save_to(bytes);
    std::istringstream in_bytes(bytes.str());
    torch::serialize::InputArchive in;
    in.load_from(in_bytes);
    torch::serialize::InputArchive sub;
    in.read("b", sub);
    sub.read("pool", pool);
    sub.read("lengths", lengths);
    sub.read("rows", rows);
    sub.read("next_overwrite", next);
  }
  /// load_buffer of these tensors into a buffer made as make_replay_buffer(2, 1, regions, cap):
  /// "" if accepted, else the InputError's message.
  std::string load_into(int64_t regions, int64_t capacity) const {
    torch::serialize::OutputArchive sub, out;
    sub.write("pool", pool);
    sub.write("lengths", lengths);
    sub.write("rows", rows);
    sub.write("next_overwrite", next);
    out.write("b", sub);
    std::ostringstream bytes;
    out.save_to(bytes);
    std::istringstream in_bytes(bytes.str());
    torch::serialize::InputArchive in;
    in.load_from(in_bytes);
    auto buf = make_replay_buffer(2, 1, regions, capacity);
    try {
      load_buffer(in, "b", buf);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
};

/// Two regions of capacity 4: region 0 full and wrapped (write position 1), region 1 with 2.
ReplayBuffer small_buffer() {
  auto buf = make_replay_buffer(2, 1, 2, 4);
  for (int i = 0; i < 5; ++i) add(buf, make(i, 0, 1));
  for (int i = 0; i < 2; ++i) add(buf, make(10 + i, 1, 0));
  return buf;
}

void expect_refused(const SavedBuffer& s, const std::string& fragment, int64_t regions = 2,
                    int64_t capacity = 4) {
  const std::string msg = s.load_into(regions, capacity);
  EXPECT_NE(msg.find(fragment), std::string::npos) << "message: '" << msg << "'";
}

TEST(ReplayBufferCheckpoint, AnUnalteredBufferLoads) {
  EXPECT_EQ(SavedBuffer(small_buffer()).load_into(2, 4), "");
}

TEST(ReplayBufferCheckpoint, SizesAgainstTheConfigAreChecked) {
  const SavedBuffer s(small_buffer());
  expect_refused(s, "one per region", 3, 4);                       // another law (3 regions)
  expect_refused(s, "holds 4 transitions, outside [0, 3]", 2, 3);  // smaller buffer_size
  SavedBuffer wide = s;
  wide.pool = torch::zeros({6, 11}, torch::kDouble);  // rows of another width: another n or m
  expect_refused(wide, "state size 2");
}

TEST(ReplayBufferCheckpoint, AlteredLengthsAndPositionsAreRefused) {
  const SavedBuffer good(small_buffer());
  SavedBuffer s = good;
  s.lengths = torch::tensor(std::vector<int64_t>{4, 3}, torch::kLong);  // 7 listed, 6 rows
  expect_refused(s, "the regions hold 7 transitions but the pool has 6 rows");
  s = good;
  s.lengths = torch::tensor(std::vector<int64_t>{-2, 8}, torch::kLong);
  expect_refused(s, "region 0 holds -2");
  s = good;
  s.next = torch::tensor(std::vector<int64_t>{4, 0}, torch::kLong);  // ring of 4: 0..3
  expect_refused(s, "write position 4 is outside [0, 4)");
  s = good;
  s.next = torch::tensor(std::vector<int64_t>{1, 1}, torch::kLong);  // region 1 is not full
  expect_refused(s, "region 1's write position 1 is outside [0, 1)");
  s = good;
  s.next = torch::tensor(std::vector<double>{1, 0}, torch::kDouble);
  expect_refused(s, "'next_overwrite' must hold 2 integers");
}

TEST(ReplayBufferCheckpoint, AlteredRowIndicesAndRegionColumnsAreRefused) {
  const SavedBuffer good(small_buffer());
  SavedBuffer s = good;
  s.rows = good.rows.clone();
  s.rows[0] = 1000;
  expect_refused(s, "lists pool row 1000 outside [0, 6)");
  s.rows = good.rows.clone();
  s.rows[0] = s.rows[1].item<int64_t>();
  expect_refused(s, "that another entry lists too");
  s.rows = good.rows;
  s.pool = good.pool.clone();
  s.pool[0][2 * 2 + 1 + 3] = 7.0;  // next_region column of row 0 (width 2n+m+4 = 9)
  expect_refused(s, "next region 7");
  s.pool = good.pool.clone();
  s.pool[0][2 * 2 + 1 + 2] = 1.0;  // row 0 claims region 1 but region 0 lists it
  expect_refused(s, "pool row 0 of region 0 has region 1");
}

}  // namespace
}  // namespace plcbc::rl
