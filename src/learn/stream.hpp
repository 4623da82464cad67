#pragma once
// Training samples streamed from the datasets on disk: worker threads read episode
// records and render their frame stacks, a shuffle buffer of a bounded number of
// samples mixes them, and batches are drawn from it. Memory is set by the buffer
// (and the few episodes rendered ahead), not by the data, so a dataset of any size
// trains (train.samples: stream).
//
// Deterministic for a seed whatever the worker count: episodes enter the buffer in
// the order the seed gives, however the workers finish them.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "hns/config/config.hpp"
#include "hns/learn/samples.hpp"

namespace hns {

class DatasetReader;

// One episode a stream may read: its dataset, name, index (in selection order) and
// how many samples it gives.
struct StreamEpisode {
  size_t dataset = 0;
  std::string name;
  int index = 0;
  long samples = 0;
};

// The selected episodes of a set of datasets with their sample counts, read once
// (poses only): the set's size, known before any stack is rendered.
struct EpisodeCatalog {
  std::vector<std::string> paths;
  std::vector<StreamEpisode> episodes;
  size_t stack_bytes = 0;
  long samples() const;
  // Bytes the set's stacks take in memory (samples x stack bytes).
  double stack_memory() const { return static_cast<double>(samples()) * static_cast<double>(stack_bytes); }
};
EpisodeCatalog catalog_episodes(const std::vector<std::string>& paths, const Config& cfg, double subset,
                                const EpisodeSelection& selection = {});

class SampleStream {
 public:
  // Streams `episodes` of the catalog's datasets (the training or the validation
  // episodes); `buffer_samples` bounds the shuffle buffer, `workers` render threads.
  SampleStream(const EpisodeCatalog& catalog, std::vector<StreamEpisode> episodes, const Config& cfg, double subset,
               int buffer_samples, int workers);
  ~SampleStream();
  SampleStream(const SampleStream&) = delete;
  SampleStream& operator=(const SampleStream&) = delete;

  long samples() const { return samples_; }
  long batches(int batch) const { return (samples_ + batch - 1) / batch; }

  // Hands every sample once, in batches of `batch` (the last may be smaller), to
  // `visit` as a sample set of its own; `visit` returns false to stop early. With
  // `shuffle`, episodes come in an order drawn from `seed` and samples leave the
  // buffer at random; without, both keep their order (validation).
  void for_each_batch(uint64_t seed, bool shuffle, int batch, const std::function<bool(const SampleSet&)>& visit);

 private:
  // Renders the episodes in `order` on the workers and hands each one's samples to
  // `consume` in that order; stops when `consume` returns false.
  void for_each_episode(const std::vector<size_t>& order, const std::function<bool(SampleSet&)>& consume);

  std::vector<std::unique_ptr<DatasetReader>> readers_;
  std::vector<StreamEpisode> episodes_;
  Config cfg_;
  double subset_;
  int buffer_samples_, workers_;
  long samples_ = 0;
};

// The process's peak resident memory so far (MiB), the memory it may still take
// (bytes, MemAvailable; 0 if unknown), and an amount of bytes as text.
long peak_rss_mib();
double available_memory();
std::string memory_text(double bytes);

}  // namespace hns
