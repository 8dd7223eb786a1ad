#pragma once
/// @file BagMetadata.hpp
/// rosbag2's metadata.yaml (versions 4-9): what a bag folder declares (private to the io module).

#include <cstdint>
#include <string>
#include <vector>

#include "tread/core/Status.hpp"
#include "tread/io/Bag.hpp"

namespace tread {

/// One entry of metadata.yaml `files` (version >= 5).
struct BagFileInfo {
  std::string path;
  int64_t start_ns = 0;
  int64_t duration_ns = 0;
  int64_t message_count = 0;
};

/// The `rosbag2_bagfile_information` map.
struct BagMetadata {
  int version = 0;
  std::string storage_identifier;  ///< "sqlite3" or "mcap"
  std::vector<std::string> relative_file_paths;
  int64_t start_ns = 0;
  int64_t duration_ns = 0;
  int64_t message_count = 0;
  std::vector<BagTopic> topics;  ///< message_count as declared
  std::vector<BagFileInfo> files;
  std::string compression_format;
  std::string compression_mode;
  std::string ros_distro;
  BagCustomData custom_data;  ///< `custom_data` (version >= 6); rendered `~` when empty, as rosbag2 does
};

/// Parses metadata.yaml. @return BadInput naming the file (and line) for malformed YAML or missing keys.
Expected<BagMetadata> readBagMetadata(const std::string& path);
/// Renders metadata.yaml as rosbag2 writes it for `meta.version` (written: 8).
std::string renderBagMetadata(const BagMetadata& meta);

}  // namespace tread
