#include "hns/config/config.hpp"
#include "hns/config/setting.hpp"

#include <filesystem>
#include <set>
#include <fstream>
#include <sstream>

#include "hns/config/yaml_io.hpp"
#include "hns/util/files.hpp"
#include "hns/util/text.hpp"

namespace hns {

namespace {

// A config is a regular file of sane size: a folder would read as an empty config
// and a device (/dev/zero) would never end.
constexpr std::uintmax_t kMaxConfigBytes = 4u << 20;

// Reads the whole file or throws a one-line ConfigError.
std::string read_text_file(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw ConfigError(path + ": no such config file");
  if (std::filesystem::is_directory(status)) throw ConfigError(path + ": is a folder, expected a YAML config file");
  if (!std::filesystem::is_regular_file(status)) throw ConfigError(path + ": not a regular file (a device or pipe?)");
  if (std::filesystem::file_size(path, ec) > kMaxConfigBytes)
    throw ConfigError(path + ": larger than 4 MiB, not a config file");
  const std::optional<std::string> text = read_file(path);
  if (!text) throw ConfigError(path + ": cannot open config file");
  return *text;
}

// "a.b.c=value" -> {a: {b: {c: value}}}, the value parsed as YAML so types work.
YAML::Node override_node(const std::string& item) {
  const auto eq = item.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("override '" + item + "': expected key.path=value");
  const std::string key = item.substr(0, eq);
  const std::string value = item.substr(eq + 1);
  YAML::Node leaf;
  try {
    leaf = YAML::Load(value.empty() ? "\"\"" : value);
  } catch (const YAML::Exception&) {
    leaf = YAML::Node(value);
  }
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) {
    if (part.empty()) throw ConfigError("override '" + item + "': empty key segment");
    parts.push_back(part);
  }
  YAML::Node node = leaf;
  for (auto it = parts.rbegin(); it != parts.rend(); ++it) {
    YAML::Node parent(YAML::NodeType::Map);
    parent[*it] = node;
    node = parent;
  }
  return node;
}

void apply_node(Config& cfg, const YAML::Node& root, const std::string& source) {
  if (root.IsNull() || !root.IsDefined()) return;
  if (!root.IsMap()) throw ConfigError(source + ": expected a YAML mapping at the top level");
  YamlReader reader(root, "", source);
  cfg.visit(reader);
  reader.reject_unknown();
}

// A key written twice in one mapping: YAML leaves it to the reader, and ours would
// take the first silently; it is an error naming the key and its second line.
void reject_duplicate_keys(const YAML::Node& node, const std::string& path, const std::string& source) {
  if (node.IsSequence())
    for (const YAML::Node& item : node) reject_duplicate_keys(item, path, source);
  if (!node.IsMap()) return;
  std::set<std::string> keys;
  for (const auto& pair : node) {
    const std::string key = pair.first.Scalar(), full = path.empty() ? key : path + "." + key;
    if (!keys.insert(key).second)
      throw ConfigError(source + ": key '" + full + "' is written twice (again at line " +
                        std::to_string(pair.first.Mark().line + 1) + ")");
    reject_duplicate_keys(pair.second, full, source);
  }
}

YAML::Node parse_yaml(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(source + ": malformed YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  reject_duplicate_keys(root, "", source);
  return root;
}

// A config file's `methods:` block: keys that hold only for runs of one method
// (train.method), so a profile can tune one method without moving the others.
struct MethodKeys {
  Method method;
  YAML::Node keys;
  std::string source;
};

// Takes the file's `methods:` block out of root and checks it: each entry a known
// method whose keys are config keys, none of them train.method itself.
std::vector<MethodKeys> take_method_blocks(YAML::Node& root, const std::string& source) {
  std::vector<MethodKeys> blocks;
  if (!root.IsMap() || !root["methods"]) return blocks;
  const YAML::Node methods = root["methods"];
  root.remove("methods");
  if (methods.IsNull()) return blocks;
  if (!methods.IsMap()) throw ConfigError(source + ": key 'methods': expected a mapping of method names");
  for (const auto& entry : methods) {
    const std::string name = entry.first.Scalar(), key = "methods." + name;
    const std::optional<Method> method = parse_choice<Method>(name);
    if (!method) throw ConfigError(source + ": key '" + key + "': not a method (" + choice_list<Method>() + ")");
    if (!entry.second.IsNull() && !entry.second.IsMap())
      throw ConfigError(source + ": key '" + key + "': expected a mapping of config sections");
    const YAML::Node train = entry.second.IsMap() ? entry.second["train"] : YAML::Node();
    if (train && train.IsMap() && train["method"])
      throw ConfigError(source + ": key '" + key + ".train.method': a method's block cannot change the method");
    Config scratch;  // its keys are checked now, whichever method runs
    apply_node(scratch, entry.second, source + " (" + key + ")");
    blocks.push_back({*method, entry.second, source + " (" + key + ")"});
  }
  return blocks;
}

}  // namespace

void apply_yaml(Config& cfg, const std::string& yaml_text, const std::string& source) {
  apply_node(cfg, parse_yaml(yaml_text, source), source);
}

Config load_config(const std::optional<std::string>& file, const std::vector<std::string>& overrides) {
  return load_config(Config{}, file, overrides);
}

Config load_config(Config cfg, const std::optional<std::string>& file, const std::vector<std::string>& overrides) {
  return load_configs(std::move(cfg), file ? std::vector<std::string>{*file} : std::vector<std::string>{}, overrides);
}

// The files' keys in order, then (MethodBlocks::Apply) the `methods:` blocks of the
// method the run ends up with (its train.method after the overrides: `hns train
// --method`), then the overrides again: a method's block wins over every file's plain
// keys, an override over everything.
Config load_configs(Config base, const std::vector<std::string>& files, const std::vector<std::string>& overrides,
                    MethodBlocks apply) {
  std::vector<MethodKeys> blocks;
  for (const auto& file : files) {
    YAML::Node root = parse_yaml(read_text_file(file), file);
    for (MethodKeys& block : take_method_blocks(root, file)) blocks.push_back(std::move(block));
    apply_node(base, root, file);
  }
  const auto with_overrides = [&](Config cfg) {
    for (const auto& item : overrides) apply_node(cfg, override_node(item), "override '" + item + "'");
    return cfg;
  };
  Config cfg = with_overrides(base);
  bool taken = false;
  for (const MethodKeys& block : blocks)
    if (apply == MethodBlocks::Apply && block.method == cfg.train.method) {
      apply_node(base, block.keys, block.source);
      taken = true;
    }
  if (taken) cfg = with_overrides(base);
  validate(cfg, files.empty() ? std::string("config") : files.back());
  return cfg;
}

std::string to_yaml(const Config& cfg) {
  Config copy = cfg;
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  YamlWriter writer(out);
  copy.visit(writer);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

std::vector<FieldInfo> config_schema() {
  Config cfg;
  FieldCollector collector;
  cfg.visit(collector);
  return collector.fields;
}

void validate(const Config& cfg, const std::string& source) {
  const auto& s = cfg.sim;
  auto fail = [&](const std::string& key, const std::string& what) {
    throw ConfigError(source + ": key '" + key + "': " + what);
  };
  if (s.obstacles.quadrant_min > s.obstacles.quadrant_max)
    fail("sim.obstacles.quadrant_min", "must not exceed sim.obstacles.quadrant_max");
  if (s.spawn.ring_inner > s.spawn.ring_outer) fail("sim.spawn.ring_inner", "must not exceed sim.spawn.ring_outer");
  if (s.spawn.ring_outer + s.agents.radius > s.arena.half_size)
    fail("sim.spawn.ring_outer", "spawn ring reaches outside the arena");
  if (s.obstacles.layout == ObstacleLayout::Scatter) {
    const auto kinds = obstacle_kinds(s.obstacles.scatter_kinds);
    if (!kinds) fail("sim.obstacles.scatter_kinds", "'" + s.obstacles.scatter_kinds + "': give wall, cylinder, l or cross, comma-separated");
    if (s.obstacles.scatter_extent + s.agents.radius > s.arena.half_size)
      fail("sim.obstacles.scatter_extent", "obstacle centres would reach outside the arena");
  }
}

std::optional<std::vector<int>> obstacle_kinds(const std::string& list) {
  std::vector<int> kinds;
  for (std::string item : split_list(list)) {
    item.erase(0, item.find_first_not_of(' '));
    item.erase(item.find_last_not_of(' ') + 1);
    const char* names[] = {"wall", "cylinder", "l", "cross"};
    int found = -1;
    for (int k = 0; k < 4; ++k)
      if (item == names[k]) found = k;
    if (found < 0) return std::nullopt;
    kinds.push_back(found);
  }
  if (kinds.empty()) return std::nullopt;
  return kinds;
}

}  // namespace hns
