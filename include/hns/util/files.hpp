#pragma once
// Files written whole: to a temporary name, then renamed, so a kill or a full
// disk never leaves half a file under the real name.
#include <filesystem>
#include <fstream>
#include <string>

namespace hns {

// Returns false (and leaves no file) when the text could not be written.
inline bool write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    out << text;
    if (!out) return false;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) std::filesystem::remove(tmp, ec);
  return !ec;
}

}  // namespace hns
