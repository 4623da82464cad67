#include "hns/eval/merge.hpp"

#include <algorithm>
#include <map>

#include "hns/config/compare.hpp"
#include "hns/config/config.hpp"
#include "hns/data/dataset.hpp"
#include "hns/eval/evaluate.hpp"

namespace hns {

namespace {

// The place of an episode in one collect's writing order.
struct WriteOrder {
  std::map<std::string, int> setting_rank;  // collect.settings, in order
  std::pair<int, std::string> key(const std::string& name) const {
    const auto cut = name.rfind('_');
    const auto it = setting_rank.find(name.substr(0, cut));
    return {it == setting_rank.end() ? static_cast<int>(setting_rank.size()) : it->second, name};
  }
};

std::string why_different(const std::string& a, const std::string& b) {
  return first_config_difference(a, b, {}).value_or("its config text");
}

}  // namespace

DatasetMergeSummary merge_datasets(const std::vector<std::string>& inputs, const std::string& out) {
  if (inputs.empty()) throw MergeError("merge: give the shard files");
  std::vector<DatasetReader> readers;
  std::map<std::string, size_t> owner;  // episode name -> input
  for (size_t i = 0; i < inputs.size(); ++i) {
    readers.emplace_back(inputs[i]);
    if (readers[i].config_yaml() != readers[0].config_yaml())
      throw MergeError(inputs[i] + ": made with another config than " + inputs[0] + " (" +
                       why_different(readers[0].config_yaml(), readers[i].config_yaml()) + ")");
    for (const auto& name : readers[i].episodes())
      if (const auto [it, fresh] = owner.emplace(name, i); !fresh)
        throw MergeError(inputs[i] + ": episode " + name + " is also in " + inputs[it->second]);
  }
  Config cfg;
  apply_yaml(cfg, readers[0].config_yaml(), inputs[0] + "'s config");
  WriteOrder order;
  DatasetMergeSummary summary;
  try {
    const auto& settings = cfg.collect.settings.settings();
    for (size_t k = 0; k < settings.size(); ++k) order.setting_rank.emplace(settings[k].name(), static_cast<int>(k));
    summary.expected = static_cast<long>(settings.size()) * cfg.collect.episodes;
  } catch (const std::invalid_argument&) {
  }
  std::vector<std::string> names;
  for (const auto& [name, input] : owner) names.push_back(name);
  std::sort(names.begin(), names.end(), [&](const auto& a, const auto& b) { return order.key(a) < order.key(b); });
  DatasetWriter writer = DatasetWriter::create(out, readers[0].config_yaml());
  for (const auto& name : names) {
    writer.write(readers[owner[name]].read(name));
    ++summary.episodes;
  }
  writer.close();
  return summary;
}

namespace {

// What every part must share: the setting, team, config and what was evaluated.
void check_same_eval(const EvalReport& part, const EvalReport& first, const std::string& path,
                     const std::string& first_path) {
  const EvalResult &a = part.result, &b = first.result;
  auto differ = [&](const std::string& what, const std::string& why = "") {
    throw MergeError(path + ": another " + what + " than " + first_path + why);
  };
  if (a.setting.name() != b.setting.name()) differ("setting");
  if (a.policy != b.policy) differ("policy");
  if (a.team != b.team) differ("team");
  if (part.config_yaml != first.config_yaml)
    differ("config", " (" + why_different(first.config_yaml, part.config_yaml) + ")");
  if (a.policies != b.policies) differ("policies (a run changed between the parts?)");
}

}  // namespace

std::string merge_eval_json(const std::vector<std::string>& inputs) {
  if (inputs.empty()) throw MergeError("merge: give the eval JSON parts");
  std::vector<EvalReport> parts;
  for (const auto& path : inputs) {
    parts.push_back(read_eval_json(path));
    check_same_eval(parts.back(), parts[0], path, inputs[0]);
  }
  Config cfg;
  apply_yaml(cfg, parts[0].config_yaml, inputs[0] + "'s config");
  // (seed, episode) -> outcome, each from one part only.
  std::map<std::pair<int, int>, std::pair<EpisodeOutcome, size_t>> outcomes;
  bool guided = false;
  for (size_t p = 0; p < parts.size(); ++p) {
    guided |= parts[p].result.guided;
    for (const auto& [seed, o] : parts[p].episodes) {
      const std::pair<int, int> id{seed, o.episode};
      if (const auto [it, fresh] = outcomes.emplace(id, std::make_pair(o, p)); !fresh)
        throw MergeError(inputs[p] + ": seed " + std::to_string(id.first) + " episode " + std::to_string(id.second) +
                         " is also in " + inputs[it->second.second]);
    }
  }
  // The parts' metadata; version-1 parts take theirs from the config they ran with.
  EvalResult result;
  const EvalResult& first = parts[0].result;
  result.setting = first.setting;
  result.policy = first.policy;
  result.team = first.team;
  result.precision = first.precision.value_or(cfg.eval.precision);
  result.first_seed = first.first_seed.value_or(cfg.eval.first_seed);
  result.episodes_per_seed = first.episodes_per_seed.value_or(cfg.eval.episodes);
  result.policies = first.policies;
  result.guided = guided;
  for (int k = 0; k < cfg.eval.seeds; ++k) {
    const int seed = cfg.eval.first_seed + k;
    std::vector<EpisodeOutcome> seed_outcomes;
    for (int i = 0; i < cfg.eval.episodes; ++i) {
      const auto it = outcomes.find({seed, i});
      if (it == outcomes.end())
        throw MergeError("merge: seed " + std::to_string(seed) + " episode " + std::to_string(i) +
                         " is in none of the parts (a shard is missing)");
      seed_outcomes.push_back(it->second.first);
    }
    result.seeds.push_back(summarise_seed(seed, seed_outcomes));
  }
  if (outcomes.size() != static_cast<size_t>(cfg.eval.seeds) * cfg.eval.episodes)
    throw MergeError("merge: the parts hold episodes outside the config's seeds");
  summarise_seeds(result);
  return to_json(result, parts[0].config_yaml);
}

}  // namespace hns
