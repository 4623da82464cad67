#include "stream.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <mutex>
#include <numeric>
#include <tuple>

#include "hns/data/dataset.hpp"
#include "hns/sim/rng.hpp"
#include "hns/util/parallel.hpp"
#include "hns/util/progress.hpp"

namespace hns {

// The process's peak resident memory so far (the kernel's high-water mark).
long peak_rss_mib() {
  struct rusage usage {};
  ::getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024;
}

// Bytes of memory this process may still take (MemAvailable), or 0 if unknown.
double available_memory() {
  std::ifstream meminfo("/proc/meminfo");
  std::string line;
  double kib = 0;
  while (std::getline(meminfo, line))
    if (std::sscanf(line.c_str(), "MemAvailable: %lf kB", &kib) == 1) return kib * 1024.0;
  return 0;
}

std::string memory_text(double bytes) {
  char text[32];
  if (bytes < 1024.0 * 1024.0 * 1024.0)
    std::snprintf(text, sizeof text, "%.1f MiB", bytes / (1024.0 * 1024.0));
  else
    std::snprintf(text, sizeof text, "%.2f GiB", bytes / (1024.0 * 1024.0 * 1024.0));
  return text;
}

long EpisodeCatalog::samples() const {
  long n = 0;
  for (const auto& e : episodes) n += e.samples;
  return n;
}

EpisodeCatalog catalog_episodes(const std::vector<std::string>& paths, const Config& cfg, double subset,
                                const EpisodeSelection& selection) {
  EpisodeCatalog catalog;
  catalog.paths = paths;
  catalog.stack_bytes = static_cast<size_t>(cfg.observation.frames) * 4 * cfg.observation.size * cfg.observation.size;
  std::vector<DatasetReader> readers;
  for (const auto& path : paths) readers.emplace_back(path);
  const auto selected = select_episodes(paths, selection);
  Progress progress("count samples", static_cast<long>(selected.size()));
  for (size_t k = 0; k < selected.size(); ++k) {
    const auto& [dataset, name] = selected[k];
    const EpisodeRecord r = readers[dataset].read(name);
    catalog.episodes.push_back({dataset, name, static_cast<int>(k), count_samples(r, cfg, subset)});
    progress.tick();
  }
  progress.finish();
  return catalog;
}

// ---- sample sets as a buffer ------------------------------------------------

namespace {

// A sample set's per-sample columns besides the stacks, listed once: every buffer
// operation below treats them alike.
template <class Set>
auto columns(Set& s) {
  return std::tie(s.targets, s.human, s.episode, s.seeker, s.step, s.motion);
}

// f(column of `to`, the same column of `from`) for every column.
template <class F>
void zip_columns(SampleSet& to, const SampleSet& from, F f) {
  std::apply([&](auto&... dst) { std::apply([&](const auto&... src) { (f(dst, src), ...); }, columns(from)); },
             columns(to));
}

template <class F>
void each_column(SampleSet& s, F f) {
  std::apply([&](auto&... column) { (f(column), ...); }, columns(s));
}

// Appends sample i of `from` to `to`.
void append_sample(const SampleSet& from, size_t i, SampleSet& to) {
  to.stacks.insert(to.stacks.end(), from.stack(i), from.stack(i) + from.stack_bytes);
  zip_columns(to, from, [i](auto& dst, const auto& src) { dst.push_back(src[i]); });
}

// Sample j of `to` becomes sample i of `from` (the same shapes).
void overwrite_sample(SampleSet& to, size_t j, const SampleSet& from, size_t i) {
  std::memcpy(to.stacks.data() + j * to.stack_bytes, from.stack(i), from.stack_bytes);
  zip_columns(to, from, [i, j](auto& dst, const auto& src) { dst[j] = src[i]; });
}

void pop_sample(SampleSet& s) {
  s.stacks.resize(s.stacks.size() - s.stack_bytes);
  each_column(s, [](auto& column) { column.pop_back(); });
}

void clear_samples(SampleSet& s) {
  s.stacks.clear();
  each_column(s, [](auto& column) { column.clear(); });
}

SampleSet shaped_like(const Config& cfg, size_t capacity) {
  SampleSet s;
  s.frames = cfg.observation.frames;
  s.size = cfg.observation.size;
  s.stack_bytes = static_cast<size_t>(s.frames) * 4 * s.size * s.size;
  s.stacks.reserve(capacity * s.stack_bytes);
  return s;
}

}  // namespace

// ---- the stream -------------------------------------------------------------

SampleStream::SampleStream(const EpisodeCatalog& catalog, std::vector<StreamEpisode> episodes, const Config& cfg,
                           double subset, int buffer_samples, int workers)
    : episodes_(std::move(episodes)),
      cfg_(cfg),
      subset_(subset),
      buffer_samples_(std::max(1, buffer_samples)),
      workers_(std::max(1, workers)) {
  for (const auto& path : catalog.paths) readers_.push_back(std::make_unique<DatasetReader>(path));
  for (const auto& e : episodes_) samples_ += e.samples;
}

SampleStream::~SampleStream() = default;

void SampleStream::for_each_episode(const std::vector<size_t>& order, const std::function<bool(SampleSet&)>& consume) {
  std::mutex io;  // HDF5 reads one at a time (the library is not thread-safe)
  std::vector<int> slots(order.size());
  std::iota(slots.begin(), slots.end(), 0);
  // On worker threads even for one (training overlaps the rendering), a few episodes
  // ahead of the consumer: enough to keep it fed, bounded in memory.
  parallel_ordered_with<EpisodeSampler, SampleSet>(
      slots, workers_, {true, static_cast<size_t>(2 * workers_)},
      [this] { return std::make_unique<EpisodeSampler>(cfg_); },  // its own GL context, on its thread
      [&](EpisodeSampler& sampler, int slot) {
        const StreamEpisode& e = episodes_[order[slot]];
        EpisodeRecord record;
        {
          std::lock_guard read_lock(io);
          record = readers_[e.dataset]->read(e.name);
        }
        return sampler.render(record, e.index, subset_, e.samples);
      },
      [&](int, SampleSet& samples) { return consume(samples); });
}

void SampleStream::for_each_batch(uint64_t seed, bool shuffle, int batch,
                                  const std::function<bool(const SampleSet&)>& visit) {
  std::vector<size_t> order(episodes_.size());
  std::iota(order.begin(), order.end(), 0);
  Rng order_rng(derive_seed(seed, 1)), draw(derive_seed(seed, 2));
  if (shuffle) hns::shuffle(order, order_rng);
  const size_t capacity = static_cast<size_t>(buffer_samples_), batch_size = static_cast<size_t>(std::max(1, batch));
  SampleSet buffer = shaped_like(cfg_, shuffle ? capacity : 0), out = shaped_like(cfg_, batch_size);
  bool going = true;
  // A full batch goes to the visitor at once.
  auto take = [&](const SampleSet& from, size_t i) {
    append_sample(from, i, out);
    if (out.size_n() < batch_size) return;
    going = visit(out);
    clear_samples(out);
  };
  for_each_episode(order, [&](SampleSet& episode) {
    for (size_t i = 0; i < episode.size_n() && going; ++i) {
      if (!shuffle) {
        take(episode, i);
      } else if (buffer.size_n() < capacity) {
        append_sample(episode, i, buffer);
      } else {
        // A random sample of the full buffer leaves; the new one takes its place.
        const size_t j = static_cast<size_t>(draw.uniform() * static_cast<double>(capacity));
        take(buffer, j);
        overwrite_sample(buffer, j, episode, i);
      }
    }
    return going;
  });
  // The buffer drains at random, then the last, smaller batch.
  while (going && buffer.size_n() > 0) {
    const size_t j = static_cast<size_t>(draw.uniform() * static_cast<double>(buffer.size_n()));
    take(buffer, j);
    if (j + 1 < buffer.size_n()) overwrite_sample(buffer, j, buffer, buffer.size_n() - 1);
    pop_sample(buffer);
  }
  if (going && out.size_n() > 0) visit(out);
}

}  // namespace hns
