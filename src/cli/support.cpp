#include "support.hpp"

#include <unistd.h>

#include <filesystem>
#include <iostream>

#include "hns/config/config.hpp"
#include "hns/data/dataset.hpp"
#include "hns/util/files.hpp"
#include "hns/util/text.hpp"

namespace fs = std::filesystem;

namespace hns::cli {

int fail(const std::string& message, int status) {
  std::cerr << "hns: error: " << message << "\n";
  return status;
}

// A command's own --setting (the benches'; others set a config key), parsed once here.
Setting setting_option(const std::string& text) {
  try {
    return parse_setting(text);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--setting: ") + e.what());
  }
}

// Flags are overrides of config keys, applied after the file and before trailing ones.
Config resolve(const CommonOptions& common, std::vector<std::string> flag_overrides) {
  if (common.jobs >= 0) flag_overrides.push_back("run.jobs=" + std::to_string(common.jobs));
  flag_overrides.insert(flag_overrides.end(), common.overrides.begin(), common.overrides.end());
  return load_configs(Config{}, common.configs, flag_overrides);
}

// Fails before any work if the output's folder cannot be made or written.
void check_writable(const std::string& out) {
  const fs::path parent = fs::absolute(out).parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec || !fs::is_directory(parent)) throw DatasetError(out + ": cannot create folder " + parent.string());
  // A probe file says whether the folder takes files, and why not (read-only, full).
  const fs::path probe = parent / (".hns-write-test-" + std::to_string(::getpid()));
  try {
    write_file_atomically(probe.string(), "");
  } catch (const WriteError& e) {
    throw DatasetError(write_failure(out, "folder " + parent.string() + " takes no new file", e.error));
  }
  fs::remove(probe, ec);
  if (fs::is_directory(out)) throw DatasetError(out + ": is a folder, expected a file path");
}

// The first line of an error message (library messages can carry a trace).
std::string first_line(const char* what) {
  const std::string text(what);
  return text.substr(0, text.find('\n'));
}

// The files a command reads besides its data: the config file and every run folder
// named by a policy spec ("run", "name=run,...").
std::vector<std::string> spec_inputs(const CommonOptions& common, const std::string& policy_spec) {
  std::vector<std::string> inputs;
  inputs.insert(inputs.end(), common.configs.begin(), common.configs.end());
  for (const auto& part : split_list(policy_spec)) {
    const std::string run = part.substr(part.find('=') == std::string::npos ? 0 : part.find('=') + 1);
    if (run.empty() || run == "heuristic") continue;
    inputs.push_back(run);
    inputs.push_back(run + "/policy.pt");
  }
  return inputs;
}

// A dataset's own config, then the command's --config and overrides on top.
Config dataset_config(const DatasetReader& reader, const CommonOptions& common) {
  Config base;
  apply_yaml(base, reader.config_yaml(), "the dataset's config");
  return load_configs(base, common.configs, common.overrides);
}

Shard parse_shard(const std::string& text) {
  // K/N with whole numbers only: strtol on each side, nothing left over.
  const auto number = [&](const std::string& part, long& value) {
    char* end = nullptr;
    value = std::strtol(part.c_str(), &end, 10);
    return !part.empty() && *end == '\0' && part.size() < 10;
  };
  const auto slash = text.find('/');
  long index = 0, count = 0;
  if (slash == std::string::npos || !number(text.substr(0, slash), index) || !number(text.substr(slash + 1), count))
    throw std::invalid_argument("--shard '" + text + "': give K/N, e.g. 0/4");
  if (count < 1 || index < 0 || index >= count)
    throw std::invalid_argument("--shard " + text + ": K must be in 0..N-1 and N at least 1");
  return {static_cast<int>(index), static_cast<int>(count)};
}

}  // namespace hns::cli
