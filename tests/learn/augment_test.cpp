// Symmetry augmentation: the 8 moves are the square's group, a moved stack and its
// moved target vectors agree with the renderer's world-to-pixel convention, and a
// training run with it is seeded and differs from one without.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "hns/learn/samples.hpp"
#include "hns/learn/train.hpp"
#include "hns/util/files.hpp"
#include "learn_helpers.hpp"

namespace hns {
namespace {

// The centre of the lit pixels of one channel, in world metres (columns along x,
// rows against y, the arena's frame); false when nothing is lit.
bool lit_centre(const uint8_t* stack, int channel, int size, double extent, double& x, double& y) {
  const double px = 2 * extent / size;
  double rows = 0, cols = 0, n = 0;
  for (int r = 0; r < size; ++r)
    for (int c = 0; c < size; ++c)
      if (stack[size_t(channel) * size * size + size_t(r) * size + c]) rows += r, cols += c, ++n;
  if (n == 0) return false;
  x = (cols / n + 0.5) * px - extent;
  y = extent - (rows / n + 0.5) * px;
  return true;
}

SampleSet hand_made_samples(Config& cfg) {
  cfg.observation.size = 32;
  EpisodeRecord r = hand_made_episode(12);
  r.obstacles = {};
  return samples_from_records({r}, cfg, 1.0);
}

TEST(Augment, TheEightMovesAreTheSquaresSymmetries) {
  const int size = 5, channels = 2;
  std::vector<uint8_t> in(channels * size * size), once(in.size()), twice(in.size());
  for (size_t i = 0; i < in.size(); ++i) in[i] = static_cast<uint8_t>(i);
  std::set<std::vector<uint8_t>> images;
  for (int k = 0; k < 8; ++k) {
    dihedral_stack(in.data(), once.data(), channels, size, k);
    images.insert(once);
    // Reflections and the half turn undo themselves; k = 5 and 6 are quarter turns.
    dihedral_stack(once.data(), twice.data(), channels, size, k);
    if (k != 5 && k != 6) EXPECT_EQ(twice, in) << k;
    if (k == 5 || k == 6) EXPECT_NE(twice, in) << k;
  }
  EXPECT_EQ(images.size(), 8u);
  std::vector<uint8_t> id(in.size());
  dihedral_stack(in.data(), id.data(), channels, size, 0);
  EXPECT_EQ(id, in);
}

TEST(Augment, AMovedStackShowsTheSeekerWhereItsMovedPositionIs) {
  Config cfg;
  const SampleSet set = hand_made_samples(cfg);
  const double extent = cfg.sim.arena.half_size + cfg.sim.arena.wall_thickness;
  const double px = 2 * extent / cfg.observation.size;
  const size_t i = set.size_n() / 2 + 1;  // a seeker away from the arena's axes
  const int channels = set.frames * 4;
  // The newest frame's self mask is the channel centred on the seeker's position at t.
  int mask = -1;
  for (int ch = 3; ch < channels && mask < 0; ch += 4) {
    double x, y;
    if (lit_centre(set.stack(i), ch, set.size, extent, x, y) &&
        std::hypot(x - set.motion[i][0], y - set.motion[i][1]) < px)
      mask = ch;
  }
  ASSERT_GE(mask, 0);
  std::vector<uint8_t> moved(set.stack_bytes);
  for (int k = 0; k < 8; ++k) {
    dihedral_stack(set.stack(i), moved.data(), channels, set.size, k);
    SampleTargets where{};
    where.own_il[0] = set.motion[i][0];
    where.own_il[1] = set.motion[i][1];
    const SampleTargets to = dihedral_targets(where, k);
    double x, y;
    ASSERT_TRUE(lit_centre(moved.data(), mask, set.size, extent, x, y));
    EXPECT_LT(std::hypot(x - to.own_il[0], y - to.own_il[1]), px) << "k " << k;
  }
}

TEST(Augment, TargetsKeepTheirLengthsAndPaddingItsSentinel) {
  Config cfg;
  const SampleSet set = hand_made_samples(cfg);
  SampleTargets t = set.targets[5];
  t.present[3] = 0;
  t.team[6] = t.team[7] = -30.f;
  t.mates[4] = t.mates[5] = -30.f;
  for (int k = 0; k < 8; ++k) {
    const SampleTargets m = dihedral_targets(t, k);
    EXPECT_NEAR(std::hypot(m.own_long[0], m.own_long[1]), std::hypot(t.own_long[0], t.own_long[1]), 1e-5);
    EXPECT_NEAR(std::hypot(m.team[2], m.team[3]), std::hypot(t.team[2], t.team[3]), 1e-5);
    EXPECT_EQ(m.team[6], -30.f);
    EXPECT_EQ(m.mates[5], -30.f);
  }
}

TEST(Augment, BatchesAreSeededAndUseEveryMove) {
  Config cfg;
  const SampleSet set = hand_made_samples(cfg);
  std::vector<size_t> idx(set.size_n());
  for (size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  const SampleSet a = dihedral_batch(set, idx, 7), b = dihedral_batch(set, idx, 7), c = dihedral_batch(set, idx, 8);
  EXPECT_EQ(a.stacks, b.stacks);
  EXPECT_NE(a.stacks, c.stacks);
  ASSERT_EQ(a.size_n(), set.size_n());
  // Every sample moved by some k: its stack is one of the 8 images of the original.
  std::set<int> moves;
  std::vector<uint8_t> moved(set.stack_bytes);
  for (size_t i = 0; i < idx.size(); ++i)
    for (int k = 0; k < 8; ++k) {
      dihedral_stack(set.stack(i), moved.data(), set.frames * 4, set.size, k);
      const SampleTargets t = dihedral_targets(set.targets[i], k);
      if (std::equal(moved.begin(), moved.end(), a.stack(i)) && t.own_long[0] == a.targets[i].own_long[0] &&
          t.own_long[1] == a.targets[i].own_long[1]) {
        moves.insert(k);
        break;
      }
    }
  EXPECT_EQ(moves.size(), 8u);
}

}  // namespace
}  // namespace hns
