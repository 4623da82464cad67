#pragma once
// Training samples (episode, decision step, seeker) from hns datasets, with
// their frame stacks drawn by the observation builder into a uint8 cache.
//
// No torch here: the cache is plain memory, so it is shared by every method.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hns/config/config.hpp"
#include "hns/sim/trajectory.hpp"

namespace hns {

// The targets of one sample, in world metres (train.targets = relative: minus
// the seeker's own position at t).
struct SampleTargets {
  float own_il[2];      // own position at t + horizon_il
  float own_long[2];    // own position at t + horizon_long
  float team[8];        // all seekers at t + horizon_long, sorted by distance from own, padded
  float mates[6];       // the same without its own pair
  uint8_t present[4];   // 1 where team pair k is a real seeker, 0 where it is padding
  int8_t seeker_of[4];  // which seeker of the episode team pair k is (-1: padding)
};

struct SampleSet {
  int frames = 5, size = 64;
  size_t stack_bytes = 0;            // frames * 4 * size * size
  std::vector<uint8_t> stacks;       // [n, frames*4, size, size]
  std::vector<uint8_t> next_stacks;  // the same seeker's stack at t + 1 (only when asked for)
  std::vector<SampleTargets> targets;
  std::vector<uint8_t> human;        // 1 if a human controlled the seeker at t
  std::vector<int> episode;          // index of the source episode (in load order)
  std::vector<uint8_t> seeker;       // which seeker of it
  std::vector<int> step;             // its decision step t
  // World x, y of the seeker at t and at t - horizon_long (0 early on): diagnostics.
  std::vector<std::array<float, 4>> motion;
  size_t size_n() const { return targets.size(); }
  const uint8_t* stack(size_t i) const { return stacks.data() + i * stack_bytes; }
};

// Targets of seeker s at step t: its own position horizon_il and horizon_long steps
// ahead, and the team's at horizon_long sorted by distance from its own, padded with
// pad_sentinel to max_seekers. From the episode's rollout labels when it has them
// (dataset aggregation), else from where the seekers went.
SampleTargets make_targets(const EpisodeRecord& r, int t, int s, const TrainConfig& cfg);

// Whether (episode seed, t, s) is in the random subset: a pure function of the
// training seed, so any subset is reproducible.
bool in_subset(uint64_t episode_seed, int t, int s, double fraction, int seed);

struct SampleFilter {
  double subset = 1.0;       // keep this random fraction
  bool human_episodes_only = false;
};

// Which episodes of the datasets to load: the first `fraction` of each, or, with
// `minutes` > 0, whole episodes taken in turn from each dataset (episode 0 of every
// dataset, then episode 1, ...) while their sessions' length (EpisodeRecord::
// wall_minutes, the paper's minutes of guidance) sums to at most `minutes`.
struct EpisodeSelection {
  double fraction = 1.0;
  double minutes = 0.0;
};

// (dataset index, episode name) of the selected episodes, in loading order. Throws
// std::runtime_error when the datasets hold less than `minutes` of guidance.
std::vector<std::pair<size_t, std::string>> select_episodes(const std::vector<std::string>& paths,
                                                            const EpisodeSelection& selection);

// Loads the selected complete episodes of the datasets and renders the kept
// samples' frame stacks. Progress on a terminal.
SampleSet load_samples(const std::vector<std::string>& paths, const Config& cfg, const SampleFilter& filter,
                       const EpisodeSelection& selection = {});

// How many samples an episode gives (its kept steps times seekers), without
// rendering: what add_episode keeps, counted.
long count_samples(const EpisodeRecord& r, const Config& cfg, double subset);

// Renders the kept samples of one episode at a time, reusing one renderer (it owns
// a GL context: one sampler per thread).
class EpisodeSampler {
 public:
  explicit EpisodeSampler(const Config& cfg);
  ~EpisodeSampler();
  EpisodeSampler(const EpisodeSampler&) = delete;
  EpisodeSampler& operator=(const EpisodeSampler&) = delete;
  // `samples`: the episode's count_samples, known beforehand (one reservation).
  SampleSet render(const EpisodeRecord& r, int episode_index, double subset, long samples);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Builds a sample set from in-memory records (tests, the robomimic export);
// with_next also keeps each sample's stack one decision step later.
SampleSet samples_from_records(const std::vector<EpisodeRecord>& records, const Config& cfg, double subset,
                               bool with_next = false);

// Symmetry augmentation (train.augment = dihedral, beyond the paper): the square
// arena's 8 rotations and reflections, k in 0..7 (bit 2 transposes the image, bit 0
// mirrors its columns, bit 1 its rows, in that order). A stack [channels, size,
// size] moved by k, and the same move of a sample's target vectors (padded pairs
// keep their sentinel).
void dihedral_stack(const uint8_t* in, uint8_t* out, int channels, int size, int k);
SampleTargets dihedral_targets(const SampleTargets& in, int k);
// The samples `idx` of a set as a new set, each moved by its own k drawn from `seed`.
SampleSet dihedral_batch(const SampleSet& set, const std::vector<size_t>& idx, uint64_t seed);

// A seeded 90/10 split by episode (neighbouring frames of one episode are nearly
// the same, so validation holds out whole episodes): sample indices of each side.
struct Split {
  std::vector<size_t> train, val;
};
Split split_by_episode(const std::vector<int>& episode, double val_fraction, int seed);
// Which of `episodes` episodes validate (1) under that split.
std::vector<uint8_t> validation_mask(int episodes, double val_fraction, int seed);

// One epoch's shuffled batches of a pool: a pure function of the seed.
std::vector<std::vector<size_t>> epoch_batches(std::vector<size_t> pool, int batch, uint64_t seed);

// Fine-tuning (learning.md): each step draws one batch of human-controlled samples
// and one batch of heuristic-controlled samples of the same guided episodes; the
// loss weighs them 0.5 / 0.5. An epoch is one pass over the human samples.
struct BalancedStep {
  std::vector<size_t> human, heuristic;
};
std::vector<BalancedStep> balanced_epoch(const SampleSet& set, const std::vector<size_t>& pool, int batch,
                                         uint64_t seed);

}  // namespace hns
