#include "hns/config/setting.hpp"

#include "hns/util/text.hpp"

#include <stdexcept>

namespace hns {

namespace {
int parse_count(const std::string& digits, const std::string& text) {
  if (digits.empty() || digits.size() > 3 || digits.find_first_not_of("0123456789") != std::string::npos)
    throw std::invalid_argument("unknown setting '" + text + "': expected NvM such as 3v3");
  const int n = std::stoi(digits);
  if (n < 1 || n > kMaxAgentsPerTeam)
    throw std::invalid_argument("unknown setting '" + text + "': team sizes must be 1.." +
                                std::to_string(kMaxAgentsPerTeam));
  return n;
}
}  // namespace

Setting parse_setting(const std::string& text) {
  const auto v = text.find('v');
  if (v == std::string::npos) throw std::invalid_argument("unknown setting '" + text + "': expected NvM such as 3v3");
  return Setting{parse_count(text.substr(0, v), text), parse_count(text.substr(v + 1), text)};
}

std::vector<Setting> parse_settings(const std::string& text) {
  std::vector<Setting> settings;
  if (text == "all") {
    for (int n = 1; n <= 4; ++n)
      for (int m = 1; m <= n; ++m) settings.push_back({n, m});
    return settings;
  }
  for (const std::string& item : split_list(text)) settings.push_back(parse_setting(item));
  if (settings.empty()) throw std::invalid_argument("no setting given");
  return settings;
}

}  // namespace hns
