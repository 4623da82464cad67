#include "hns/eval/evaluate.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hns/eval/collect.hpp"
#include "hns/util/parallel.hpp"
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

EvalResult evaluate(const Config& cfg, const DeciderFactory& make_decider, const std::string& policy_name,
                    const Shard& shard, const EpisodeSink& keep) {
  EvalResult result;
  result.shard = shard;
  result.setting = parse_setting(cfg.eval.setting);
  result.policy = policy_name;
  result.team = cfg.eval.team.empty() ? "single" : cfg.eval.team;
  const int per_seed = cfg.eval.episodes;
  Progress progress("eval " + result.setting.name(), shard.size_of(static_cast<long>(per_seed) * cfg.eval.seeds));
  for (int k = 0; k < cfg.eval.seeds; ++k) {
    const int seed = cfg.eval.first_seed + k;
    std::vector<int> items;
    for (int i = 0; i < per_seed; ++i)
      if (eval_shard_contains(shard, k, per_seed, i)) items.push_back(i);
    std::vector<EpisodeOutcome> outcomes;
    parallel_ordered<EpisodeRecord>(
        items, cfg.run.jobs,
        [&](int i) {
          Episode episode(cfg.sim, result.setting, eval_episode_seed(seed, result.setting, i), i);
          std::unique_ptr<Decider> decider = make_decider ? make_decider(episode) : nullptr;
          return play(episode, decider.get());
        },
        [&](int, EpisodeRecord& record) {
          outcomes.push_back(outcome_of(record));
          if (keep) keep(record, k);
          progress.tick();
        });
    result.seeds.push_back(summarise_seed(seed, outcomes));
  }
  progress.finish();
  summarise_seeds(result);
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
