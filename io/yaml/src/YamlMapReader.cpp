#include "tread/yaml/YamlMapReader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <numbers>
#include <set>
#include <sstream>

#include "tread/core/InputFile.hpp"
#include "tread/core/Limits.hpp"

namespace tread {
namespace {

// std::to_string prints 1e300 with 300 digits; messages show the value as a person would write it.
std::string numberText(double v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

std::string entryText(const std::string& entry) {
  return entry.empty() ? "" : " " + entry;
}

}  // namespace

std::string ValueRange::describe() const {
  return (min_exclusive ? "(" : "[") + numberText(min) + ", " + numberText(max) + "]";
}

Expected<YAML::Node> loadYamlFile(const std::string& path) {
  // Read here, not by YAML::LoadFile: a folder, a FIFO or a link loop is refused by name instead of
  // failing inside the stream (or blocking), and the size bound holds before the parser allocates.
  auto text = readInputFile(path, kMaxYamlBytes);
  if (!text) return text.status();
  // A binary file (a predictions table given for a YAML) would reach the message below as a NUL byte. UTF-16
  // and UTF-32 text, which yaml-cpp reads, start with a byte-order mark and hold NUL bytes of their own.
  const bool wide = text->rfind("\xFF\xFE", 0) == 0 || text->rfind("\xFE\xFF", 0) == 0 ||
                    text->rfind(std::string("\0\0\xFE\xFF", 4), 0) == 0;
  if (const size_t nul = text->find('\0'); nul != std::string::npos && !wide)
    return Status::badInput(path + ": not a YAML text file (a NUL byte at offset " + std::to_string(nul) +
                            ")");
  try {
    return YAML::Load(*text);
  } catch (const YAML::ParserException& e) {
    return Status::badInput(path + ": line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  } catch (const YAML::Exception& e) {
    return Status::badInput(path + ": " + e.what());
  }
}

YamlMapReader::YamlMapReader(const YAML::Node& node, std::string file, std::string where)
    : node_(node), file_(std::move(file)), where_(std::move(where)) {
  if (node_ && !node_.IsMap() && !node_.IsNull())
    failAt(node_,
           where_.empty() ? "the document must be a map of keys" : "key '" + where_ + "' must be a map");
}

std::string YamlMapReader::lineOf(const YAML::Node& n) const {
  if (!n || n.Mark().line < 0) return "";
  return "line " + std::to_string(n.Mark().line + 1) + ": ";
}

void YamlMapReader::failAt(const YAML::Node& at, const std::string& message) {
  if (!status_.isOk()) return;
  status_ = Status::badInput(file_ + ": " + lineOf(reported(at)) + message);
}

YAML::Node YamlMapReader::reported(const YAML::Node& at) const {
  // yaml-cpp marks an empty value ("key:" and nothing after it) where the next token starts, the next key's
  // line: the key's own line is the one to name.
  if (at && at.IsNull() && node_ && node_.IsMap())
    for (const auto& kv : node_)
      if (kv.second.is(at)) return kv.first;
  return at;
}

bool YamlMapReader::has(const std::string& key) const {
  return node_ && node_.IsMap() && node_[key];
}

YAML::Node YamlMapReader::take(const std::string& key) {
  known_.push_back(key);
  if (!has(key)) return YAML::Node(YAML::NodeType::Undefined);
  // The const operator[] never inserts into the document.
  const YAML::Node& n = node_;
  return n[key];
}

void YamlMapReader::fail(const std::string& key, const std::string& what) {
  failWith(key, "key '" + path(key) + "' " + what);
}

void YamlMapReader::failWith(const std::string& key, const std::string& message) {
  if (!has(key)) {
    failAt(node_, message);
    return;
  }
  const YAML::Node& n = node_;
  failAt(n[key], message);
}

void YamlMapReader::adopt(const Status& problem) {
  if (status_.isOk() && !problem.isOk()) status_ = problem;
}

bool YamlMapReader::toDouble(const YAML::Node& n, const std::string& key, const std::string& entry,
                             double& out) {
  const std::string what = "key '" + path(key) + "'" + entryText(entry);
  if (!n.IsScalar()) {
    failAt(n, what + " must be a number");
    return false;
  }
  try {
    out = n.as<double>();
  } catch (const YAML::Exception&) {
    failAt(n, what + " must be a number (is '" + n.Scalar() + "')");
    return false;
  }
  if (!std::isfinite(out)) {
    failAt(n, what + " must be a finite number");
    return false;
  }
  return true;
}

double YamlMapReader::getDouble(const std::string& key, double fallback) {
  const YAML::Node n = take(key);
  if (!n) return fallback;
  double v = fallback;
  return toDouble(n, key, "", v) ? v : fallback;
}

double YamlMapReader::getDouble(const std::string& key, double fallback, const ValueRange& range) {
  const YAML::Node n = take(key);
  if (!n) return fallback;
  double v = fallback;
  if (!toDouble(n, key, "", v)) return fallback;
  if (!range.contains(v)) {
    fail(key, "must lie in " + range.describe() + " (is " + numberText(v) + ")");
    return fallback;
  }
  return v;
}

double YamlMapReader::requireDouble(const std::string& key) {
  if (!has(key)) fail(key, "is missing");
  return getDouble(key, 0.0);
}

double YamlMapReader::requireDouble(const std::string& key, const ValueRange& range) {
  if (!has(key)) fail(key, "is missing");
  return getDouble(key, 0.0, range);
}

double YamlMapReader::getNonNegative(const std::string& key, double fallback) {
  const double v = getDouble(key, fallback);
  if (v < 0.0) fail(key, "must not be negative (is " + numberText(v) + ")");
  return v;
}

int YamlMapReader::getInt(const std::string& key, int fallback) {
  return getInt(key, fallback, INT32_MIN, INT32_MAX);
}

int YamlMapReader::getInt(const std::string& key, int fallback, int min, int max) {
  // Read as 64 bits, so that 4294967296 is "out of range", not a wrapped value.
  return static_cast<int>(getInt64(key, fallback, min, max));
}

int64_t YamlMapReader::getInt64(const std::string& key, int64_t fallback, int64_t min, int64_t max) {
  const YAML::Node n = take(key);
  if (!n) return fallback;
  const std::string range = "[" + std::to_string(min) + ", " + std::to_string(max) + "]";
  long long v = 0;
  try {
    if (!n.IsScalar()) throw YAML::BadConversion(n.Mark());
    v = n.as<long long>();
  } catch (const YAML::Exception&) {
    const bool any = min == INT64_MIN && max == INT64_MAX;
    const bool any_int = min == INT32_MIN && max == INT32_MAX;
    fail(key, "must be an integer" + (any || any_int ? std::string() : " in " + range));
    return fallback;
  }
  if (v < min || v > max) {
    fail(key, "must lie in " + range + " (is " + std::to_string(v) + ")");
    return fallback;
  }
  return static_cast<int64_t>(v);
}

int64_t YamlMapReader::requireInt64(const std::string& key, int64_t min, int64_t max) {
  if (!has(key)) fail(key, "is missing");
  return getInt64(key, 0, min, max);
}

uint64_t YamlMapReader::getUint64(const std::string& key, uint64_t fallback) {
  const YAML::Node n = take(key);
  if (!n) return fallback;
  try {
    // yaml-cpp reads "-1" as an unsigned value wrapped around: refuse the sign before converting.
    if (!n.IsScalar() || n.Scalar().find('-') != std::string::npos) throw YAML::BadConversion(n.Mark());
    return static_cast<uint64_t>(n.as<unsigned long long>());
  } catch (const YAML::Exception&) {
    fail(key, "must be an integer in [0, " + std::to_string(UINT64_MAX) + "]");
    return fallback;
  }
}

bool YamlMapReader::getBool(const std::string& key, bool fallback) {
  const YAML::Node n = take(key);
  if (!n) return fallback;
  try {
    if (!n.IsScalar()) throw YAML::BadConversion(n.Mark());
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    fail(key, "must be true or false");
    return fallback;
  }
}

std::string YamlMapReader::getString(const std::string& key, const std::string& fallback) {
  const YAML::Node n = take(key);
  if (!n) return fallback;
  // yaml-cpp turns null into the text "null"; a missing value is an error, not a name.
  if (!n.IsScalar()) {
    fail(key, "must be a string");
    return fallback;
  }
  return n.Scalar();
}

std::string YamlMapReader::requireString(const std::string& key) {
  if (!has(key)) fail(key, "is missing");
  std::string v = getString(key, "");
  if (has(key) && v.empty()) fail(key, "must not be empty");
  return v;
}

std::string YamlMapReader::getChoice(const std::string& key, const std::string& fallback,
                                     const std::vector<std::string>& choices) {
  const std::string v = getString(key, fallback);
  if (std::find(choices.begin(), choices.end(), v) != choices.end()) return v;
  std::string list;
  for (size_t i = 0; i < choices.size(); ++i)
    list += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + choices[i];
  fail(key, "must be " + list + " (is '" + v + "')");
  return fallback;
}

std::vector<double> YamlMapReader::getDoubles(const std::string& key) {
  return getDoubles(key, closedRange(-HUGE_VAL, HUGE_VAL));
}

std::vector<double> YamlMapReader::getDoubles(const std::string& key, const ValueRange& range) {
  const YAML::Node n = take(key);
  std::vector<double> out;
  if (!n) return out;
  if (!n.IsSequence()) {
    fail(key, "must be a list of numbers");
    return out;
  }
  out.reserve(n.size());
  for (size_t i = 0; i < n.size(); ++i) {
    const YAML::Node e = n[i];
    double v = 0.0;
    if (!toDouble(e, key, "entry " + std::to_string(i), v)) return {};
    if (!range.contains(v)) {
      failAt(e, "key '" + path(key) + "' entry " + std::to_string(i) + " must lie in " + range.describe() +
                    " (is " + numberText(v) + ")");
      return {};
    }
    out.push_back(v);
  }
  return out;
}

std::vector<int> YamlMapReader::getInts(const std::string& key, int min, int max) {
  const YAML::Node n = take(key);
  std::vector<int> out;
  if (!n) return out;
  if (!n.IsSequence()) {
    fail(key, "must be a list of integers");
    return out;
  }
  const std::string range = "[" + std::to_string(min) + ", " + std::to_string(max) + "]";
  for (size_t i = 0; i < n.size(); ++i) {
    const YAML::Node e = n[i];
    const std::string what = "key '" + path(key) + "' entry " + std::to_string(i);
    long long v = 0;
    try {
      if (!e.IsScalar()) throw YAML::BadConversion(e.Mark());
      v = e.as<long long>();
    } catch (const YAML::Exception&) {
      failAt(e, what + " must be an integer in " + range);
      return {};
    }
    if (v < min || v > max) {
      failAt(e, what + " must lie in " + range + " (is " + std::to_string(v) + ")");
      return {};
    }
    out.push_back(static_cast<int>(v));
  }
  return out;
}

std::vector<std::string> YamlMapReader::getStrings(const std::string& key) {
  const YAML::Node n = take(key);
  std::vector<std::string> out;
  if (!n) return out;
  if (!n.IsSequence()) {
    fail(key, "must be a list of strings");
    return out;
  }
  for (size_t i = 0; i < n.size(); ++i) {
    const YAML::Node e = n[i];
    if (!e.IsScalar()) {
      failAt(e, "key '" + path(key) + "' entry " + std::to_string(i) + " must be a string");
      return {};
    }
    out.push_back(e.Scalar());
  }
  return out;
}

std::vector<std::vector<double>> YamlMapReader::getDoubleTuples(const std::string& key, size_t arity,
                                                                const ValueRange& range) {
  const YAML::Node n = take(key);
  std::vector<std::vector<double>> out;
  if (!n) return out;
  const std::string shape = "a list of " + std::to_string(arity) + " numbers";
  if (!n.IsSequence()) {
    fail(key, "must be a list whose entries are " + shape);
    return out;
  }
  for (size_t i = 0; i < n.size(); ++i) {
    const YAML::Node e = n[i];
    const std::string entry = "entry " + std::to_string(i);
    if (!e.IsSequence() || e.size() != arity) {
      failAt(e, "key '" + path(key) + "' " + entry + " must be " + shape);
      return {};
    }
    std::vector<double> t(arity, 0.0);
    for (size_t j = 0; j < arity; ++j) {
      const std::string item = entry + " item " + std::to_string(j);
      if (!toDouble(e[j], key, item, t[j])) return {};
      if (!range.contains(t[j])) {
        failAt(e[j], "key '" + path(key) + "' " + item + " must lie in " + range.describe() + " (is " +
                         numberText(t[j]) + ")");
        return {};
      }
    }
    out.push_back(std::move(t));
  }
  return out;
}

YAML::Node YamlMapReader::child(const std::string& key) {
  return take(key);
}

YamlMapReader YamlMapReader::childReader(const std::string& key) {
  YAML::Node c = child(key);
  return YamlMapReader(c ? c : YAML::Node(YAML::NodeType::Map), file_, path(key));
}

Status YamlMapReader::finish() {
  if (!status_.isOk() || !node_ || !node_.IsMap()) return status_;
  std::set<std::string> seen;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) {
      failAt(kv.first, "keys of " + (where_.empty() ? std::string("the document") : "'" + where_ + "'") +
                           " must be names, not lists or maps");
      break;
    }
    const std::string& k = kv.first.Scalar();
    if (std::find(known_.begin(), known_.end(), k) == known_.end()) {
      failAt(kv.first, "unknown key '" + path(k) + "'");
      break;
    }
    // yaml-cpp keeps both entries of a repeated key and answers with the first: the second, which a user
    // editing the file meant, would be ignored unseen.
    if (!seen.insert(k).second) {
      failAt(kv.first, "key '" + path(k) + "' appears twice");
      break;
    }
  }
  return status_;
}

MountPose readMountPose(YamlMapReader& r) {
  const ValueRange xyz = closedRange(-kMountTranslationLimit, kMountTranslationLimit);
  const ValueRange angle = closedRange(-2.0 * std::numbers::pi, 2.0 * std::numbers::pi);
  MountPose m;
  m.x = r.getDouble("x", 0.0, xyz);
  m.y = r.getDouble("y", 0.0, xyz);
  m.z = r.getDouble("z", 0.0, xyz);
  m.roll = r.getDouble("roll", 0.0, angle);
  m.pitch = r.getDouble("pitch", 0.0, angle);
  m.yaw = r.getDouble("yaw", 0.0, angle);
  return m;
}

void emitMountPose(YAML::Emitter& out, const MountPose& m) {
  out << YAML::Flow << YAML::BeginMap << YAML::Key << "x" << YAML::Value << m.x << YAML::Key << "y"
      << YAML::Value << m.y << YAML::Key << "z" << YAML::Value << m.z << YAML::Key << "roll" << YAML::Value
      << m.roll << YAML::Key << "pitch" << YAML::Value << m.pitch << YAML::Key << "yaw" << YAML::Value
      << m.yaw << YAML::EndMap;
}

}  // namespace tread
