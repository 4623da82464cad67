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

// collect.settings: "all" or a comma list, parsed once when a config or a flag is
// read (throws std::invalid_argument), kept as written for the YAML it came from.
class SettingList {
 public:
  SettingList() : SettingList("all") {}
  SettingList(const std::string& text) : text_(text), settings_(parse_settings(text)) {}
  SettingList(const char* text) : SettingList(std::string(text)) {}
  const std::string& text() const { return text_; }
  const std::vector<Setting>& settings() const { return settings_; }

 private:
  std::string text_;
  std::vector<Setting> settings_;
};

}  // namespace hns
