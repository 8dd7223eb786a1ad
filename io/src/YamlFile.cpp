#include "tread/io/YamlFile.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace tread {

Expected<YAML::Node> loadYamlFile(const std::string& path) {
  if (!std::filesystem::exists(path)) return Status::notFound(path + ": no such file");
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::ParserException& e) {
    return Status::badInput(path + ": line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  } catch (const YAML::Exception& e) {
    return Status::badInput(path + ": " + e.what());
  }
}

YamlMapReader::YamlMapReader(const YAML::Node& node, std::string file, std::string where)
    : node_(node), file_(std::move(file)), where_(std::move(where)) {
  if (node_ && !node_.IsMap() && !node_.IsNull())
    status_ = Status::badInput(file_ + ": " + lineOf(node_) + (where_.empty() ? "document" : where_) +
                               " must be a map");
}

std::string YamlMapReader::lineOf(const YAML::Node& n) const {
  if (!n || n.Mark().line < 0) return "";
  return "line " + std::to_string(n.Mark().line + 1) + ": ";
}

bool YamlMapReader::has(const std::string& key) const {
  return node_ && node_.IsMap() && node_[key];
}

void YamlMapReader::fail(const std::string& key, const std::string& what) {
  if (!status_.isOk()) return;
  YAML::Node at = has(key) ? node_[key] : node_;
  status_ = Status::badInput(file_ + ": " + lineOf(at) + "key '" + path(key) + "' " + what);
}

double YamlMapReader::getDouble(const std::string& key, double fallback) {
  known_.push_back(key);
  if (!has(key)) return fallback;
  try {
    const double v = node_[key].as<double>();
    if (!std::isfinite(v)) fail(key, "must be a finite number");
    return v;
  } catch (const YAML::Exception&) {
    fail(key, "must be a number");
    return fallback;
  }
}

double YamlMapReader::requireDouble(const std::string& key) {
  if (!has(key)) fail(key, "is missing");
  return getDouble(key, 0.0);
}

double YamlMapReader::getNonNegative(const std::string& key, double fallback) {
  const double v = getDouble(key, fallback);
  if (v < 0.0) fail(key, "must not be negative (is " + std::to_string(v) + ")");
  return v;
}

int YamlMapReader::getInt(const std::string& key, int fallback) {
  known_.push_back(key);
  if (!has(key)) return fallback;
  try {
    return node_[key].as<int>();
  } catch (const YAML::Exception&) {
    fail(key, "must be an integer");
    return fallback;
  }
}

bool YamlMapReader::getBool(const std::string& key, bool fallback) {
  known_.push_back(key);
  if (!has(key)) return fallback;
  try {
    return node_[key].as<bool>();
  } catch (const YAML::Exception&) {
    fail(key, "must be true or false");
    return fallback;
  }
}

std::string YamlMapReader::getString(const std::string& key, const std::string& fallback) {
  known_.push_back(key);
  if (!has(key)) return fallback;
  try {
    return node_[key].as<std::string>();
  } catch (const YAML::Exception&) {
    fail(key, "must be a string");
    return fallback;
  }
}

std::string YamlMapReader::requireString(const std::string& key) {
  if (!has(key)) fail(key, "is missing");
  return getString(key, "");
}

std::vector<double> YamlMapReader::getDoubles(const std::string& key) {
  known_.push_back(key);
  std::vector<double> out;
  if (!has(key)) return out;
  const YAML::Node n = node_[key];
  if (!n.IsSequence()) {
    fail(key, "must be a list of numbers");
    return out;
  }
  try {
    for (const auto& e : n) out.push_back(e.as<double>());
  } catch (const YAML::Exception&) {
    fail(key, "must be a list of numbers");
  }
  return out;
}

YAML::Node YamlMapReader::child(const std::string& key) {
  known_.push_back(key);
  if (!has(key)) return YAML::Node(YAML::NodeType::Undefined);
  return node_[key];
}

YamlMapReader YamlMapReader::childReader(const std::string& key) {
  YAML::Node c = child(key);
  return YamlMapReader(c ? c : YAML::Node(YAML::NodeType::Map), file_, path(key));
}

Status YamlMapReader::finish() {
  if (!status_.isOk() || !node_ || !node_.IsMap()) return status_;
  for (const auto& kv : node_) {
    const auto k = kv.first.as<std::string>();
    if (std::find(known_.begin(), known_.end(), k) == known_.end()) {
      status_ = Status::badInput(file_ + ": " + lineOf(kv.first) + "unknown key '" + path(k) + "'");
      break;
    }
  }
  return status_;
}

}  // namespace tread
