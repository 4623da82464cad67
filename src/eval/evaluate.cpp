#include "hns/eval/evaluate.hpp"

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hns/eval/collect.hpp"
#include "hns/eval/runner.hpp"
#include "hns/util/progress.hpp"

namespace hns {

EpisodeOutcome outcome_of(const EpisodeRecord& rec) {
  EpisodeOutcome o;
  o.episode = rec.index;
  o.success = rec.success;
  o.last_capture_s = rec.last_capture_s;
  o.seeker_steps = rec.controller.size();
  for (uint8_t c : rec.controller) o.human_steps += c == 1 ? 1 : 0;
  return o;
}

uint64_t eval_episode_seed(int seed, const Setting& setting, int i) {
  return episode_seed(SeedPurpose::Eval, setting_run_seed(seed, setting), i);
}

SeedResult summarise_seed(int seed, const std::vector<EpisodeOutcome>& outcomes) {
  SeedResult r;
  r.seed = seed;
  r.episodes = static_cast<int>(outcomes.size());
  int successes = 0;
  double capture_sum = 0.0;
  size_t human = 0, total = 0;
  for (const auto& o : outcomes) {
    successes += o.success ? 1 : 0;
    if (o.success) capture_sum += o.last_capture_s;
    human += o.human_steps;
    total += o.seeker_steps;
  }
  r.success_rate = r.episodes ? static_cast<double>(successes) / r.episodes : 0.0;
  r.mean_last_capture_s = successes ? capture_sum / successes : -1.0;
  r.human_share = total ? static_cast<double>(human) / total : 0.0;
  r.outcomes = outcomes;
  return r;
}

void summarise_seeds(EvalResult& result) {
  double sum = 0.0, sq = 0.0;
  for (const auto& s : result.seeds) sum += s.success_rate;
  result.success_mean = sum / result.seeds.size();
  for (const auto& s : result.seeds) sq += (s.success_rate - result.success_mean) * (s.success_rate - result.success_mean);
  result.success_std = std::sqrt(sq / result.seeds.size());
}

EvalResult evaluate(const Config& cfg, const TeamSpec& team, const DeciderFactory& make_decider, const Shard& shard,
                    const EpisodeSink& keep, EvalStats* stats) {
  EvalResult result;
  result.setting = cfg.eval.setting;
  result.policy = team.label;
  result.team = team.team;
  result.shard = shard;
  // The episodes of every seed (of the shard), seed by seed; job_seed[j] is job j's seed.
  const int per_seed = cfg.eval.episodes;
  std::vector<EpisodeJob> jobs;
  std::vector<int> job_seed;
  for (int k = 0; k < cfg.eval.seeds; ++k)
    for (int i = 0; i < per_seed; ++i)
      if (eval_shard_contains(shard, k, per_seed, i)) {
        jobs.push_back({eval_episode_seed(cfg.eval.first_seed + k, result.setting, i), i});
        job_seed.push_back(k);
      }
  Progress progress("eval " + result.setting.name(), static_cast<long>(jobs.size()));
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<EpisodeOutcome> outcomes(jobs.size());
  const long decisions = run_episodes(cfg, team, result.setting, jobs, {make_decider, {}}, [&](int j, EpisodeRecord& record) {
    outcomes[j] = outcome_of(record);
    if (keep) keep(record, job_seed[j]);
    progress.tick();
  });
  for (int k = 0; k < cfg.eval.seeds; ++k) {
    std::vector<EpisodeOutcome> seed_outcomes;
    for (size_t j = 0; j < jobs.size(); ++j)
      if (job_seed[j] == k) seed_outcomes.push_back(outcomes[j]);
    result.seeds.push_back(summarise_seed(cfg.eval.first_seed + k, seed_outcomes));
  }
  progress.finish();
  summarise_seeds(result);
  if (stats) {
    stats->decisions = decisions;
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return result;
}

std::string to_json(const EvalResult& r, const std::string& config_yaml) {
  nlohmann::ordered_json j;
  j["setting"] = r.setting.name();
  j["policy"] = r.policy;
  j["team"] = r.team;
  j["seeds"] = nlohmann::ordered_json::array();
  double share = 0.0;
  for (const auto& s : r.seeds) {
    nlohmann::ordered_json e;
    e["seed"] = s.seed;
    e["episodes"] = s.episodes;
    e["success_rate"] = s.success_rate;
    e["mean_last_capture_s"] = s.mean_last_capture_s;
    if (r.guided) e["human_share"] = s.human_share;
    share += s.human_share / r.seeds.size();
    j["seeds"].push_back(e);
  }
  j["success_mean"] = r.success_mean;
  j["success_std"] = r.success_std;
  if (r.guided) j["human_share"] = share;
  // Every episode's outcome: what hns merge joins shards from.
  if (!r.shard.whole()) j["shard"] = r.shard.text();
  j["episodes"] = nlohmann::ordered_json::array();
  for (const auto& s : r.seeds)
    for (const auto& o : s.outcomes) {
      nlohmann::ordered_json e;
      e["seed"] = s.seed;
      e["episode"] = o.episode;
      e["success"] = o.success;
      e["last_capture_s"] = o.last_capture_s;
      if (r.guided) {
        e["human_steps"] = o.human_steps;
        e["seeker_steps"] = o.seeker_steps;
      }
      j["episodes"].push_back(e);
    }
  j["config"] = config_yaml;
  return j.dump(2) + "\n";
}

std::string format_table(const std::vector<EvalResult>& results) {
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line, "%-8s %-28s %-8s %-16s %-14s\n", "setting", "policy", "team", "success %",
                "last capture s");
  out << line;
  for (const auto& r : results) {
    double capture = 0.0;
    int counted = 0;
    for (const auto& s : r.seeds)
      if (s.mean_last_capture_s >= 0) capture += s.mean_last_capture_s, ++counted;
    char success[32];
    std::snprintf(success, sizeof success, "%.1f +- %.1f", 100 * r.success_mean, 100 * r.success_std);
    std::snprintf(line, sizeof line, "%-8s %-28s %-8s %-16s %-14.1f\n", r.setting.name().c_str(), r.policy.c_str(),
                  r.team.c_str(), success, counted ? capture / counted : -1.0);
    out << line;
  }
  return out.str();
}

}  // namespace hns
