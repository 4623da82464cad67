#include "stream.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <map>
#include <mutex>
#include <numeric>
#include <thread>

#include "hns/data/dataset.hpp"
#include "hns/sim/rng.hpp"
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

void append_sample(const SampleSet& from, size_t i, SampleSet& to) {
  to.stacks.insert(to.stacks.end(), from.stack(i), from.stack(i) + from.stack_bytes);
  to.targets.push_back(from.targets[i]);
  to.human.push_back(from.human[i]);
  to.episode.push_back(from.episode[i]);
  to.seeker.push_back(from.seeker[i]);
  to.step.push_back(from.step[i]);
  to.motion.push_back(from.motion[i]);
}

namespace {

// Sample j of `to` becomes sample i of `from` (the same shapes).
void overwrite_sample(SampleSet& to, size_t j, const SampleSet& from, size_t i) {
  std::memcpy(to.stacks.data() + j * to.stack_bytes, from.stack(i), from.stack_bytes);
  to.targets[j] = from.targets[i];
  to.human[j] = from.human[i];
  to.episode[j] = from.episode[i];
  to.seeker[j] = from.seeker[i];
  to.step[j] = from.step[i];
  to.motion[j] = from.motion[i];
}

void pop_sample(SampleSet& s) {
  s.stacks.resize(s.stacks.size() - s.stack_bytes);
  s.targets.pop_back();
  s.human.pop_back();
  s.episode.pop_back();
  s.seeker.pop_back();
  s.step.pop_back();
  s.motion.pop_back();
}

void clear_samples(SampleSet& s) {
  s.stacks.clear();
  s.targets.clear();
  s.human.clear();
  s.episode.clear();
  s.seeker.clear();
  s.step.clear();
  s.motion.clear();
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
  std::mutex mutex, io;  // io: HDF5 reads one at a time (the library is not thread-safe)
  std::condition_variable changed;
  std::map<size_t, SampleSet> finished;
  size_t next_to_start = 0, next_to_consume = 0;
  bool stop = false;
  std::exception_ptr error;
  // A few episodes rendered ahead of the consumer: enough to keep it fed, bounded in memory.
  const size_t ahead = static_cast<size_t>(2 * workers_);

  auto worker = [&] {
    try {
      EpisodeSampler sampler(cfg_);  // its own GL context, on this thread
      for (;;) {
        size_t slot;
        {
          std::unique_lock lock(mutex);
          changed.wait(lock, [&] {
            return stop || error || next_to_start >= order.size() || next_to_start < next_to_consume + ahead;
          });
          if (stop || error || next_to_start >= order.size()) return;
          slot = next_to_start++;
        }
        const StreamEpisode& e = episodes_[order[slot]];
        EpisodeRecord record;
        {
          std::lock_guard read_lock(io);
          record = readers_[e.dataset]->read(e.name);
        }
        SampleSet samples = sampler.render(record, e.index, subset_);
        std::lock_guard lock(mutex);
        finished.emplace(slot, std::move(samples));
        changed.notify_all();
      }
    } catch (...) {
      std::lock_guard lock(mutex);
      if (!error) error = std::current_exception();
      changed.notify_all();
    }
  };
  std::vector<std::thread> threads;
  for (int w = 0; w < std::min<int>(workers_, static_cast<int>(order.size())); ++w) threads.emplace_back(worker);
  auto finish = [&] {
    {
      std::lock_guard lock(mutex);
      stop = true;
    }
    changed.notify_all();
    for (auto& t : threads) t.join();
  };
  try {
    for (; next_to_consume < order.size();) {
      SampleSet samples;
      {
        std::unique_lock lock(mutex);
        changed.wait(lock, [&] { return error || finished.count(next_to_consume); });
        if (error) break;
        samples = std::move(finished.at(next_to_consume));
        finished.erase(next_to_consume);
        ++next_to_consume;
      }
      changed.notify_all();
      if (!consume(samples)) break;
    }
  } catch (...) {
    finish();
    throw;
  }
  finish();
  if (error) std::rethrow_exception(error);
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
