#pragma once
// YAML reading and writing of config structs through their visit() field lists.
#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <set>
#include <string>

#include "hns/config/choices.hpp"
#include "hns/config/fields.hpp"

namespace hns {

// Reads the keys present in a YAML mapping into a struct; absent keys keep their
// defaults. Unknown keys, wrong types and out-of-range values throw ConfigError
// naming the source and the dotted key.
class YamlReader {
 public:
  YamlReader(YAML::Node node, std::string prefix, std::string source);

  template <class T>
  void number(const char* key, T& value, double lo, double hi, const char* doc);
  void flag(const char* key, bool& value, const char* doc);
  // One of the enum's names (choices.hpp), parsed here once.
  template <class E>
  void choice(const char* key, E& value, const char* doc);
  void text(const char* key, std::string& value, const char* doc);
  // "NvM", parsed here once: every command gets a valid Setting.
  void setting(const char* key, Setting& value, const char* doc);
  void settings(const char* key, SettingList& value, const char* doc);
  template <class S>
  void section(const char* key, S& sub, const char* doc);

  // Throws on any key of the mapping that no field claimed.
  void reject_unknown() const;

 private:
  std::string path(const char* key) const;
  [[noreturn]] void fail(const char* key, const std::string& what) const;
  YAML::Node take(const char* key);  // null node when absent
  template <class T, class Parse>
  void parsed(const char* key, T& value, const char* expected, Parse parse);
  std::string scalar_text(const YAML::Node& n) const;

  YAML::Node node_;
  std::string prefix_;
  std::string source_;
  std::set<std::string> seen_;
};

// Emits a struct as a commented YAML mapping.
class YamlWriter {
 public:
  explicit YamlWriter(YAML::Emitter& out) : out_(out) {}

  template <class T>
  void number(const char* key, T& value, double, double, const char* doc) {
    out_ << YAML::Key << key << YAML::Value << shortest(value) << YAML::Comment(doc);
  }
  void flag(const char* key, bool& value, const char* doc) {
    out_ << YAML::Key << key << YAML::Value << value << YAML::Comment(doc);
  }
  template <class E>
  void choice(const char* key, E& value, const char* doc) {
    out_ << YAML::Key << key << YAML::Value << choice_name(value) << YAML::Comment(doc);
  }
  void text(const char* key, std::string& value, const char* doc) {
    out_ << YAML::Key << key << YAML::Value << YAML::DoubleQuoted << value << YAML::Comment(doc);
  }
  void setting(const char* key, Setting& value, const char* doc) {
    out_ << YAML::Key << key << YAML::Value << YAML::DoubleQuoted << value.name() << YAML::Comment(doc);
  }
  void settings(const char* key, SettingList& value, const char* doc) {
    out_ << YAML::Key << key << YAML::Value << YAML::DoubleQuoted << value.text() << YAML::Comment(doc);
  }
  template <class S>
  void section(const char* key, S& sub, const char* doc) {
    out_ << YAML::Key << key << YAML::Comment(doc) << YAML::Value << YAML::BeginMap;
    sub.visit(*this);
    out_ << YAML::EndMap;
  }

 private:
  // The shortest text that reads back as the same number.
  template <class T>
  static std::string shortest(T value) {
    char buf[64];
    const auto end = std::to_chars(buf, buf + sizeof buf, value).ptr;
    return std::string(buf, end);
  }
  YAML::Emitter& out_;
};

// ---- template definitions -------------------------------------------------

template <class T>
void YamlReader::number(const char* key, T& value, double lo, double hi, const char*) {
  YAML::Node n = take(key);
  if (!n) return;
  if (!n.IsScalar()) fail(key, "expected a number");
  double parsed = 0.0;
  try {
    parsed = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, "expected a number, got '" + scalar_text(n) + "'");
  }
  if (!std::isfinite(parsed)) fail(key, "expected a finite number, got '" + scalar_text(n) + "'");
  if constexpr (std::is_integral_v<T>) {
    if (parsed != std::floor(parsed)) fail(key, "expected an integer, got '" + scalar_text(n) + "'");
  }
  if (parsed < lo || parsed > hi) {
    fail(key, "value " + scalar_text(n) + " is out of range [" + YAML::Node(lo).as<std::string>() + ", " +
                  YAML::Node(hi).as<std::string>() + "]");
  }
  value = static_cast<T>(parsed);
}

template <class E>
void YamlReader::choice(const char* key, E& value, const char*) {
  YAML::Node n = take(key);
  if (!n) return;
  if (!n.IsScalar()) fail(key, "expected one of its choices");
  const std::optional<E> parsed = parse_choice<E>(n.Scalar());
  if (!parsed) fail(key, "'" + n.Scalar() + "' is not one of: " + choice_list<E>());
  value = *parsed;
}

template <class S>
void YamlReader::section(const char* key, S& sub, const char*) {
  YAML::Node n = take(key);
  if (!n) return;
  if (!n.IsMap()) fail(key, "expected a mapping of keys");
  YamlReader child(n, path(key), source_);
  sub.visit(child);
  child.reject_unknown();
}

}  // namespace hns
