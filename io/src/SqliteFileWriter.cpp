#include "SqliteFileWriter.hpp"

#include <fcntl.h>
#include <sqlite3.h>
#include <unistd.h>

namespace tread {

namespace {

// Bound as text/blob parameters; SQLITE_TRANSIENT makes sqlite copy them.
void bindText(sqlite3_stmt* st, int i, const std::string& s) {
  sqlite3_bind_text(st, i, s.data(), static_cast<int>(s.size()), SQLITE_TRANSIENT);
}

}  // namespace

Expected<std::unique_ptr<SqliteFileWriter>> SqliteFileWriter::create(const std::string& path) {
  std::unique_ptr<SqliteFileWriter> w(new SqliteFileWriter(path));
  if (sqlite3_open_v2(path.c_str(), &w->db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
      SQLITE_OK)
    return Status::ioError(path + ": cannot create sqlite3 database");
  // The bag is written in a private temporary folder renamed into place, so sqlite's own journal adds
  // nothing; the file is fsynced in finish().
  const char* schema =
      "PRAGMA journal_mode=OFF;"
      "PRAGMA synchronous=OFF;"
      "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY,ros_distro TEXT NOT NULL);"
      "CREATE TABLE metadata(id INTEGER PRIMARY KEY,metadata_version INTEGER NOT NULL,metadata TEXT NOT "
      "NULL);"
      "CREATE TABLE topics(id INTEGER PRIMARY KEY,name TEXT NOT NULL,type TEXT NOT NULL,"
      "serialization_format TEXT NOT NULL,offered_qos_profiles TEXT NOT NULL,type_description_hash TEXT NOT "
      "NULL);"
      "CREATE TABLE message_definitions(id INTEGER PRIMARY KEY,topic_type TEXT NOT NULL,encoding TEXT NOT "
      "NULL,"
      "encoded_message_definition TEXT NOT NULL,type_description_hash TEXT NOT NULL);"
      "CREATE TABLE messages(id INTEGER PRIMARY KEY,topic_id INTEGER NOT NULL,timestamp INTEGER NOT NULL,"
      " data BLOB NOT NULL);"
      "CREATE INDEX timestamp_idx ON messages (timestamp ASC);"
      "INSERT INTO schema VALUES(4,'');"
      "BEGIN;";
  if (Status s = w->exec(schema); !s) return s;
  if (sqlite3_prepare_v2(w->db_, "INSERT INTO messages(timestamp,topic_id,data) VALUES(?,?,?)", -1,
                         &w->insert_, nullptr) != SQLITE_OK)
    return w->error("cannot prepare message insert");
  return w;
}

SqliteFileWriter::~SqliteFileWriter() {
  sqlite3_finalize(insert_);
  sqlite3_close(db_);
}

Status SqliteFileWriter::error(const std::string& what) const {
  return Status::ioError(path_ + ": " + what + ": " + (db_ ? sqlite3_errmsg(db_) : "no database"));
}

Status SqliteFileWriter::exec(const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    return Status::ioError(path_ + ": sqlite3: " + msg);
  }
  return Status::ok();
}

Status SqliteFileWriter::addTopic(const BagTopic& t, uint16_t id) {
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v2(db_, "INSERT INTO topics VALUES(?,?,?,?,?,?)", -1, &st, nullptr) != SQLITE_OK)
    return error("cannot prepare topic insert");
  sqlite3_bind_int64(st, 1, id);
  bindText(st, 2, t.name);
  bindText(st, 3, t.type);
  bindText(st, 4, t.serialization_format);
  bindText(st, 5, t.offered_qos_profiles);
  bindText(st, 6, t.type_description_hash);
  const int rc = sqlite3_step(st);
  sqlite3_finalize(st);
  if (rc != SQLITE_DONE) return error("cannot insert topic " + t.name);
  if (t.message_definition.empty()) return Status::ok();
  if (sqlite3_prepare_v2(db_,
                         "INSERT INTO message_definitions(topic_type,encoding,encoded_message_definition,"
                         "type_description_hash) SELECT ?,?,?,? WHERE NOT EXISTS "
                         "(SELECT 1 FROM message_definitions WHERE topic_type=?)",
                         -1, &st, nullptr) != SQLITE_OK)
    return error("cannot prepare definition insert");
  bindText(st, 1, t.type);
  bindText(st, 2, t.definition_encoding);
  bindText(st, 3, t.message_definition);
  bindText(st, 4, t.type_description_hash);
  bindText(st, 5, t.type);
  const int rc2 = sqlite3_step(st);
  sqlite3_finalize(st);
  return rc2 == SQLITE_DONE ? Status::ok() : error("cannot insert the definition of " + t.type);
}

Status SqliteFileWriter::write(const BagMessage& msg, uint16_t topic_id) {
  sqlite3_reset(insert_);
  sqlite3_bind_int64(insert_, 1, msg.log_time_ns);
  sqlite3_bind_int64(insert_, 2, topic_id);
  sqlite3_bind_blob64(insert_, 3, msg.data.data(), msg.data.size(), SQLITE_STATIC);
  if (sqlite3_step(insert_) != SQLITE_DONE) return error("cannot insert message");
  return Status::ok();
}

Status SqliteFileWriter::finish(const std::string& metadata_yaml) {
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v2(db_, "INSERT INTO metadata(metadata_version,metadata) VALUES(?,?)", -1, &st,
                         nullptr) != SQLITE_OK)
    return error("cannot prepare metadata insert");
  sqlite3_bind_int(st, 1, 8);
  bindText(st, 2, metadata_yaml);
  const int rc = sqlite3_step(st);
  sqlite3_finalize(st);
  if (rc != SQLITE_DONE) return error("cannot insert metadata");
  if (Status s = exec("COMMIT;"); !s) return s;
  sqlite3_finalize(insert_);
  insert_ = nullptr;
  if (sqlite3_close(db_) != SQLITE_OK) return error("cannot close");
  db_ = nullptr;
  const int fd = ::open(path_.c_str(), O_RDONLY);
  if (fd < 0 || ::fsync(fd) != 0) {
    if (fd >= 0) ::close(fd);
    return Status::ioError(path_ + ": cannot fsync");
  }
  ::close(fd);
  return Status::ok();
}

}  // namespace tread
