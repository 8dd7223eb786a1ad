#pragma once
/// @file YamlFile.hpp
/// Strict YAML loading: every key documented, unknown keys are errors naming the file and line.

#include <initializer_list>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "tread/core/Status.hpp"

namespace tread {

/// Parses a YAML file. @return BadInput "<path>: line N: <what>" on a syntax error, NotFound if absent.
Expected<YAML::Node> loadYamlFile(const std::string& path);

/// Strict reader of one YAML map: records the first error (file, line, key) and lets callers read keys with
/// defaults; finish() reports unknown keys.
class YamlMapReader {
 public:
  /// @param node the map. @param file path used in messages. @param where dotted key path ("" for the root).
  YamlMapReader(const YAML::Node& node, std::string file, std::string where = "");

  /// @return true if the map holds `key` (does not mark it as read).
  bool has(const std::string& key) const;
  /// @param key the key. @param fallback returned when the key is absent.
  /// @return the value; records BadInput (file, line, key) if it is not a finite number.
  double getDouble(const std::string& key, double fallback);
  /// Like getDouble, but an absent key is an error. @param key the key. @return the value (0 on error).
  double requireDouble(const std::string& key);
  /// A double that must be >= 0 (sizes, sigmas).
  double getNonNegative(const std::string& key, double fallback);
  /// @param key the key. @param fallback returned when absent. @return the value; records BadInput if not an
  /// int.
  int getInt(const std::string& key, int fallback);
  /// @param key the key. @param fallback returned when absent. @return the value; records BadInput if not a
  /// bool.
  bool getBool(const std::string& key, bool fallback);
  /// @param key the key. @param fallback returned when absent. @return the value; records BadInput if not a
  /// scalar.
  std::string getString(const std::string& key, const std::string& fallback);
  /// Like getString, but an absent key is an error. @param key the key. @return the value ("" on error).
  std::string requireString(const std::string& key);
  /// @param key the key. @return the sequence of numbers (empty when absent); records BadInput if it is not
  /// one.
  std::vector<double> getDoubles(const std::string& key);
  /// The child node (marked as known); an undefined node when absent.
  YAML::Node child(const std::string& key);
  /// Reader of a child map.
  YamlMapReader childReader(const std::string& key);

  /// Records an error at this node's line.
  void fail(const std::string& key, const std::string& what);
  /// Checks for unknown keys (anything not read) and returns the first error seen.
  Status finish();
  const std::string& file() const { return file_; }
  std::string path(const std::string& key) const { return where_.empty() ? key : where_ + "." + key; }
  const Status& status() const { return status_; }

 private:
  std::string lineOf(const YAML::Node& n) const;
  YAML::Node node_;
  std::string file_;
  std::string where_;
  std::vector<std::string> known_;
  Status status_;
};

}  // namespace tread
