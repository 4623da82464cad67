#include "support.hpp"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <map>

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

namespace {

// A config key's values as CLI11 names a bound variable's type in help; an unknown key is
// a mistake in the command table.
std::string value_name(const std::string& key) {
  static const std::vector<FieldInfo> schema = config_schema();
  for (const FieldInfo& field : schema)
    if (field.path == key) return field.kind == "integer" ? "INT" : field.kind == "number" ? "FLOAT" : "TEXT";
  throw std::logic_error("bind_key: '" + key + "' is not a config key");
}

// The parser names an override's problem after its source, "override 'KEY=TEXT': ...": a
// bound flag's is said as the user wrote it, "--episodes abc: key 'eval.episodes': ...".
std::string said_as_flag(const std::string& message, const CommonOptions& common) {
  for (const KeyFlag& bound : common.key_flags) {
    if (!bound.text) continue;
    const std::string source = "override '" + bound.key + "=" + *bound.text + "'";
    if (message.rfind(source + ":", 0) == 0) return bound.flag + " " + *bound.text + message.substr(source.size());
  }
  return message;
}

// The files on `base`, then the command's overrides; a bad flag's error names the flag.
Config load_command_config(Config base, const CommonOptions& common, MethodBlocks blocks = MethodBlocks::Check) {
  try {
    return load_configs(std::move(base), common.configs, command_overrides(common), blocks);
  } catch (const ConfigError& e) {
    throw ConfigError(said_as_flag(e.what(), common));
  }
}

}  // namespace

// FLAG as the shorthand of config KEY: its text, held in the command's list, is the override.
CLI::Option* bind_key(CLI::App& app, const std::string& flag, const std::string& key, CommonOptions& common,
                      const std::string& help, const std::optional<std::string>& fallback) {
  KeyFlag& bound = common.key_flags.emplace_back(KeyFlag{flag, key, fallback});
  CLI::Option* option = app.add_option(flag, bound.text, help)->type_name(value_name(key));
  if (fallback) option->default_str(*fallback);
  return option;
}

// The text a bound flag was given; a flag not bound is a mistake in the command.
const std::optional<std::string>& flag_text(const CommonOptions& common, const std::string& flag) {
  for (const KeyFlag& bound : common.key_flags)
    if (bound.flag == flag) return bound.text;
  throw std::logic_error("flag_text: " + flag + " is not bound to a config key");
}

// The bound flags' overrides in their order, then the trailing ones.
std::vector<std::string> command_overrides(const CommonOptions& common) {
  std::vector<std::string> items;
  std::map<std::string, std::string> flag_of_key;
  for (const KeyFlag& bound : common.key_flags) {
    if (!bound.text) continue;
    const auto [first, fresh] = flag_of_key.emplace(bound.key, bound.flag);
    if (!fresh) throw std::invalid_argument("give " + first->second + " or " + bound.flag + ", not both");
    items.push_back(bound.key + "=" + *bound.text);
  }
  items.insert(items.end(), common.overrides.begin(), common.overrides.end());
  return items;
}

// The config files, then the command's overrides.
Config resolve(const CommonOptions& common) { return load_command_config(Config{}, common); }

// A run's config: the files' methods: block of the run's method applies too.
Config resolve_run(const CommonOptions& common) {
  return load_command_config(Config{}, common, MethodBlocks::Apply);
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
  return load_command_config(std::move(base), common);
}

// The run's own config.yaml (of the folder a run or checkpoint path belongs to), then
// the command's --config and overrides on top.
Config run_folder_config(const std::string& run_or_checkpoint, const CommonOptions& common) {
  Config base;
  if (const auto run = run_folder_of(run_or_checkpoint)) {
    const std::string path = *run + "/config.yaml";
    apply_yaml(base, read_file(path).value_or(""), path);
  }
  return load_command_config(std::move(base), common);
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
