#include "rl/replay_buffer.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <sstream>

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
      EXPECT_EQ(b.region[i].item<int64_t>(), r);
      const double x = b.state[i][0].item<double>();
      EXPECT_EQ(static_cast<int64_t>(x) % 3, r);
      EXPECT_EQ(b.reward[i][0].item<double>(), 10 * x);
      EXPECT_EQ(b.next_region[i].item<int64_t>(), (static_cast<int64_t>(x) + 1) % 3);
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
  for (int64_t i = 0; i < 4; ++i) xs.push_back(b0.state[i][0].item<double>());
  std::sort(xs.begin(), xs.end());
  EXPECT_EQ(xs, (std::vector<double>{2, 3, 4, 5}));
  const Batch b1 = region_contents(buf, 1);
  for (int64_t i = 0; i < 4; ++i) EXPECT_GE(b1.state[i][0].item<double>(), 100);
}

TEST(ReplayBuffer, TerminalMeansNoBootstrap) {
  auto buf = make_replay_buffer(2, 1, 1, 8);
  auto t = make(1, 0, 0);
  t.terminal = true;
  add(buf, t);
  std::mt19937_64 rng(1);
  EXPECT_EQ(sample(buf, 4, rng).not_done.sum().item<double>(), 0.0);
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
  EXPECT_TRUE(torch::equal(sample(buf, 16, r1).state, sample(back, 16, r2).state));
  add(buf, make(-1, 1, 0));
  add(back, make(-1, 1, 0));
  EXPECT_TRUE(torch::equal(region_contents(buf, 1).state, region_contents(back, 1).state));
}

}  // namespace
}  // namespace plcbc::rl
