// Symmetry augmentation (beyond the paper): the square arena's rules are the same
// under its 8 rotations and reflections, so a frame stack and its targets moved by
// one of them are another correct sample.
#include <cstring>

#include "hns/learn/samples.hpp"
#include "hns/sim/rng.hpp"

namespace hns {

// A pixel's row and column after transform k (bit 2: transpose, then bit 0: mirror
// the columns, then bit 1: mirror the rows). Columns run along world x and rows
// against world y, both about the arena's centre.
static void move_pixel(int k, int size, int& row, int& col) {
  if (k & 4) std::swap(row, col);
  if (k & 1) col = size - 1 - col;
  if (k & 2) row = size - 1 - row;
}

void dihedral_stack(const uint8_t* in, uint8_t* out, int channels, int size, int k) {
  const size_t plane = size_t(size) * size;
  for (int r = 0; r < size; ++r)
    for (int c = 0; c < size; ++c) {
      int row = r, col = c;
      move_pixel(k, size, row, col);
      const size_t from = size_t(r) * size + c, to = size_t(row) * size + col;
      for (int ch = 0; ch < channels; ++ch) out[ch * plane + to] = in[ch * plane + from];
    }
}

// The same move of a world vector: a transpose of the image sends (x, y) to
// (-y, -x); mirrored columns negate x, mirrored rows negate y.
static void move_vector(int k, float& x, float& y) {
  if (k & 4) {
    const float t = x;
    x = -y;
    y = -t;
  }
  if (k & 1) x = -x;
  if (k & 2) y = -y;
}

SampleTargets dihedral_targets(const SampleTargets& in, int k) {
  SampleTargets out = in;
  move_vector(k, out.own_il[0], out.own_il[1]);
  move_vector(k, out.own_long[0], out.own_long[1]);
  // Padded pairs keep their sentinel (they are not positions).
  for (int p = 0; p < 4; ++p)
    if (in.present[p]) move_vector(k, out.team[2 * p], out.team[2 * p + 1]);
  for (int p = 0; p < 3; ++p)
    if (in.present[p + 1]) move_vector(k, out.mates[2 * p], out.mates[2 * p + 1]);
  return out;
}

SampleSet dihedral_batch(const SampleSet& set, const std::vector<size_t>& idx, uint64_t seed) {
  SampleSet b;
  b.frames = set.frames;
  b.size = set.size;
  b.stack_bytes = set.stack_bytes;
  b.stacks.resize(idx.size() * set.stack_bytes);
  Rng rng(seed);
  for (size_t i = 0; i < idx.size(); ++i) {
    const size_t j = idx[i];
    const int k = static_cast<int>(rng.next() % 8);
    dihedral_stack(set.stack(j), b.stacks.data() + i * set.stack_bytes, set.frames * 4, set.size, k);
    b.targets.push_back(dihedral_targets(set.targets[j], k));
    b.human.push_back(set.human[j]);
    b.episode.push_back(set.episode[j]);
    b.seeker.push_back(set.seeker[j]);
    b.step.push_back(set.step[j]);
  }
  return b;
}

}  // namespace hns
