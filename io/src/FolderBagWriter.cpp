#include "FolderBagWriter.hpp"

#include <filesystem>

#include "BagMetadata.hpp"
#include "McapFileWriter.hpp"
#include "SqliteFileWriter.hpp"
#include "tread/core/Limits.hpp"
#include "tread/core/Utf8.hpp"
#include "tread/io/AtomicFile.hpp"
#include "tread/io/StagedFolder.hpp"

namespace tread {

namespace fs = std::filesystem;

Expected<std::unique_ptr<FolderBagWriter>> FolderBagWriter::create(const std::string& path,
                                                                   BagStorage storage,
                                                                   const std::string& mcap_compression) {
  // metadata.yaml names the storage file after the folder, and a bag's YAML is UTF-8: a folder name in
  // another encoding would write a bag that no reader (this one included) opens.
  if (!isValidUtf8(withoutTrailingSeparator(path).filename().string()))
    return Status::badInput(path +
                            ": a bag's folder name must be UTF-8 text (metadata.yaml names its files "
                            "after it)");
  auto folder = StagedFolder::create(path);
  if (!folder) return folder.status();
  std::unique_ptr<FolderBagWriter> w(new FolderBagWriter());
  w->folder_ = std::move(*folder);
  w->path_ = w->folder_->path();
  w->tmp_ = w->folder_->dir();
  w->storage_ = storage;
  const std::string name = fs::path(w->path_).filename().string();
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
  file_.reset();  // closes the file before the staging folder goes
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
  m.custom_data = custom_data_;
  // What the readers refuse must not be written: custom data that is no UTF-8 text, a metadata.yaml past
  // the YAML bound (a huge custom_data carried through bag convert).
  for (const auto& [key, value] : custom_data_)
    if (!isValidUtf8(key) || !isValidUtf8(value))
      return Status::badInput(path_ + ": custom_data '" + (isValidUtf8(key) ? key : std::string("?")) +
                              "' is not valid UTF-8 text, which metadata.yaml cannot carry");
  const std::string yaml = renderBagMetadata(m);
  if (yaml.size() > kMaxYamlBytes)
    return Status::badInput(path_ + ": metadata.yaml would be " + std::to_string(yaml.size()) +
                            " bytes, more than the " + std::to_string(kMaxYamlBytes) +
                            " a reader accepts (its custom_data is too large)");
  if (Status s = file_->finish(yaml); !s) return s;
  file_.reset();
  if (Status s = writeFileAtomic((fs::path(tmp_) / "metadata.yaml").string(), yaml); !s) return s;
  if (Status s = folder_->commit(); !s) return s;
  closed_ = true;
  return Status::ok();
}

}  // namespace tread
