#include "hns/eval/collect.hpp"

#include <cstdlib>
#include <stdexcept>

#include "hns/data/dataset.hpp"
#include "hns/policy/episode.hpp"
#include "hns/eval/runner.hpp"
#include "hns/eval/teachers.hpp"
#include "hns/util/progress.hpp"

namespace hns {

namespace {

// What a collected episode gets besides its team: the heuristic team's
// perturbations and, with collect.label = rollout, its rollout labels.
EpisodeExtras collect_extras(const Config& cfg, bool heuristic) {
  EpisodeExtras extras;
  if (heuristic) extras.decider = perturber_factory(cfg.collect);
  if (cfg.collect.label == CollectLabel::Rollout) extras.rollout_horizons = rollout_horizons(cfg.train);
  return extras;
}

}  // namespace

EpisodeRecord collect_episode(const Config& cfg, const Setting& setting, uint64_t seed, int index) {
  EpisodeRecord out;
  run_episodes(cfg, heuristic_team(setting), setting, {{seed, index}}, collect_extras(cfg, true),
               [&](int, EpisodeRecord& record) { out = std::move(record); });
  return out;
}

CollectSummary collect(const Config& cfg, const std::string& out, bool resume, const Shard& shard,
                       const TeamForSetting& team_of) {
  if (cfg.collect.policy != "heuristic" && !team_of)
    throw std::invalid_argument("collect.policy: give the team of " + cfg.collect.policy + " (a build with LibTorch loads it)");
  const std::vector<Setting>& settings = cfg.collect.settings.settings();
  const std::string config_yaml = to_yaml(cfg);
  DatasetWriter writer = resume ? DatasetWriter::resume(out, config_yaml) : DatasetWriter::create(out, config_yaml);
  CollectSummary summary;
  Progress progress("collect", shard.size_of(static_cast<long>(settings.size()) * cfg.collect.episodes));
  const EpisodeExtras extras = collect_extras(cfg, !team_of);
  long position = 0;  // in the whole run, for --shard
  for (const Setting& setting : settings) {
    // The episodes this call still has to make.
    const uint64_t run_seed = setting_run_seed(cfg.collect.seed, setting);
    std::vector<EpisodeJob> todo;
    for (int i = 0; i < cfg.collect.episodes; ++i, ++position) {
      if (!shard.contains(position)) continue;
      if (writer.has(episode_name(setting, i))) {
        ++summary.skipped;
        progress.tick();
      } else {
        todo.push_back({episode_seed(SeedPurpose::Collect, run_seed, i), i});
      }
    }
    if (todo.empty()) continue;
    const TeamSpec team = team_of ? team_of(setting) : heuristic_team(setting);
    run_episodes(cfg, team, setting, todo, extras, [&](int, EpisodeRecord& record) {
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
