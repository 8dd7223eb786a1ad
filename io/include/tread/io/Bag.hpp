#pragma once
/// @file Bag.hpp
/// One reader and one writer interface for ROS 2 bags in both storages (sqlite3 `.db3` and MCAP).

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "tread/core/Status.hpp"

namespace tread {

/// Storage plugin of a bag.
enum class BagStorage { Sqlite3, Mcap };

/// A topic as the bag declares it.
struct BagTopic {
  std::string name;  ///< e.g. "/scan"
  std::string type;  ///< e.g. "sensor_msgs/msg/LaserScan"
  std::string serialization_format = "cdr";
  std::string offered_qos_profiles;   ///< verbatim, as rosbag2 stores it
  std::string type_description_hash;  ///< metadata version >= 8, may be empty
  int64_t message_count = 0;
  /// Message definition text as the bag carries it (MCAP Schema data, sqlite3 `message_definitions`);
  /// may be empty. Carried through conversions so a converted bag stays self-describing.
  std::string message_definition;
  std::string definition_encoding;  ///< e.g. "ros2msg"; empty when there is no definition
};

/// One serialized message: topic, receive time and the CDR payload (with its 4-byte encapsulation header).
struct BagMessage {
  std::string topic;
  int64_t log_time_ns = 0;
  std::vector<uint8_t> data;
};

/// What a reader found of rosbag2's zstd compression (doc/bags.md), counted from the files and the data.
struct BagCompressionCounts {
  int64_t compressed_files = 0;     ///< storage files compressed whole (FILE mode, `x_0.db3.zstd`)
  int64_t compressed_messages = 0;  ///< messages read so far that were zstd frames (MESSAGE mode)
  /// MCAP's own chunk compression, inside the storage files (not rosbag2's): chunks by compression, ""
  /// for uncompressed chunks. Empty for sqlite3 and for MCAP files without chunks.
  std::map<std::string, int64_t> mcap_chunks;
};

/// metadata.yaml's `custom_data` (rosbag2 metadata version >= 6): free string pairs a writer stores with the
/// bag. tread's own keys start with `tread.` (doc/bags.md).
using BagCustomData = std::map<std::string, std::string>;

/// The bag a bag path names, as an absolute path with links resolved: a folder as it is; a storage file in a
/// folder that holds metadata.yaml, that folder (`B/B_0.db3` is the bag B, its truth and metadata beside it);
/// anything else (a lone `.db3` / `.mcap`), the file itself.
std::filesystem::path bagPathOf(const std::string& path);

/// Reads a bag folder (metadata.yaml + files) or a single `.db3` / `.mcap` file, read-only: inputs are
/// never modified (sqlite is opened immutable, so a WAL-mode file creates nothing beside it).
class BagReader {
 public:
  virtual ~BagReader() = default;

  /// Opens a bag; detects the storage from metadata.yaml or the file extension / magic.
  /// A folder without metadata.yaml is rebuilt from its files (as `ros2 bag reindex` does). rosbag2's zstd
  /// compression is read in both modes (doc/bags.md): FILE (`.zstd` storage files, decompressed into a
  /// temporary file that lives as long as the reader) and MESSAGE (each message decompressed as it is read).
  /// @return BadInput naming the file and what is wrong for missing, truncated or corrupt bags.
  static Expected<std::unique_ptr<BagReader>> open(const std::string& path);

  virtual BagStorage storage() const = 0;
  /// Topics with their message counts (counted from the data, not trusted from metadata).
  virtual const std::vector<BagTopic>& topics() const = 0;
  /// Paths of the storage files, in order.
  virtual const std::vector<std::string>& files() const = 0;
  /// Metadata version of metadata.yaml, 0 when rebuilt.
  virtual int metadataVersion() const = 0;
  /// True when the bag had no metadata.yaml and it was rebuilt from the files.
  virtual bool reindexed() const = 0;
  /// What the open noticed and read past, one sentence each, for a command to show: a storage file in the
  /// folder that metadata.yaml does not list (not read, as rosbag2 reads only the listed files), a metadata
  /// version newer than the newest tread knows, a topic whose message count in metadata.yaml differs from
  /// the files' (topics() has the files' count).
  virtual const std::vector<std::string>& notes() const = 0;
  /// metadata.yaml's `custom_data` (empty without metadata.yaml, or when it has none).
  virtual const BagCustomData& customData() const = 0;
  /// Next message in log-time order across all files.
  /// @return true and fills `msg`, false at the end, or BadInput on corrupt data.
  virtual Expected<bool> next(BagMessage& msg) = 0;
  /// Restarts from the first message.
  virtual Status rewind() = 0;
  /// The storage files compressed whole, and the messages decompressed one by one among those read from the
  /// files since the open or the last rewind (the merge reads one message ahead per file; a whole pass
  /// gives the bag's total).
  virtual BagCompressionCounts compression() const = 0;
};

/// Writes a bag folder as `ros2 bag record` does: `<folder>/<folder>_0.db3` or `.mcap` plus metadata.yaml.
/// Writes go to a temporary folder renamed into place on close(), so an interrupted write leaves nothing.
class BagWriter {
 public:
  virtual ~BagWriter() = default;

  /// @param path the bag folder to create; it must not exist. @param storage the storage plugin.
  /// @param mcap_compression "none", "lz4" or "zstd" (MCAP only).
  static Expected<std::unique_ptr<BagWriter>> create(const std::string& path, BagStorage storage,
                                                     const std::string& mcap_compression = "zstd");

  /// Declares a topic before writing to it.
  virtual Status addTopic(const BagTopic& topic) = 0;
  /// Appends one message to a declared topic.
  virtual Status write(const BagMessage& msg) = 0;
  /// Sets what metadata.yaml's `custom_data` will hold (written on close()).
  virtual void setCustomData(BagCustomData data) = 0;
  /// Finishes the files, writes metadata.yaml and moves the bag into place.
  virtual Status close() = 0;
};

}  // namespace tread
