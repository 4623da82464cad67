#pragma once
// A test process's scratch folder under the system's temp folder, removed when its
// tests end: each discovered test runs in a process of its own, and the learning
// tests' runs hold checkpoints of 45 MB each (a suite run left 60 GB behind before).
// HNS_KEEP_SCRATCH=1 keeps the folders to look at after a failure.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace hns {

inline std::vector<std::filesystem::path>& test_scratch_folders() {
  static std::vector<std::filesystem::path> folders;
  return folders;
}

// Removes every scratch folder of this process once its tests are done.
struct RemoveTestScratchFolders : ::testing::Environment {
  void TearDown() override {
    if (std::getenv("HNS_KEEP_SCRATCH")) return;
    for (const auto& dir : test_scratch_folders()) {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  }
};
inline ::testing::Environment* const kRemoveTestScratchFolders =
    ::testing::AddGlobalTestEnvironment(new RemoveTestScratchFolders);

// PREFIX + this process's id, created on first use.
inline std::filesystem::path test_scratch_folder(const std::string& prefix) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid()));
  auto& folders = test_scratch_folders();
  if (std::find(folders.begin(), folders.end(), dir) == folders.end()) folders.push_back(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace hns
