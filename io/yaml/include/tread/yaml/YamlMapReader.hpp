#pragma once
/// @file YamlMapReader.hpp
/// Strict YAML loading (internal library tread::yaml): every key documented, unknown keys, wrong types or
/// shapes and out-of-range values are BadInput naming the file, the line and the key. No getter throws: every
/// yaml-cpp conversion goes through a guard here, so a loader built on this reader never ends in yaml-cpp's
/// "bad conversion" exception.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "tread/core/MountPose.hpp"
#include "tread/core/Status.hpp"

namespace tread {

/// Parses a YAML file (a regular file of at most kMaxYamlBytes, core/Limits.hpp).
/// @return BadInput "<path>: line N: <what>" on a syntax error, BadInput naming the path for a folder, FIFO,
///   device, link loop or oversized file; NotFound if absent.
Expected<YAML::Node> loadYamlFile(const std::string& path);

/// Interval of accepted values of a number: [min, max], or (min, max] when min_exclusive.
struct ValueRange {
  double min = 0.0;
  double max = 0.0;
  bool min_exclusive = false;

  /// True if v lies in the interval (false for NaN).
  bool contains(double v) const { return (min_exclusive ? v > min : v >= min) && v <= max; }
  /// "[min, max]" or "(min, max]", for messages.
  std::string describe() const;
};

/// [min, max].
inline ValueRange closedRange(double min, double max) {
  return {min, max, false};
}
/// (0, max]: a size or rate that must be positive.
inline ValueRange positiveRange(double max) {
  return {0.0, max, true};
}

/// Strict reader of one YAML map: records the first error (file, line, key) and lets callers read keys with
/// defaults; finish() reports unknown keys. Getters return the fallback (or an empty value) after an error,
/// so a loader reads on and returns status() or finish() at the end.
class YamlMapReader {
 public:
  /// @param node the map (null reads as an empty map). @param file path used in messages.
  /// @param where dotted key path ("" for the root).
  YamlMapReader(const YAML::Node& node, std::string file, std::string where = "");

  /// @return true if the map holds `key` (does not mark it as read).
  bool has(const std::string& key) const;
  /// @param key the key. @param fallback returned when the key is absent.
  /// @return the value; records BadInput (file, line, key) if it is not a finite number.
  double getDouble(const std::string& key, double fallback);
  /// Like getDouble, and records BadInput naming the key and the range if the value lies outside `range`.
  double getDouble(const std::string& key, double fallback, const ValueRange& range);
  /// Like getDouble, but an absent key is an error. @param key the key. @return the value (0 on error).
  double requireDouble(const std::string& key);
  /// Like requireDouble, with a range as getDouble(key, fallback, range).
  double requireDouble(const std::string& key, const ValueRange& range);
  /// A double that must be >= 0 (sizes, sigmas).
  double getNonNegative(const std::string& key, double fallback);
  /// @param key the key. @param fallback returned when absent. @return the value; records BadInput if not an
  /// int.
  int getInt(const std::string& key, int fallback);
  /// Like getInt, and records BadInput naming the key if the value lies outside [min, max].
  int getInt(const std::string& key, int fallback, int min, int max);
  /// A 64-bit integer in [min, max] (counts, sizes, checksums: never read through a double, which rounds
  /// above 2^53); records BadInput naming the key otherwise. @return the value (the fallback on error).
  int64_t getInt64(const std::string& key, int64_t fallback, int64_t min, int64_t max);
  /// Like getInt64, and records BadInput if the key is missing.
  int64_t requireInt64(const std::string& key, int64_t min, int64_t max);
  /// An unsigned 64-bit integer (seeds); records BadInput naming the key for a negative or a non-integer.
  uint64_t getUint64(const std::string& key, uint64_t fallback);
  /// @param key the key. @param fallback returned when absent. @return the value; records BadInput if not a
  /// bool.
  bool getBool(const std::string& key, bool fallback);
  /// @param key the key. @param fallback returned when absent. @return the value; records BadInput if not a
  /// scalar (a list, a map or null).
  std::string getString(const std::string& key, const std::string& fallback);
  /// Like getString, but an absent key or an empty string is an error. @return the value ("" on error).
  std::string requireString(const std::string& key);
  /// A string that must be one of `choices`. @return the value (the fallback on error).
  std::string getChoice(const std::string& key, const std::string& fallback,
                        const std::vector<std::string>& choices);
  /// @param key the key. @return the sequence of numbers (empty when absent); records BadInput if it is not
  /// one.
  std::vector<double> getDoubles(const std::string& key);
  /// Like getDoubles, and every entry must lie in `range` (finite, as all numbers here).
  std::vector<double> getDoubles(const std::string& key, const ValueRange& range);
  /// @return the sequence of integers (empty when absent), each in [min, max]; records BadInput otherwise.
  std::vector<int> getInts(const std::string& key, int min, int max);
  /// @return the sequence of scalars as strings (empty when absent); records BadInput if it is not one.
  std::vector<std::string> getStrings(const std::string& key);
  /// A list of fixed-size tuples of numbers, e.g. polygon points `[[x, y], ...]` (arity 2).
  /// @param key the key. @param arity numbers per entry. @param range accepted range of every number.
  /// @return the entries (empty when absent); records BadInput naming the key and the entry on a wrong shape,
  ///   type or range.
  std::vector<std::vector<double>> getDoubleTuples(const std::string& key, size_t arity,
                                                   const ValueRange& range);
  /// The child node (marked as known); an undefined node when absent.
  YAML::Node child(const std::string& key);
  /// Reader of a child map (an absent key reads as an empty map; a non-map value is an error of that reader).
  YamlMapReader childReader(const std::string& key);

  /// Records "key '<path>' <what>" at the key's line (the map's line when absent).
  void fail(const std::string& key, const std::string& what);
  /// Records `message` as it is at the key's line, for a message that names the key itself.
  void failWith(const std::string& key, const std::string& message);
  /// Records a child reader's problem as it is (it already names the file, the line and the key).
  void adopt(const Status& problem);
  /// Checks for unknown keys (anything not read) and returns the first error seen.
  Status finish();
  const std::string& file() const { return file_; }
  std::string path(const std::string& key) const { return where_.empty() ? key : where_ + "." + key; }
  const Status& status() const { return status_; }

 private:
  std::string lineOf(const YAML::Node& n) const;
  /// The node whose line a message about `at` names: the key of an empty value, else `at`.
  YAML::Node reported(const YAML::Node& at) const;
  /// The value of a key being read (marks it known); an undefined node when absent.
  YAML::Node take(const std::string& key);
  /// Converts a scalar number; records BadInput naming the key (and `entry`, if given) on failure.
  bool toDouble(const YAML::Node& n, const std::string& key, const std::string& entry, double& out);
  void failAt(const YAML::Node& at, const std::string& message);
  YAML::Node node_;
  std::string file_;
  std::string where_;
  std::vector<std::string> known_;
  Status status_;
};

/// Accepted range of a mount translation component [m]: a sensor within 100 m of the base origin.
inline constexpr double kMountTranslationLimit = 100.0;
/// Reads `{x, y, z, roll, pitch, yaw}` (metres, radians); missing entries are 0. x, y, z must lie in
/// [-100, 100] m, the angles in [-2 pi, 2 pi] rad.
MountPose readMountPose(YamlMapReader& reader);
/// Writes a mount pose as a flow map (the keys readMountPose reads).
void emitMountPose(YAML::Emitter& out, const MountPose& pose);

}  // namespace tread
