#pragma once
// A setting "NvM": N seekers against M hiders.
#include <string>
#include <vector>

namespace hns {

struct Setting {
  int seekers = 3;
  int hiders = 3;
  std::string name() const { return std::to_string(seekers) + "v" + std::to_string(hiders); }
  bool operator==(const Setting&) const = default;
};

constexpr int kMaxAgentsPerTeam = 8;

// Parses "3v3"; throws std::invalid_argument with a one-line reason.
Setting parse_setting(const std::string& text);

// "all" = the spec's 10 settings (1v1 .. 4v4 with M <= N); else a comma list.
std::vector<Setting> parse_settings(const std::string& text);

}  // namespace hns
