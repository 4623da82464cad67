#include "hns/config/yaml_io.hpp"

#include <stdexcept>

namespace hns {

YamlReader::YamlReader(YAML::Node node, std::string prefix, std::string source)
    : node_(std::move(node)), prefix_(std::move(prefix)), source_(std::move(source)) {}

std::string YamlReader::path(const char* key) const {
  return prefix_.empty() ? std::string(key) : prefix_ + "." + key;
}

void YamlReader::fail(const char* key, const std::string& what) const {
  throw ConfigError(source_ + ": key '" + path(key) + "': " + what);
}

YAML::Node YamlReader::take(const char* key) {
  seen_.insert(key);
  if (!node_ || !node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  YAML::Node n = node_[key];
  if (!n.IsDefined() || n.IsNull()) return YAML::Node(YAML::NodeType::Undefined);
  return n;
}

std::string YamlReader::scalar_text(const YAML::Node& n) const {
  return n.IsScalar() ? n.Scalar() : std::string("<") + (n.IsMap() ? "mapping" : "sequence") + ">";
}

void YamlReader::flag(const char* key, bool& value, const char*) {
  YAML::Node n = take(key);
  if (!n) return;
  try {
    if (!n.IsScalar()) throw YAML::Exception(YAML::Mark(), "");
    value = n.as<bool>();
  } catch (const YAML::Exception&) {
    fail(key, "expected true or false, got '" + scalar_text(n) + "'");
  }
}

void YamlReader::text(const char* key, std::string& value, const char*) {
  YAML::Node n = take(key);
  if (!n) return;
  if (!n.IsScalar()) fail(key, "expected a string");
  value = n.Scalar();
}

// A scalar parsed into a type (a Setting, a SettingList): its parser's reason is the error.
template <class T, class Parse>
void YamlReader::parsed(const char* key, T& value, const char* expected, Parse parse) {
  YAML::Node n = take(key);
  if (!n) return;
  if (!n.IsScalar()) fail(key, expected);
  try {
    value = parse(n.Scalar());
  } catch (const std::invalid_argument& e) {
    fail(key, e.what());
  }
}

void YamlReader::setting(const char* key, Setting& value, const char*) {
  parsed(key, value, "expected a setting such as 3v3", parse_setting);
}

void YamlReader::settings(const char* key, SettingList& value, const char*) {
  parsed(key, value, "expected 'all' or a comma list of settings such as 2v1,3v3",
         [](const std::string& text) { return SettingList(text); });
}

void YamlReader::reject_unknown() const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& item : node_) {
    // A key that is a list or mapping ({[a]: 1}) names nothing a config has.
    if (!item.first.IsScalar())
      throw ConfigError(source_ + ": a key " + (prefix_.empty() ? "at the top level" : "under '" + prefix_ + "'") +
                        " is not a plain name");
    const std::string key = item.first.as<std::string>();
    if (!seen_.count(key)) throw ConfigError(source_ + ": unknown key '" + path(key.c_str()) + "'");
  }
}

}  // namespace hns
