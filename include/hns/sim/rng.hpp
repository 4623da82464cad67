#pragma once
// Deterministic random numbers, split per purpose, episode and agent.
//
// No std::random_device and no std:: distributions (their output differs between
// standard libraries): xoshiro256** seeded through SplitMix64, with our own
// uniform mapping, gives the same numbers on every platform.
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace hns {

// SplitMix64 finaliser: a good 64-bit mix, used to derive independent seeds.
constexpr uint64_t mix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// A child seed: (parent, tag) -> seed. Different tags give independent streams.
constexpr uint64_t derive_seed(uint64_t parent, uint64_t tag) { return mix64(mix64(parent) ^ mix64(tag + 0x5851F42D4C957F2Dull)); }

// Seed streams never overlap across purposes: collect, human guidance and evaluation
// episodes draw from different streams even for equal run seeds.
enum class SeedPurpose : uint64_t { Collect = 1, Human = 2, Eval = 3, Bench = 4, Test = 5 };

// The seed of episode `index` of a run: any episode can be re-run alone from it.
constexpr uint64_t episode_seed(SeedPurpose purpose, uint64_t run_seed, uint64_t index) {
  return derive_seed(derive_seed(static_cast<uint64_t>(purpose), run_seed), index);
}

class Rng {
 public:
  explicit Rng(uint64_t seed) {
    for (auto& word : s_) word = seed = mix64(seed);
  }
  uint64_t next() {
    const uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  // Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n).
  int below(int n) { return static_cast<int>(uniform() * n); }
  // Standard normal (Box-Muller on our own uniforms; two draws per value).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]: the log stays finite
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4];
};

// Fisher-Yates with our own uniform mapping (std::shuffle differs between libraries).
template <class T>
void shuffle(std::vector<T>& items, Rng& rng) {
  for (size_t i = items.size(); i > 1; --i) std::swap(items[i - 1], items[static_cast<size_t>(rng.uniform() * i)]);
}

}  // namespace hns
