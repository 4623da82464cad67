#include "hns/eval/collect.hpp"

#include <cstdlib>

#include "hns/data/dataset.hpp"
#include "hns/policy/episode.hpp"
#include "hns/eval/teachers.hpp"
#include "hns/util/parallel.hpp"
#include "hns/util/progress.hpp"

namespace hns {

EpisodeRecord collect_episode(const Config& cfg, const Setting& setting, uint64_t seed, int index) {
  Episode episode(cfg.sim, setting, seed, index);
  if (cfg.collect.label == "rollout") episode.label_rollouts(rollout_horizons(cfg.train));
  const DeciderFactory perturb = perturber_factory(cfg.collect);
  const std::unique_ptr<Decider> perturber = perturb ? perturb(episode) : nullptr;
  return play(episode, perturber.get());
}

Shard parse_shard(const std::string& text) {
  // K/N with whole numbers only: strtol on each side, nothing left over.
  const auto number = [&](const std::string& part, long& value) {
    char* end = nullptr;
    value = std::strtol(part.c_str(), &end, 10);
    return !part.empty() && *end == '\0' && part.size() < 10;
  };
  const auto slash = text.find('/');
  long index = 0, count = 0;
  if (slash == std::string::npos || !number(text.substr(0, slash), index) || !number(text.substr(slash + 1), count))
    throw std::invalid_argument("--shard '" + text + "': give K/N, e.g. 0/4");
  if (count < 1 || index < 0 || index >= count)
    throw std::invalid_argument("--shard " + text + ": K must be in 0..N-1 and N at least 1");
  return {static_cast<int>(index), static_cast<int>(count)};
}

CollectSummary collect(const Config& cfg, const std::string& out, bool resume, const Shard& shard) {
  if (cfg.collect.policy != "heuristic")
    throw std::invalid_argument("collect.policy: learned seekers are collected by the learning module");
  const std::vector<Setting> settings = parse_settings(cfg.collect.settings);
  const std::string config_yaml = to_yaml(cfg);
  DatasetWriter writer = resume ? DatasetWriter::resume(out, config_yaml) : DatasetWriter::create(out, config_yaml);
  CollectSummary summary;
  Progress progress("collect", shard.size_of(static_cast<long>(settings.size()) * cfg.collect.episodes));
  long position = 0;  // in the whole run, for --shard
  for (const Setting& setting : settings) {
    // The episodes this call still has to make.
    std::vector<int> todo;
    for (int i = 0; i < cfg.collect.episodes; ++i, ++position) {
      if (!shard.contains(position)) continue;
      if (writer.has(episode_name(setting, i))) {
        ++summary.skipped;
        progress.tick();
      } else {
        todo.push_back(i);
      }
    }
    const uint64_t run_seed = setting_run_seed(cfg.collect.seed, setting);
    parallel_ordered<EpisodeRecord>(
        todo, cfg.run.jobs,
        [&](int i) { return collect_episode(cfg, setting, episode_seed(SeedPurpose::Collect, run_seed, i), i); },
        [&](int, EpisodeRecord& record) {
          writer.write(record);
          ++summary.written;
          summary.successes += record.success ? 1 : 0;
          progress.tick();
        });
  }
  progress.finish();
  writer.close();
  return summary;
}

}  // namespace hns
