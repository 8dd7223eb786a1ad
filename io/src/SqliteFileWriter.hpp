#pragma once
/// @file SqliteFileWriter.hpp
/// Writer of one rosbag2 sqlite3 `.db3` file with the current rosbag2 schema (private to the io module).

#include <memory>
#include <string>

#include "BagFileWriter.hpp"

struct sqlite3;
struct sqlite3_stmt;

namespace tread {

/// Creates the tables rosbag2 (schema version 4) writes: schema, metadata, topics (with
/// type_description_hash), message_definitions, messages + timestamp_idx; all rows go in one transaction.
class SqliteFileWriter : public BagFileWriter {
 public:
  /// @return IoError naming the path if the database cannot be created.
  static Expected<std::unique_ptr<SqliteFileWriter>> create(const std::string& path);
  ~SqliteFileWriter() override;
  SqliteFileWriter(const SqliteFileWriter&) = delete;
  SqliteFileWriter& operator=(const SqliteFileWriter&) = delete;

  Status addTopic(const BagTopic& topic, uint16_t id) override;
  Status write(const BagMessage& msg, uint16_t topic_id) override;
  Status finish(const std::string& metadata_yaml) override;

 private:
  explicit SqliteFileWriter(std::string path) : path_(std::move(path)) {}
  Status exec(const std::string& sql);
  Status error(const std::string& what) const;

  std::string path_;
  sqlite3* db_ = nullptr;
  sqlite3_stmt* insert_ = nullptr;
};

}  // namespace tread
