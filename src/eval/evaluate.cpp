#include "hns/eval/evaluate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hns/eval/collect.hpp"
#include "hns/eval/runner.hpp"
#include "hns/policy/collaboration.hpp"
#include "hns/util/files.hpp"
#include "hns/util/hash.hpp"
#include "hns/util/progress.hpp"

namespace hns {

EpisodeOutcome outcome_of(const EpisodeRecord& rec) {
  EpisodeOutcome o;
  o.episode = rec.index;
  o.success = rec.success;
  o.last_capture_s = rec.last_capture_s;
  o.seeker_steps = rec.controller.size();
  for (uint8_t c : rec.controller) o.human_steps += c == 1 ? 1 : 0;
  o.spread_m = rec.motion.spread_m();
  o.close_in_deg = rec.motion.close_in_deg();
  o.seen_steps = rec.motion.seen_steps;
  o.clustered_steps = rec.motion.clustered_steps;
  return o;
}

namespace {

// The mean of the values some episodes have; none where none has one.
std::optional<double> mean_of(const std::vector<EpisodeOutcome>& outcomes,
                              std::optional<double> EpisodeOutcome::*figure) {
  double sum = 0.0;
  int n = 0;
  for (const EpisodeOutcome& o : outcomes)
    if (o.*figure) sum += *(o.*figure), ++n;
  return n ? std::optional<double>(sum / n) : std::nullopt;
}

}  // namespace

CollaborationSummary summarise_collaboration(const std::vector<EpisodeOutcome>& outcomes) {
  CollaborationSummary c{mean_of(outcomes, &EpisodeOutcome::spread_m), mean_of(outcomes, &EpisodeOutcome::close_in_deg),
                         std::nullopt};
  // Clustered: pooled over every hider-seen step, not averaged per episode.
  long seen = 0, clustered = 0;
  for (const EpisodeOutcome& o : outcomes) seen += o.seen_steps, clustered += o.clustered_steps;
  if (seen) c.clustered_share = static_cast<double>(clustered) / seen;
  return c;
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
  r.collaboration = summarise_collaboration(outcomes);
  r.outcomes = outcomes;
  return r;
}

void summarise_seeds(EvalResult& result) {
  double sum = 0.0, sq = 0.0;
  for (const auto& s : result.seeds) sum += s.success_rate;
  result.success_mean = sum / result.seeds.size();
  for (const auto& s : result.seeds) sq += (s.success_rate - result.success_mean) * (s.success_rate - result.success_mean);
  result.success_std = std::sqrt(sq / result.seeds.size());
  // The game's collaboration: over all its episodes, as each seed's over its own.
  std::vector<EpisodeOutcome> all;
  for (const auto& s : result.seeds) all.insert(all.end(), s.outcomes.begin(), s.outcomes.end());
  result.collaboration = summarise_collaboration(all);
}

EvalResult evaluate(const Config& cfg, const TeamSpec& team, const DeciderFactory& make_decider, const Shard& shard,
                    const EpisodeSink& keep, EvalStats* stats) {
  EvalResult result;
  result.setting = cfg.eval.setting;
  result.policy = team.label;
  result.team = team.team;
  result.precision = cfg.eval.precision;
  result.first_seed = cfg.eval.first_seed;
  result.episodes_per_seed = cfg.eval.episodes;
  if (!team.members.empty()) result.policies = eval_policies(team);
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

namespace {

using Json = nlohmann::ordered_json;

// A learned policy's metadata from its run's config (method and seed only where
// this build reads that config).
EvalPolicy eval_policy(const TeamMember& member) {
  EvalPolicy p{member.name, member.run, {}, {}, {}};
  if (member.run == "heuristic") return p;
  const std::optional<std::string> run = run_folder_of(member.run);
  const std::optional<std::string> yaml = run ? read_file(*run + "/config.yaml") : std::nullopt;
  if (!yaml) return p;
  char digest[17];
  std::snprintf(digest, sizeof digest, "%016llx", static_cast<unsigned long long>(fnv1a(*yaml)));
  p.config_digest = digest;
  try {
    Config cfg;
    apply_yaml(cfg, *yaml, member.run + "'s config");
    p.method = choice_name(cfg.train.method);
    p.train_seed = cfg.train.seed;
  } catch (const ConfigError&) {
  }
  return p;
}

Json policy_json(const EvalPolicy& p) {
  Json j;
  j["name"] = p.name;
  j["run"] = p.run;
  if (p.method) j["method"] = *p.method;
  if (p.train_seed) j["train_seed"] = *p.train_seed;
  if (p.config_digest) j["config_digest"] = *p.config_digest;
  return j;
}

// A figure that may be missing: JSON null where it is.
Json maybe(const std::optional<double>& value) { return value ? Json(*value) : Json(nullptr); }

// The collaboration figures of a seed or of the whole game.
void put_collaboration(Json& j, const CollaborationSummary& c) {
  j["mean_spread_m"] = maybe(c.spread_m);
  j["mean_close_in_deg"] = maybe(c.close_in_deg);
  j["clustered_share"] = maybe(c.clustered_share);
}

}  // namespace

std::vector<EvalPolicy> eval_policies(const TeamSpec& team) {
  std::vector<EvalPolicy> policies;
  std::vector<TeamMember> seen;
  for (const TeamMember& m : team.members) {
    if (std::find(seen.begin(), seen.end(), m) != seen.end()) continue;
    seen.push_back(m);
    policies.push_back(eval_policy(m));
  }
  return policies;
}

std::string to_json(const EvalResult& r, const std::string& config_yaml) {
  nlohmann::ordered_json j;
  j["format"] = "hns-eval";
  j["format_version"] = kEvalFormatVersion;
  j["setting"] = r.setting.name();
  j["policy"] = r.policy;
  j["team"] = r.team;
  // What was evaluated: the arithmetic, the seeds, and each policy's run.
  if (r.precision) j["precision"] = choice_name(*r.precision);
  if (r.first_seed) j["first_seed"] = *r.first_seed;
  if (r.episodes_per_seed) j["episodes_per_seed"] = *r.episodes_per_seed;
  if (r.policies) {
    j["policies"] = Json::array();
    for (const EvalPolicy& p : *r.policies) j["policies"].push_back(policy_json(p));
  }
  j["seeds"] = nlohmann::ordered_json::array();
  double share = 0.0;
  for (const auto& s : r.seeds) {
    nlohmann::ordered_json e;
    e["seed"] = s.seed;
    e["episodes"] = s.episodes;
    e["success_rate"] = s.success_rate;
    e["mean_last_capture_s"] = s.mean_last_capture_s;
    if (r.guided) e["human_share"] = s.human_share;
    put_collaboration(e, s.collaboration);
    share += s.human_share / r.seeds.size();
    j["seeds"].push_back(e);
  }
  j["success_mean"] = r.success_mean;
  j["success_std"] = r.success_std;
  if (r.guided) j["human_share"] = share;
  put_collaboration(j, r.collaboration);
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
      e["spread_m"] = maybe(o.spread_m);
      e["close_in_deg"] = maybe(o.close_in_deg);
      e["seen_steps"] = o.seen_steps;
      e["clustered_steps"] = o.clustered_steps;
      j["episodes"].push_back(e);
    }
  j["config"] = config_yaml;
  return j.dump(2) + "\n";
}

namespace {

// A policy object of the eval JSON.
EvalPolicy read_policy(const Json& j) {
  EvalPolicy p{j.at("name").get<std::string>(), j.at("run").get<std::string>(), {}, {}, {}};
  if (j.contains("method")) p.method = j["method"].get<std::string>();
  if (j.contains("train_seed")) p.train_seed = j["train_seed"].get<int>();
  if (j.contains("config_digest")) p.config_digest = j["config_digest"].get<std::string>();
  return p;
}

// The fields format version 2 adds, where the file has them.
void read_metadata(const Json& j, EvalResult& r) {
  if (j.contains("precision")) {
    r.precision = parse_choice<ActPrecision>(j["precision"].get<std::string>());
    if (!r.precision)
      throw EvalFormatError("precision '" + j["precision"].get<std::string>() + "' is not one of " +
                            choice_list<ActPrecision>());
  }
  if (j.contains("first_seed")) r.first_seed = j["first_seed"].get<int>();
  if (j.contains("episodes_per_seed")) r.episodes_per_seed = j["episodes_per_seed"].get<int>();
  if (!j.contains("policies")) return;
  r.policies.emplace();
  for (const Json& p : j["policies"]) r.policies->push_back(read_policy(p));
}

// A figure that may be missing or null (files from before it, or nothing measured).
std::optional<double> read_maybe(const Json& j, const char* key) {
  if (!j.contains(key) || j[key].is_null()) return std::nullopt;
  return j[key].get<double>();
}

CollaborationSummary read_collaboration(const Json& j) {
  return {read_maybe(j, "mean_spread_m"), read_maybe(j, "mean_close_in_deg"), read_maybe(j, "clustered_share")};
}

// The seed summaries and the episode list.
void read_outcomes(const Json& j, EvalReport& report) {
  EvalResult& r = report.result;
  for (const Json& s : j.value("seeds", Json::array())) {
    SeedResult seed;
    seed.seed = s.at("seed").get<int>();
    seed.episodes = s.at("episodes").get<int>();
    seed.success_rate = s.at("success_rate").get<double>();
    seed.mean_last_capture_s = s.at("mean_last_capture_s").get<double>();
    seed.human_share = s.value("human_share", 0.0);
    seed.collaboration = read_collaboration(s);
    r.seeds.push_back(seed);
  }
  for (const Json& e : j["episodes"]) {
    EpisodeOutcome o;
    o.episode = e.at("episode").get<int>();
    o.success = e.at("success").get<bool>();
    o.last_capture_s = e.at("last_capture_s").get<double>();
    o.human_steps = e.value("human_steps", size_t{0});
    o.seeker_steps = e.value("seeker_steps", size_t{0});
    o.spread_m = read_maybe(e, "spread_m");
    o.close_in_deg = read_maybe(e, "close_in_deg");
    o.seen_steps = e.value("seen_steps", 0);
    o.clustered_steps = e.value("clustered_steps", 0);
    report.episodes.emplace_back(e.at("seed").get<int>(), o);
  }
}

// The whole document; json and parse errors become the caller's one line.
EvalReport read_eval(const Json& j) {
  EvalReport report;
  if (!j.is_object()) throw EvalFormatError("not an hns eval result (not a JSON object)");
  if (j.contains("format") && j["format"] != "hns-eval")
    throw EvalFormatError("not an hns eval result (format '" + j["format"].dump() + "')");
  report.format_version = j.value("format_version", 1);
  if (report.format_version < 1 || report.format_version > kEvalFormatVersion)
    throw EvalFormatError("eval JSON format_version " + std::to_string(report.format_version) +
                          ", this hns reads versions 1 to " + std::to_string(kEvalFormatVersion));
  for (const char* key : {"setting", "policy", "team", "config", "episodes"})
    if (!j.contains(key)) throw EvalFormatError(std::string("not an hns eval result (no '") + key + "')");
  EvalResult& r = report.result;
  r.setting = parse_setting(j["setting"].get<std::string>());
  r.policy = j["policy"].get<std::string>();
  r.team = j["team"].get<std::string>();
  read_metadata(j, r);
  read_outcomes(j, report);
  r.success_mean = j.value("success_mean", 0.0);
  r.success_std = j.value("success_std", 0.0);
  r.guided = j.contains("human_share");
  r.collaboration = read_collaboration(j);
  const std::string shard = j.value("shard", "0/1");
  if (std::sscanf(shard.c_str(), "%d/%d", &r.shard.index, &r.shard.count) != 2 || r.shard.count < 1)
    throw EvalFormatError("shard '" + shard + "' is not K/N");
  report.config_yaml = j["config"].get<std::string>();
  return report;
}

}  // namespace

EvalReport read_eval_json(const std::string& path) {
  const std::optional<std::string> text = read_file(path);
  if (!text) throw EvalFormatError(path + ": cannot read");
  try {
    return read_eval(Json::parse(*text));
  } catch (const Json::exception& e) {
    throw EvalFormatError(path + ": not a readable eval JSON (" + std::string(e.what()) + ")");
  } catch (const EvalFormatError& e) {
    throw EvalFormatError(path + ": " + e.what());
  } catch (const std::invalid_argument& e) {  // a bad setting
    throw EvalFormatError(path + ": " + e.what());
  }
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

std::string format_collaboration(const EvalResult& r) {
  auto figure = [](const std::optional<double>& v, const char* format, double scale = 1.0) {
    char text[32] = "-";
    if (v) std::snprintf(text, sizeof text, format, scale * *v);
    return std::string(text);
  };
  const CollaborationSummary& c = r.collaboration;
  return "seekers while a hider is seen: spread " + figure(c.spread_m, "%.1f m") + ", within " +
         figure(kClusteredM, "%g m") + " " + figure(c.clustered_share, "%.1f%%", 100.0) +
         " of steps; close-in angle at captures " + figure(c.close_in_deg, "%.1f deg") + "\n";
}

}  // namespace hns
