// BagReader::open and BagWriter::create: storage detection, metadata.yaml, reindexing of bare folders.
#include "tread/io/Bag.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "BagMetadata.hpp"
#include "FolderBagWriter.hpp"
#include "McapFileReader.hpp"
#include "MergedBagReader.hpp"
#include "SqliteFileReader.hpp"
#include "tread/core/InputFile.hpp"

namespace tread {

namespace fs = std::filesystem;

namespace {

Expected<BagStorage> storageOfFile(const fs::path& p) {
  const std::string ext = p.extension().string();
  if (ext == ".db3") return BagStorage::Sqlite3;
  if (ext == ".mcap") return BagStorage::Mcap;
  // No telling extension: look at the magic bytes.
  std::ifstream in(p, std::ios::binary);
  char head[16] = {};
  in.read(head, sizeof(head));
  if (in.gcount() >= 16 && std::memcmp(head, "SQLite format 3", 16) == 0) return BagStorage::Sqlite3;
  if (in.gcount() >= 8 && std::memcmp(head, "\x89MCAP0\r\n", 8) == 0) return BagStorage::Mcap;
  return Status::badInput(p.string() + ": not a bag (neither a .db3 sqlite3 file nor an .mcap file)");
}

/// Orders split files by the number before the extension ("x_2" before "x_10"), then by name.
bool splitOrder(const fs::path& a, const fs::path& b) {
  auto number = [](const std::string& stem) {
    size_t i = stem.size();
    while (i > 0 && std::isdigit(static_cast<unsigned char>(stem[i - 1]))) --i;
    return std::make_pair(stem.substr(0, i), i < stem.size() ? std::stoll(stem.substr(i, 18)) : -1LL);
  };
  return number(a.stem().string()) < number(b.stem().string());
}

}  // namespace

Expected<std::unique_ptr<BagReader>> BagReader::open(const std::string& path) {
  std::error_code ec;
  const fs::path p(path);
  if (!fs::exists(fs::symlink_status(p, ec))) return Status::notFound(path + ": no such bag");
  std::vector<fs::path> files;
  BagStorage storage = BagStorage::Sqlite3;
  int version = 0;
  bool reindexed = false;
  std::vector<BagTopic> declared;
  if (fs::is_directory(p, ec)) {
    const fs::path meta_path = p / "metadata.yaml";
    // Present is anything but "no such entry": a metadata.yaml that is a folder or a link loop is refused by
    // readBagMetadata by name, not taken for a bag without metadata.
    if (fs::exists(fs::symlink_status(meta_path, ec))) {
      auto meta = readBagMetadata(meta_path.string());
      if (!meta) return meta.status();
      version = meta->version;
      declared = meta->topics;
      if (meta->storage_identifier == "sqlite3") {
        storage = BagStorage::Sqlite3;
      } else if (meta->storage_identifier == "mcap") {
        storage = BagStorage::Mcap;
      } else {
        return Status::unsupported(meta_path.string() + ": storage_identifier '" + meta->storage_identifier +
                                   "' is not supported (sqlite3, mcap)");
      }
      if (!meta->compression_format.empty())
        return Status::unsupported(meta_path.string() + ": rosbag2 file/message compression '" +
                                   meta->compression_format + "' is not supported");
      for (const auto& rel : meta->relative_file_paths) {
        fs::path f = p / rel;
        // rosbag2 of some releases records paths with the bag folder name in front.
        if (!fs::exists(f, ec) && fs::exists(p / fs::path(rel).filename(), ec))
          f = p / fs::path(rel).filename();
        if (!fs::exists(fs::symlink_status(f, ec)))
          return Status::badInput(meta_path.string() + ": lists " + rel + " which does not exist in " + path);
        files.push_back(f);
      }
      if (files.empty()) return Status::badInput(meta_path.string() + ": relative_file_paths lists no files");
    } else {
      // As `ros2 bag reindex`: the storage files found in the folder, in split order.
      std::vector<fs::path> db3, mcap;
      for (const auto& e : fs::directory_iterator(p, ec)) {
        const fs::path ext = e.path().extension();
        if (ext != ".db3" && ext != ".mcap") continue;
        // A storage file that is a folder, a FIFO or a link loop is refused below by name, not skipped.
        if (ext == ".db3") db3.push_back(e.path());
        if (ext == ".mcap") mcap.push_back(e.path());
      }
      if (db3.empty() && mcap.empty())
        return Status::badInput(path + ": no metadata.yaml and no .db3 or .mcap files to rebuild it from");
      if (!db3.empty() && !mcap.empty())
        return Status::badInput(path +
                                ": no metadata.yaml, and both .db3 and .mcap files: cannot tell the storage");
      storage = db3.empty() ? BagStorage::Mcap : BagStorage::Sqlite3;
      files = db3.empty() ? mcap : db3;
      std::sort(files.begin(), files.end(), splitOrder);
      reindexed = true;
    }
  } else {
    if (Status s = checkInputFile(path); !s) return s;
    auto s = storageOfFile(p);
    if (!s) return s.status();
    storage = *s;
    files.push_back(p);
  }
  std::vector<std::unique_ptr<BagFileReader>> readers;
  std::vector<std::string> names;
  for (const auto& f : files) {
    if (Status s = checkInputFile(f.string()); !s) return s;
    names.push_back(f.string());
    if (storage == BagStorage::Sqlite3) {
      auto r = SqliteFileReader::open(f.string());
      if (!r) return r.status();
      readers.push_back(std::move(*r));
    } else {
      auto r = McapFileReader::open(f.string());
      if (!r) return r.status();
      readers.push_back(std::move(*r));
    }
  }
  return std::unique_ptr<BagReader>(std::make_unique<MergedBagReader>(
      storage, std::move(names), std::move(readers), version, reindexed, declared));
}

Expected<std::unique_ptr<BagWriter>> BagWriter::create(const std::string& path, BagStorage storage,
                                                       const std::string& mcap_compression) {
  auto w = FolderBagWriter::create(path, storage, mcap_compression);
  if (!w) return w.status();
  return std::unique_ptr<BagWriter>(std::move(*w));
}

}  // namespace tread
