#include "SqliteFileReader.hpp"

#include <sqlite3.h>

#include <signal.h>
#include <stdlib.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "tread/core/Limits.hpp"

namespace tread {

namespace {

/// `file:` URI of a path (characters with a meaning in URIs percent-encoded) with its query.
std::string fileUri(const std::string& path, const char* query) {
  static const char* hex = "0123456789ABCDEF";
  std::string out = "file:";
  for (unsigned char c : std::filesystem::absolute(path).string()) {
    if (std::isalnum(c) || c == '/' || c == '-' || c == '_' || c == '.' || c == '~') {
      out.push_back(static_cast<char>(c));
    } else {
      out.push_back('%');
      out.push_back(hex[c >> 4]);
      out.push_back(hex[c & 15]);
    }
  }
  return out + query;
}

constexpr const char* kCopyPrefix = "tread-wal-";

/// Removes the copies that readers of processes no longer running left behind (killed before their
/// destructor ran): `tread-wal-<pid>-XXXXXX` whose pid is gone. A copy holds a whole .db3.
void removeOrphanedCopies(const std::filesystem::path& tmp) {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(tmp, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(kCopyPrefix, 0) != 0) continue;
    const char* digits = name.c_str() + std::strlen(kCopyPrefix);
    char* end = nullptr;
    const long pid = std::strtol(digits, &end, 10);
    if (end == digits || *end != '-' || pid <= 0) continue;
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) fs::remove_all(e.path(), ec);
  }
}

/// A fresh private folder under the system's temporary folder, named with this process's id so that a
/// later reader can tell an orphan, or "" when none can be made.
std::string makePrivateFolder() {
  std::error_code ec;
  const std::filesystem::path tmp = std::filesystem::temp_directory_path(ec);
  if (ec) return {};
  removeOrphanedCopies(tmp);
  std::string pattern = (tmp / (std::string(kCopyPrefix) + std::to_string(::getpid()) + "-XXXXXX")).string();
  return ::mkdtemp(pattern.data()) ? pattern : std::string();
}

std::string columnText(sqlite3_stmt* st, int col) {
  const unsigned char* t = sqlite3_column_text(st, col);
  return t ? reinterpret_cast<const char*>(t) : "";
}

/// Finalizes a statement when leaving scope.
struct Statement {
  sqlite3_stmt* st = nullptr;
  ~Statement() { sqlite3_finalize(st); }
};

}  // namespace

Expected<std::unique_ptr<SqliteFileReader>> SqliteFileReader::open(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return Status::notFound(path + ": no such bag file");
  std::unique_ptr<SqliteFileReader> r(new SqliteFileReader(path));
  // A recorder that stopped without closing the file (killed, power lost) leaves its last messages in the
  // write-ahead log beside it, which an immutable open ignores. Reading the log needs a shared-memory file
  // beside the database, which must not appear in the user's (perhaps read-only) bag folder: the file and
  // its log are read from a private copy instead.
  const fs::path wal = path + "-wal";
  std::string opened = path;
  const char* query = "?immutable=1";
  if (fs::is_regular_file(wal, ec) && fs::file_size(wal, ec) > 0 && !ec) {
    r->private_copy_ = makePrivateFolder();
    if (r->private_copy_.empty())
      return Status::ioError(path + ": cannot make a folder to read its -wal log in");
    opened = (fs::path(r->private_copy_) / fs::path(path).filename()).string();
    fs::copy_file(path, opened, ec);
    if (!ec) fs::copy_file(wal, opened + "-wal", ec);
    if (ec)
      return Status::ioError(path + ": cannot copy it with its -wal log to " + r->private_copy_ + " (" +
                             ec.message() + ")");
    query = "?mode=ro";
  }
  if (sqlite3_open_v2(fileUri(opened, query).c_str(), &r->db_, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI,
                      nullptr) != SQLITE_OK)
    return r->error("cannot open as sqlite3");
  if (Status s = r->load(); !s) return s;
  return r;
}

SqliteFileReader::~SqliteFileReader() {
  sqlite3_finalize(iter_);
  sqlite3_close(db_);
  if (!private_copy_.empty()) {
    std::error_code ec;
    std::filesystem::remove_all(private_copy_, ec);
  }
}

Status SqliteFileReader::error(const std::string& what) const {
  const int code = db_ ? sqlite3_errcode(db_) : SQLITE_ERROR;
  const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
  if (code == SQLITE_IOERR) return Status::ioError(path_ + ": " + what + ": " + msg);
  // sqlite reports a corrupt size in the file (a record or sort far larger than the file) as out of memory:
  // the file is bad input (found by fuzz/fuzz_bag_db3), not an internal error.
  if (code == SQLITE_NOMEM)
    return Status::badInput(path_ + ": " + what + ": " + msg + " (corrupt sqlite3 file?)");
  return Status::badInput(path_ + ": " + what + ": " + msg);
}

Status SqliteFileReader::load() {
  // Which optional columns and tables exist (they changed across rosbag2 releases).
  bool has_hash = false, has_definitions = false, has_topics = false, has_messages = false;
  {
    Statement st;
    if (sqlite3_prepare_v2(db_, "SELECT name FROM sqlite_master WHERE type='table'", -1, &st.st, nullptr) !=
        SQLITE_OK)
      return error("not a readable sqlite3 database");
    int rc;
    while ((rc = sqlite3_step(st.st)) == SQLITE_ROW) {
      const std::string name = columnText(st.st, 0);
      has_topics |= name == "topics";
      has_messages |= name == "messages";
      has_definitions |= name == "message_definitions";
    }
    if (rc != SQLITE_DONE) return error("cannot list tables");
  }
  if (!has_topics || !has_messages)
    return Status::badInput(path_ +
                            ": sqlite3 file is not a rosbag2 bag (no 'topics' and 'messages' tables)");
  {
    Statement st;
    if (sqlite3_prepare_v2(db_, "PRAGMA table_info(topics)", -1, &st.st, nullptr) != SQLITE_OK)
      return error("cannot read the topics table");
    while (sqlite3_step(st.st) == SQLITE_ROW) has_hash |= columnText(st.st, 1) == "type_description_hash";
  }
  {
    Statement st;
    const std::string sql = std::string("SELECT id, name, type, serialization_format, offered_qos_profiles") +
                            (has_hash ? ", type_description_hash" : "") + " FROM topics ORDER BY id";
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &st.st, nullptr) != SQLITE_OK)
      return error("cannot read the topics table");
    int rc;
    while ((rc = sqlite3_step(st.st)) == SQLITE_ROW) {
      BagTopic t;
      t.name = columnText(st.st, 1);
      t.type = columnText(st.st, 2);
      t.serialization_format = columnText(st.st, 3);
      t.offered_qos_profiles = columnText(st.st, 4);
      if (has_hash) t.type_description_hash = columnText(st.st, 5);
      topic_of_id_[sqlite3_column_int64(st.st, 0)] = topics_.size();
      topics_.push_back(std::move(t));
    }
    if (rc != SQLITE_DONE) return error("cannot read the topics table");
  }
  if (has_definitions) {
    Statement st;
    if (sqlite3_prepare_v2(db_,
                           "SELECT topic_type, encoding, encoded_message_definition FROM message_definitions",
                           -1, &st.st, nullptr) == SQLITE_OK) {
      while (sqlite3_step(st.st) == SQLITE_ROW) {
        const std::string type = columnText(st.st, 0);
        for (auto& t : topics_)
          if (t.type == type && t.message_definition.empty()) {
            t.definition_encoding = columnText(st.st, 1);
            t.message_definition = columnText(st.st, 2);
          }
      }
    }
  }
  {
    // Counted from the data: metadata.yaml counts are not trusted.
    Statement st;
    if (sqlite3_prepare_v2(db_, "SELECT topic_id, COUNT(*) FROM messages GROUP BY topic_id", -1, &st.st,
                           nullptr) != SQLITE_OK)
      return error("cannot read the messages table");
    int rc;
    while ((rc = sqlite3_step(st.st)) == SQLITE_ROW) {
      const int64_t id = sqlite3_column_int64(st.st, 0);
      auto it = topic_of_id_.find(id);
      if (it == topic_of_id_.end())
        return Status::badInput(path_ + ": messages refer to topic_id " + std::to_string(id) +
                                " which the topics table does not declare");
      topics_[it->second].message_count = sqlite3_column_int64(st.st, 1);
    }
    if (rc != SQLITE_DONE) return error("cannot count messages");
  }
  return rewind();
}

Status SqliteFileReader::rewind() {
  sqlite3_finalize(iter_);
  iter_ = nullptr;
  // rosbag2 reads in timestamp order; the id breaks ties in insertion order.
  if (sqlite3_prepare_v2(db_, "SELECT topic_id, timestamp, data FROM messages ORDER BY timestamp, id", -1,
                         &iter_, nullptr) != SQLITE_OK)
    return error("cannot read the messages table");
  return Status::ok();
}

Expected<bool> SqliteFileReader::next(BagMessage& msg) {
  if (!iter_) return false;
  const int rc = sqlite3_step(iter_);
  if (rc == SQLITE_DONE) return false;
  if (rc != SQLITE_ROW) return error("cannot read the next message");
  auto it = topic_of_id_.find(sqlite3_column_int64(iter_, 0));
  if (it == topic_of_id_.end()) return Status::badInput(path_ + ": message refers to an undeclared topic_id");
  msg.topic = topics_[it->second].name;
  msg.log_time_ns = sqlite3_column_int64(iter_, 1);
  const auto* blob = static_cast<const uint8_t*>(sqlite3_column_blob(iter_, 2));
  const int n = sqlite3_column_bytes(iter_, 2);
  if (static_cast<uint64_t>(n) > kMaxMessageBytes)
    return Status::badInput(path_ + ": message of " + std::to_string(n) + " bytes, more than the " +
                            std::to_string(kMaxMessageBytes) + " bytes accepted for one message");
  msg.data.assign(blob, blob + (blob ? n : 0));
  return true;
}

}  // namespace tread
