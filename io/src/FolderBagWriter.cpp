#include "FolderBagWriter.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>

#include <filesystem>

#include "BagMetadata.hpp"
#include "McapFileWriter.hpp"
#include "SqliteFileWriter.hpp"
#include "tread/io/AtomicFile.hpp"

namespace tread {

namespace fs = std::filesystem;

namespace {

/// Removes ".<name>.partial-<pid>" folders of writers that were killed (their process is gone): a killed
/// `bag convert` or `simulate` must not leave its partial bag beside the output for good.
void removeStalePartials(const fs::path& parent, const std::string& name) {
  const std::string prefix = "." + name + ".partial-";
  std::error_code ec;
  for (auto it = fs::directory_iterator(parent, ec); !ec && it != fs::directory_iterator();
       it.increment(ec)) {
    const std::string entry = it->path().filename().string();
    if (entry.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string pid_text = entry.substr(prefix.size());
    if (pid_text.empty() || pid_text.find_first_not_of("0123456789") != std::string::npos) continue;
    const long pid = std::strtol(pid_text.c_str(), nullptr, 10);
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      std::error_code rm;
      fs::remove_all(it->path(), rm);
    }
  }
}

}  // namespace

Expected<std::unique_ptr<FolderBagWriter>> FolderBagWriter::create(const std::string& path,
                                                                   BagStorage storage,
                                                                   const std::string& mcap_compression) {
  std::error_code ec;
  fs::path target = fs::absolute(path, ec);
  while (!target.has_filename() && target.has_parent_path() && target != target.parent_path())
    target = target.parent_path();  // "out/bag/" -> "out/bag"
  if (fs::exists(fs::symlink_status(target, ec)))
    return Status::badInput(path + ": already exists; refusing to overwrite a bag");
  const fs::path parent = target.parent_path();
  if (!fs::is_directory(parent, ec)) return Status::notFound(path + ": parent folder does not exist");
  std::unique_ptr<FolderBagWriter> w(new FolderBagWriter());
  w->path_ = target.string();
  w->storage_ = storage;
  const std::string name = target.filename().string();
  w->tmp_ = (parent / ("." + name + ".partial-" + std::to_string(::getpid()))).string();
  removeStalePartials(parent, name);
  fs::remove_all(w->tmp_, ec);
  if (!fs::create_directory(w->tmp_, ec)) {
    const std::string why = w->tmp_ + ": cannot create temporary folder: " + ec.message();
    // A read-only or full file system is the user's to fix, not an internal error.
    const int err = ec.value();
    return err == EACCES || err == EPERM || err == EROFS || err == ENOSPC || err == EDQUOT
               ? Status::badInput(why)
               : Status::ioError(why);
  }
  w->file_name_ = name + "_0" + (storage == BagStorage::Mcap ? ".mcap" : ".db3");
  const std::string file = (fs::path(w->tmp_) / w->file_name_).string();
  if (storage == BagStorage::Mcap) {
    auto f = McapFileWriter::create(file, mcap_compression);
    if (!f) return f.status();
    w->file_ = std::move(*f);
  } else {
    auto f = SqliteFileWriter::create(file);
    if (!f) return f.status();
    w->file_ = std::move(*f);
  }
  return w;
}

FolderBagWriter::~FolderBagWriter() {
  if (!closed_) {
    file_.reset();
    std::error_code ec;
    fs::remove_all(tmp_, ec);
  }
}

Status FolderBagWriter::addTopic(const BagTopic& topic) {
  if (closed_) return Status::internal(path_ + ": bag already closed");
  if (id_of_topic_.count(topic.name))
    return Status::badInput(path_ + ": topic " + topic.name + " declared twice");
  if (topics_.size() >= 65535) return Status::unsupported(path_ + ": more than 65535 topics");
  const auto id = static_cast<uint16_t>(topics_.size() + 1);
  if (Status s = file_->addTopic(topic, id); !s) return s;
  id_of_topic_[topic.name] = id;
  topics_.push_back(topic);
  topics_.back().message_count = 0;
  return Status::ok();
}

Status FolderBagWriter::write(const BagMessage& msg) {
  if (closed_) return Status::internal(path_ + ": bag already closed");
  auto it = id_of_topic_.find(msg.topic);
  if (it == id_of_topic_.end()) return Status::badInput(path_ + ": write to undeclared topic " + msg.topic);
  if (Status s = file_->write(msg, it->second); !s) return s;
  if (count_ == 0 || msg.log_time_ns < start_ns_) start_ns_ = msg.log_time_ns;
  if (count_ == 0 || msg.log_time_ns > end_ns_) end_ns_ = msg.log_time_ns;
  ++count_;
  topics_[it->second - 1].message_count++;
  return Status::ok();
}

Status FolderBagWriter::close() {
  if (closed_) return Status::ok();
  BagMetadata m;
  m.version = 8;
  m.storage_identifier = storage_ == BagStorage::Mcap ? "mcap" : "sqlite3";
  m.relative_file_paths = {file_name_};
  m.start_ns = start_ns_;
  m.duration_ns = end_ns_ - start_ns_;
  m.message_count = count_;
  m.topics = topics_;
  m.files = {BagFileInfo{file_name_, start_ns_, end_ns_ - start_ns_, count_}};
  const std::string yaml = renderBagMetadata(m);
  if (Status s = file_->finish(yaml); !s) return s;
  file_.reset();
  if (Status s = writeFileAtomic((fs::path(tmp_) / "metadata.yaml").string(), yaml); !s) return s;
  std::error_code ec;
  if (fs::exists(fs::symlink_status(path_, ec)))
    return Status::badInput(path_ + ": appeared while the bag was being written; refusing to overwrite");
  fs::rename(tmp_, path_, ec);
  if (ec) return Status::ioError(path_ + ": cannot move the finished bag into place: " + ec.message());
  closed_ = true;
  return Status::ok();
}

}  // namespace tread
