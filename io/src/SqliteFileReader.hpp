#pragma once
/// @file SqliteFileReader.hpp
/// Reader of one rosbag2 sqlite3 `.db3` file, opened read-only and immutable (private to the io module).

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "BagFileReader.hpp"

struct sqlite3;
struct sqlite3_stmt;

namespace tread {

/// Reads `topics`, `messages` and, when present, `message_definitions`. The file is opened through a
/// `file:...?immutable=1` URI with SQLITE_OPEN_READONLY, so sqlite never writes, locks, or creates
/// `-shm`/`-wal` files beside it (a WAL-mode file opened read-write would). A file with a non-empty `-wal`
/// log beside it (a recorder that stopped without closing it) is read with its log from a private copy in the
/// temporary folder, removed when the reader closes: the log holds the last messages recorded.
class SqliteFileReader : public BagFileReader {
 public:
  /// @return NotFound for a missing file, BadInput for a file that is not a rosbag2 sqlite3 database.
  static Expected<std::unique_ptr<SqliteFileReader>> open(const std::string& path);
  ~SqliteFileReader() override;
  SqliteFileReader(const SqliteFileReader&) = delete;
  SqliteFileReader& operator=(const SqliteFileReader&) = delete;

  const std::vector<BagTopic>& topics() const override { return topics_; }
  Expected<bool> next(BagMessage& msg) override;
  Status rewind() override;

 private:
  explicit SqliteFileReader(std::string path) : path_(std::move(path)) {}
  Status load();
  Status error(const std::string& what) const;

  std::string path_;
  std::string private_copy_;  ///< folder of the copy read for a -wal log, removed by the destructor
  sqlite3* db_ = nullptr;
  sqlite3_stmt* iter_ = nullptr;
  std::vector<BagTopic> topics_;
  std::map<int64_t, size_t> topic_of_id_;
};

}  // namespace tread
