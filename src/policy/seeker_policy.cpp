#include "hns/policy/seeker_policy.hpp"

#include <filesystem>
#include <stdexcept>

#include "hns/util/text.hpp"

namespace hns {

TeamSpec heuristic_team(const Setting& setting, const std::string& label) {
  TeamSpec spec;
  spec.label = label;
  spec.per_seeker.assign(setting.seekers, nullptr);
  spec.members = {{label, "heuristic"}};
  return spec;
}

namespace {

// The seekers of each group of a k+m split; one group of all when `team` is empty.
std::vector<int> group_sizes(const std::string& team, size_t policies, const Setting& setting) {
  if (team.empty() || team == "single") {
    if (policies != 1) throw std::invalid_argument("--policy lists " + std::to_string(policies) + " policies: give --team k+m");
    return {setting.seekers};
  }
  std::vector<int> counts;
  int total = 0;
  for (const std::string& k : split_list(team, '+')) {
    if (k.empty() || k.size() > 2 || k.find_first_not_of("0123456789") != std::string::npos)
      throw std::invalid_argument("--team '" + team + "': expected k+m such as 2+1");
    counts.push_back(std::stoi(k));
    total += counts.back();
  }
  if (total != setting.seekers)
    throw std::invalid_argument("--team '" + team + "' has " + std::to_string(total) + " seekers, setting " +
                                setting.name() + " has " + std::to_string(setting.seekers));
  if (counts.size() != policies)
    throw std::invalid_argument("--team '" + team + "' has " + std::to_string(counts.size()) + " groups but --policy lists " +
                                std::to_string(policies));
  return counts;
}

}  // namespace

TeamSpec parse_team(const std::string& policy, const std::string& team, const Setting& setting,
                    const PolicyLoader& load) {
  std::vector<std::pair<std::string, std::string>> parts;  // label, run
  for (const std::string& item : split_list(policy)) {
    const auto eq = item.find('=');
    const std::string run = eq == std::string::npos ? item : item.substr(eq + 1);
    std::string label = eq == std::string::npos ? std::filesystem::path(run).filename().string() : item.substr(0, eq);
    if (label.empty()) label = run;
    parts.emplace_back(label, run);
  }
  const std::vector<int> counts = group_sizes(team, parts.size(), setting);
  TeamSpec spec;
  spec.label.clear();
  spec.team = team.empty() ? "single" : team;
  for (size_t g = 0; g < parts.size(); ++g) {
    spec.label += (g ? "+" : "") + parts[g].first;
    spec.members.push_back({parts[g].first, parts[g].second});
    const auto loaded = parts[g].second == "heuristic" ? nullptr : load(parts[g].second);
    for (int k = 0; k < counts[g]; ++k) spec.per_seeker.push_back(loaded);
  }
  return spec;
}

}  // namespace hns
