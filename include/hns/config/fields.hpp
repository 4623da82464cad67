#pragma once
// Field-list machinery shared by every config struct.
//
// Each config struct lists its fields once, in `template <class V> void visit(V& v)`.
// YamlReader (parsing with key/type/range checks), YamlWriter (the resolved config)
// and FieldCollector (the schema, used by tests) all walk that one list, so the
// three cannot drift apart.
#include <stdexcept>
#include <string>
#include <vector>

#include "hns/config/setting.hpp"

namespace hns {

// A bad config: the message names the file (or override) and the key.
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One entry of a config schema, as listed by a struct's visit().
struct FieldInfo {
  std::string path;  // dotted key, e.g. "sim.agents.seeker_speed"
  std::string kind;  // "number", "integer", "flag", "choice", "text", "setting"
  std::string doc;   // unit and meaning
};

// Collects the dotted paths of every field: the schema of a config struct.
class FieldCollector {
 public:
  explicit FieldCollector(std::string prefix = "") : prefix_(std::move(prefix)) {}

  template <class T>
  void number(const char* key, T&, double, double, const char* doc) {
    add(key, std::is_integral_v<T> ? "integer" : "number", doc);
  }
  void flag(const char* key, bool&, const char* doc) { add(key, "flag", doc); }
  template <class E>
  void choice(const char* key, E&, const char* doc) {
    add(key, "choice", doc);
  }
  void text(const char* key, std::string&, const char* doc) { add(key, "text", doc); }
  void setting(const char* key, Setting&, const char* doc) { add(key, "setting", doc); }
  void settings(const char* key, SettingList&, const char* doc) { add(key, "settings", doc); }
  template <class S>
  void section(const char* key, S& sub, const char*) {
    FieldCollector child(path(key));
    sub.visit(child);
    fields.insert(fields.end(), child.fields.begin(), child.fields.end());
  }

  std::vector<FieldInfo> fields;

 private:
  std::string path(const char* key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  void add(const char* key, const char* kind, const char* doc) { fields.push_back({path(key), kind, doc}); }
  std::string prefix_;
};

}  // namespace hns
