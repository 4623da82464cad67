#include "hns/config/compare.hpp"

#include "hns/config/config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <map>

namespace hns {

namespace {

// "section.key" -> the value as YAML text, for every leaf of a config.
void flatten(const YAML::Node& node, const std::string& prefix, std::map<std::string, std::string>& out) {
  if (node.IsMap()) {
    for (const auto& item : node) flatten(item.second, prefix + (prefix.empty() ? "" : ".") + item.first.as<std::string>(), out);
    return;
  }
  YAML::Emitter text;
  text << YAML::Flow << node;
  out[prefix] = text.c_str();
}

std::map<std::string, std::string> leaves(const std::string& yaml) {
  std::map<std::string, std::string> out;
  try {
    flatten(YAML::Load(yaml), "", out);
  } catch (const YAML::Exception&) {
    out["(config)"] = yaml;  // unreadable: differs from any readable config
  }
  return out;
}

}  // namespace

const std::vector<std::string>& resume_free_keys() {
  static const std::vector<std::string> keys{"run.jobs", "train.threads", "train.device", "train.small_convs", "train.stream_workers", "train.keep_epochs", "collect.episodes",
                                             "guide.episodes"};
  return keys;
}

std::vector<std::string> run_resume_free_keys() {
  std::vector<std::string> keys = resume_free_keys();
  keys.push_back("eval.");
  return keys;
}

std::vector<std::string> dataset_resume_free_keys(const std::string& stored_yaml) {
  std::vector<std::string> keys = resume_free_keys();
  keys.push_back("train.");
  bool learned_driver = true;  // unreadable: keep eval.* checked
  try {
    const YAML::Node policy = YAML::Load(stored_yaml)["collect"]["policy"];
    learned_driver = policy && policy.as<std::string>() != "heuristic";
  } catch (const YAML::Exception&) {
  }
  if (!learned_driver) keys.push_back("eval.");
  return keys;
}

// A stored config as this hns reads it: keys added since the file was written take
// their defaults, which is what the file's run used. Unreadable text stays as it is.
std::string with_defaults(const std::string& stored_yaml) {
  try {
    Config cfg;
    apply_yaml(cfg, stored_yaml, "the stored config");
    return to_yaml(cfg);
  } catch (const std::exception&) {
    return stored_yaml;
  }
}

std::optional<std::string> first_config_difference(const std::string& stored_yaml, const std::string& current_yaml,
                                                   const std::vector<std::string>& ignored) {
  const auto stored = leaves(with_defaults(stored_yaml)), current = leaves(current_yaml);
  auto skip = [&](const std::string& key) {
    return std::any_of(ignored.begin(), ignored.end(), [&](const std::string& i) {
      return i == key || (!i.empty() && i.back() == '.' && key.compare(0, i.size(), i) == 0);
    });
  };
  for (const auto& [key, value] : current) {
    if (skip(key)) continue;
    const auto it = stored.find(key);
    if (it == stored.end()) return key + ": not in the file's config, " + value + " now";
    if (it->second != value) return key + ": " + it->second + " in the file, " + value + " now";
  }
  for (const auto& [key, value] : stored)
    if (!skip(key) && !current.count(key)) return key + ": " + value + " in the file, not in this build's config";
  return std::nullopt;
}

}  // namespace hns
