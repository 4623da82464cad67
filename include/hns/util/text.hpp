#pragma once
// Small text helpers shared by the command line and the config parsers.
#include <sstream>
#include <string>
#include <vector>

namespace hns {

// "a,b,,c" -> {a, b, "", c}: every comma-separated item, empty ones kept so that
// callers can reject them.
inline std::vector<std::string> split_list(const std::string& text, char separator = ',') {
  std::vector<std::string> items;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, separator);) items.push_back(item);
  return items;
}

}  // namespace hns
