#pragma once
// Files written whole: to a temporary name, then renamed, so a kill or a full
// disk never leaves half a file under the real name.
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

namespace hns {

// Removes `path` (a file or a folder) when it goes out of scope unless `done` was
// set: a temporary output of a step that failed part-way.
struct RemoveOnFailure {
  std::string path;
  bool done = false;
  ~RemoveOnFailure() {
    std::error_code ec;
    if (!done) std::filesystem::remove_all(path, ec);
  }
};

// The whole file, or nothing when it cannot be opened.
inline std::optional<std::string> read_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// Returns false (and leaves no file) when the text could not be written.
inline bool write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  std::error_code ec;
  {
    std::ofstream out(tmp);
    out << text;
    out.flush();
    if (!out) {
      out.close();
      std::filesystem::remove(tmp, ec);  // a full disk leaves no half file behind
      return false;
    }
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) std::filesystem::remove(tmp, ec);
  return !ec;
}

}  // namespace hns
