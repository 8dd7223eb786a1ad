#include "BagMetadata.hpp"

#include <type_traits>

#include <yaml-cpp/yaml.h>

#include "tread/core/InputFile.hpp"
#include "tread/core/Limits.hpp"
#include "tread/core/Utf8.hpp"
#include "tread/yaml/YamlText.hpp"

namespace tread {

namespace {

std::string lineOf(const YAML::Node& n) {
  std::string out;
  if (n.Mark().line >= 0) out.append(":").append(std::to_string(n.Mark().line + 1));
  return out;
}

/// YAML text is Unicode: a string that is not UTF-8 would not survive renderBagMetadata (yaml-cpp's emitter
/// writes U+FFFD for it), so bag convert would change the topic's type or name without a word.
void requireUtf8(const std::string& value, const YAML::Node& n, const char* key, const std::string& path) {
  if (!isValidUtf8(value))
    throw StatusError(
        Status::badInput(path + lineOf(n) + ": metadata.yaml key '" + key + "' is not valid UTF-8"));
}

template <typename T>
T get(const YAML::Node& map, const char* key, const std::string& path, T fallback, bool required) {
  const YAML::Node n = map[key];
  if (!n || n.IsNull()) {
    if (required)
      throw StatusError(Status::badInput(path + lineOf(map) + ": metadata.yaml lacks key '" + key + "'"));
    return fallback;
  }
  try {
    T value = n.as<T>();
    if constexpr (std::is_same_v<T, std::string>) requireUtf8(value, n, key, path);
    return value;
  } catch (const YAML::Exception&) {
    throw StatusError(
        Status::badInput(path + lineOf(n) + ": metadata.yaml key '" + key + "' has a bad value"));
  }
}

int64_t nested(const YAML::Node& map, const char* key, const char* sub, const std::string& path) {
  const YAML::Node n = map[key];
  if (!n || !n.IsMap()) return 0;
  return get<int64_t>(n, sub, path, 0, false);
}

}  // namespace

Expected<BagMetadata> readBagMetadata(const std::string& path) {
  YAML::Node root;
  // Read through the input-file rule: a metadata.yaml that is a folder, a FIFO or a link loop is refused by
  // name, and the size bound holds before the parser allocates.
  auto text = readInputFile(path, kMaxYamlBytes);
  if (!text) return text.status();
  try {
    root = YAML::Load(*text);
  } catch (const YAML::Exception& e) {
    return Status::badInput(path + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " + e.msg);
  }
  try {
    const YAML::Node info = root["rosbag2_bagfile_information"];
    if (!info || !info.IsMap())
      return Status::badInput(path + ": not a rosbag2 metadata.yaml (no 'rosbag2_bagfile_information' map)");
    BagMetadata m;
    m.version = get<int>(info, "version", path, 0, true);
    m.storage_identifier = get<std::string>(info, "storage_identifier", path, "", true);
    m.start_ns = nested(info, "starting_time", "nanoseconds_since_epoch", path);
    m.duration_ns = nested(info, "duration", "nanoseconds", path);
    m.message_count = get<int64_t>(info, "message_count", path, 0, false);
    m.compression_format = get<std::string>(info, "compression_format", path, "", false);
    m.compression_mode = get<std::string>(info, "compression_mode", path, "", false);
    m.ros_distro = get<std::string>(info, "ros_distro", path, "", false);
    if (const YAML::Node files = info["relative_file_paths"]; files && files.IsSequence())
      for (const auto& f : files) {
        m.relative_file_paths.push_back(f.as<std::string>());
        requireUtf8(m.relative_file_paths.back(), f, "relative_file_paths", path);
      }
    if (const YAML::Node topics = info["topics_with_message_count"]; topics && topics.IsSequence()) {
      for (const auto& t : topics) {
        const YAML::Node tm = t["topic_metadata"];
        if (!tm || !tm.IsMap())
          return Status::badInput(path + lineOf(t) +
                                  ": topics_with_message_count entry lacks 'topic_metadata'");
        BagTopic topic;
        topic.name = get<std::string>(tm, "name", path, "", true);
        topic.type = get<std::string>(tm, "type", path, "", true);
        topic.serialization_format = get<std::string>(tm, "serialization_format", path, "cdr", false);
        topic.offered_qos_profiles = get<std::string>(tm, "offered_qos_profiles", path, "", false);
        topic.type_description_hash = get<std::string>(tm, "type_description_hash", path, "", false);
        topic.message_count = get<int64_t>(t, "message_count", path, 0, false);
        m.topics.push_back(std::move(topic));
      }
    }
    if (const YAML::Node files = info["files"]; files && files.IsSequence()) {
      for (const auto& f : files) {
        BagFileInfo fi;
        fi.path = get<std::string>(f, "path", path, "", true);
        fi.start_ns = nested(f, "starting_time", "nanoseconds_since_epoch", path);
        fi.duration_ns = nested(f, "duration", "nanoseconds", path);
        fi.message_count = get<int64_t>(f, "message_count", path, 0, false);
        m.files.push_back(std::move(fi));
      }
    }
    // As rosbag2 reads it (rosbag2_storage's yaml.hpp): from version 6 on, a map of strings; a scalar in its
    // place is no data, an empty value the empty string, and of a key given twice the first counts.
    if (const YAML::Node custom = info["custom_data"]; m.version >= 6 && custom && custom.IsMap()) {
      for (const auto& kv : custom) {
        if (!kv.first.IsScalar() || !(kv.second.IsScalar() || kv.second.IsNull()))
          return Status::badInput(path + lineOf(kv.first) +
                                  ": metadata.yaml custom_data holds an entry that is not a string pair");
        const std::string key = kv.first.as<std::string>();
        const std::string value = kv.second.IsNull() ? std::string() : kv.second.as<std::string>();
        requireUtf8(key, kv.first, "custom_data", path);
        requireUtf8(value, kv.first, "custom_data", path);
        m.custom_data.emplace(key, value);
      }
    } else if (m.version >= 6 && custom && custom.IsSequence()) {
      return Status::badInput(path + lineOf(custom) + ": metadata.yaml key 'custom_data' is not a map");
    }
    // Version 4 has relative_file_paths only; later versions also `files`. Either names the storage files.
    if (m.relative_file_paths.empty())
      for (const auto& f : m.files) m.relative_file_paths.push_back(f.path);
    return m;
  } catch (const StatusError& e) {
    return e.status();
  } catch (const YAML::Exception& e) {
    return Status::badInput(path + ":" + std::to_string(e.mark.line + 1) + ": bad metadata.yaml: " + e.msg);
  }
}

std::string renderBagMetadata(const BagMetadata& m) {
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "rosbag2_bagfile_information" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "version" << YAML::Value << m.version;
  out << YAML::Key << "storage_identifier" << YAML::Value << YamlText{m.storage_identifier};
  out << YAML::Key << "duration" << YAML::Value << YAML::BeginMap << YAML::Key << "nanoseconds" << YAML::Value
      << m.duration_ns << YAML::EndMap;
  out << YAML::Key << "starting_time" << YAML::Value << YAML::BeginMap << YAML::Key
      << "nanoseconds_since_epoch" << YAML::Value << m.start_ns << YAML::EndMap;
  out << YAML::Key << "message_count" << YAML::Value << m.message_count;
  out << YAML::Key << "topics_with_message_count" << YAML::Value << YAML::BeginSeq;
  for (const auto& t : m.topics) {
    out << YAML::BeginMap << YAML::Key << "topic_metadata" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "name" << YAML::Value << YamlText{t.name};
    out << YAML::Key << "type" << YAML::Value << YamlText{t.type};
    out << YAML::Key << "serialization_format" << YAML::Value << YamlText{t.serialization_format};
    out << YAML::Key << "offered_qos_profiles" << YAML::Value << YAML::DoubleQuoted << t.offered_qos_profiles;
    out << YAML::Key << "type_description_hash" << YAML::Value << YAML::DoubleQuoted
        << t.type_description_hash;
    out << YAML::EndMap << YAML::Key << "message_count" << YAML::Value << t.message_count << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "compression_format" << YAML::Value << YAML::DoubleQuoted << m.compression_format;
  out << YAML::Key << "compression_mode" << YAML::Value << YAML::DoubleQuoted << m.compression_mode;
  out << YAML::Key << "relative_file_paths" << YAML::Value << YamlTexts{m.relative_file_paths};
  out << YAML::Key << "files" << YAML::Value << YAML::BeginSeq;
  for (const auto& f : m.files) {
    out << YAML::BeginMap << YAML::Key << "path" << YAML::Value << YamlText{f.path};
    out << YAML::Key << "starting_time" << YAML::Value << YAML::BeginMap << YAML::Key
        << "nanoseconds_since_epoch" << YAML::Value << f.start_ns << YAML::EndMap;
    out << YAML::Key << "duration" << YAML::Value << YAML::BeginMap << YAML::Key << "nanoseconds"
        << YAML::Value << f.duration_ns << YAML::EndMap;
    out << YAML::Key << "message_count" << YAML::Value << f.message_count << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "custom_data" << YAML::Value;
  if (m.custom_data.empty())
    out << YAML::Null;
  else
    out << YamlTextMap{m.custom_data};
  out << YAML::Key << "ros_distro" << YAML::Value << YAML::DoubleQuoted << m.ros_distro;
  out << YAML::EndMap << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace tread
