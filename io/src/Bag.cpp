// BagReader::open and BagWriter::create: storage detection, metadata.yaml, reindexing of bare folders.
#include "tread/io/Bag.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>

#include "BagMetadata.hpp"
#include "FolderBagWriter.hpp"
#include "McapFileReader.hpp"
#include "MergedBagReader.hpp"
#include "SqliteFileReader.hpp"
#include "ZstdBagCompression.hpp"
#include "tread/core/AsciiCase.hpp"
#include "tread/core/InputFile.hpp"

namespace tread {

namespace fs = std::filesystem;

namespace {

/// Whether `file` (links resolved) lies in `folder` or below it.
bool isInsideFolder(const fs::path& file, const fs::path& folder) {
  std::error_code ec;
  const fs::path f = fs::weakly_canonical(fs::absolute(file, ec), ec);
  const fs::path d = fs::weakly_canonical(fs::absolute(folder, ec), ec);
  auto fi = f.begin();
  for (auto di = d.begin(); di != d.end(); ++di, ++fi) {
    if (di->empty()) continue;  // the empty last element of a path ending in a separator
    if (fi == f.end() || *fi != *di) return false;
  }
  return fi != f.end();
}

/// rosbag2's FILE compression appends this to each storage file's name when it compresses it.
constexpr const char* kZstdFileSuffix = ".zstd";
// The newest rosbag2 metadata.yaml version whose fields tread knows (doc/bags.md).
constexpr int kNewestMetadataVersion = 9;

bool isZstdFile(const fs::path& p) {
  return p.extension() == kZstdFileSuffix;
}

/// The storage file's name without the compression suffix: "x_2.db3.zstd" -> "x_2.db3".
fs::path withoutZstdSuffix(const fs::path& p) {
  return isZstdFile(p) ? p.parent_path() / p.stem() : p;
}

Expected<BagStorage> storageOfFile(const fs::path& p) {
  if (isZstdFile(p)) {
    // Compressed whole: only the name can tell.
    const fs::path inner = withoutZstdSuffix(p);
    if (inner.extension() == ".db3") return BagStorage::Sqlite3;
    if (inner.extension() == ".mcap") return BagStorage::Mcap;
    return Status::badInput(p.string() +
                            ": a .zstd file that is not a compressed .db3 or .mcap storage file");
  }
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
  auto number = [](const fs::path& p) {
    const std::string stem = withoutZstdSuffix(p).stem().string();
    size_t i = stem.size();
    while (i > 0 && std::isdigit(static_cast<unsigned char>(stem[i - 1]))) --i;
    return std::make_pair(stem.substr(0, i), i < stem.size() ? std::stoll(stem.substr(i, 18)) : -1LL);
  };
  const auto ka = number(a), kb = number(b);
  return ka != kb ? ka < kb : a.filename() < b.filename();
}

/// A split found both plain and compressed (`x_3.db3` and `x_3.db3.zstd`): rosbag2 removes the plain file
/// only after compressing it, so the pair means the compression was interrupted and the plain file is the
/// whole one. Keeps it and drops the compressed twin.
void dropInterruptedCompressions(std::vector<fs::path>& files) {
  std::erase_if(files, [&](const fs::path& f) {
    return isZstdFile(f) && std::find(files.begin(), files.end(), withoutZstdSuffix(f)) != files.end();
  });
}

/// Which messages metadata.yaml's compression_format and compression_mode say are zstd frames (rosbag2
/// writes "zstd" and "FILE" or "MESSAGE"; an empty format is no compression). None for FILE: there the
/// files are compressed, and their `.zstd` names say which.
Expected<std::optional<CompressedMessages>> declaredMessageCompression(const BagMetadata& m,
                                                                       const std::string& meta_path) {
  if (m.compression_format.empty()) return std::optional<CompressedMessages>();
  if (asciiLowerCase(m.compression_format) != "zstd")
    return Status::unsupported(meta_path + ": rosbag2 compression format '" + m.compression_format +
                               "' is not supported (zstd is)");
  const std::string mode = asciiLowerCase(m.compression_mode);
  if (mode == "file") return std::optional<CompressedMessages>();
  if (mode == "message") return std::optional(CompressedMessages::All);
  return Status::badInput(meta_path + ": compression_mode '" + m.compression_mode +
                          "' with compression_format zstd (FILE or MESSAGE)");
}

Expected<std::unique_ptr<BagFileReader>> openPlainStorageFile(const std::string& path, BagStorage storage) {
  if (storage == BagStorage::Sqlite3) {
    auto r = SqliteFileReader::open(path);
    if (!r) return r.status();
    return std::unique_ptr<BagFileReader>(std::move(*r));
  }
  auto r = McapFileReader::open(path);
  if (!r) return r.status();
  return std::unique_ptr<BagFileReader>(std::move(*r));
}

/// One storage file with its compression: a `.zstd` name is a file compressed whole (decompressed into a
/// temporary first), and `messages` says which of its messages to decompress as they are read.
Expected<std::unique_ptr<BagFileReader>> openStorageFile(const fs::path& f, BagStorage storage,
                                                         std::optional<CompressedMessages> messages) {
  if (isZstdFile(f)) {
    auto temp = DecompressedStorageFile::decompress(f.string());
    if (!temp) return temp.status();
    auto inner = openPlainStorageFile((*temp)->path(), storage);
    if (!inner) return nameOriginalFile(inner.status(), (*temp)->path(), f.string());
    return std::unique_ptr<BagFileReader>(
        std::make_unique<DecompressedFileReader>(std::move(*inner), std::move(*temp), f.string()));
  }
  auto r = openPlainStorageFile(f.string(), storage);
  if (!r) return r.status();
  if (!messages) return r;
  return std::unique_ptr<BagFileReader>(
      std::make_unique<ZstdMessageReader>(std::move(*r), f.string(), *messages));
}

}  // namespace

fs::path bagPathOf(const std::string& path) {
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
  if (!fs::is_directory(p, ec) && fs::exists(fs::symlink_status(p.parent_path() / "metadata.yaml", ec)))
    return p.parent_path();
  return p;
}

Expected<std::unique_ptr<BagReader>> BagReader::open(const std::string& path) {
  std::error_code ec;
  const fs::path p(path);
  if (!fs::exists(fs::symlink_status(p, ec))) return Status::notFound(path + ": no such bag");
  std::vector<fs::path> files;
  BagStorage storage = BagStorage::Sqlite3;
  int version = 0;
  bool reindexed = false;
  // Without metadata.yaml (a folder rebuilt from its files, or one file given alone) nothing declares
  // MESSAGE compression: messages that start with the zstd magic are decompressed.
  std::optional<CompressedMessages> messages = CompressedMessages::WhenFramed;
  std::vector<BagTopic> declared;
  std::vector<std::string> notes;
  BagCustomData custom_data;
  if (fs::is_directory(p, ec)) {
    const fs::path meta_path = p / "metadata.yaml";
    // Present is anything but "no such entry": a metadata.yaml that is a folder or a link loop is refused by
    // readBagMetadata by name, not taken for a bag without metadata.
    if (fs::exists(fs::symlink_status(meta_path, ec))) {
      auto meta = readBagMetadata(meta_path.string());
      if (!meta) return meta.status();
      version = meta->version;
      declared = meta->topics;
      custom_data = meta->custom_data;
      if (meta->storage_identifier == "sqlite3") {
        storage = BagStorage::Sqlite3;
      } else if (meta->storage_identifier == "mcap") {
        storage = BagStorage::Mcap;
      } else {
        return Status::unsupported(meta_path.string() + ": storage_identifier '" + meta->storage_identifier +
                                   "' is not supported (sqlite3, mcap)");
      }
      auto declared_messages = declaredMessageCompression(*meta, meta_path.string());
      if (!declared_messages) return declared_messages.status();
      messages = *declared_messages;
      for (const auto& rel : meta->relative_file_paths) {
        // rosbag2 writes its storage files into the bag folder; releases before metadata version 4 put the
        // path given to `-o` in front (relative, absolute, or through ".."), so the file of that name in the
        // folder is the one meant when the path itself is not in it. A file only outside the folder would
        // be another bag's, which no output check protects: refused.
        const fs::path rel_path(rel);
        const fs::path named = rel_path.is_absolute() ? rel_path : p / rel_path;
        const fs::path in_folder = p / rel_path.filename();
        fs::path f;
        if (fs::exists(fs::symlink_status(named, ec)) && isInsideFolder(named, p))
          f = named;
        else if (fs::exists(fs::symlink_status(in_folder, ec)))
          f = in_folder;
        else if (fs::exists(fs::symlink_status(named, ec)))
          return Status::badInput(meta_path.string() + ": lists " + rel +
                                  ", which lies outside the bag folder " + path +
                                  " (a bag's storage files are in its folder)");
        else
          return Status::badInput(meta_path.string() + ": lists " + rel + " which does not exist in " + path);
        // The same file twice would replay every message twice (each scan stamp repeated).
        if (std::any_of(files.begin(), files.end(),
                        [&](const fs::path& g) { return fs::equivalent(f, g, ec); }))
          return Status::badInput(meta_path.string() + ": lists " + rel + " twice");
        files.push_back(f);
      }
      if (files.empty()) return Status::badInput(meta_path.string() + ": relative_file_paths lists no files");
      if (version > kNewestMetadataVersion)
        notes.push_back(meta_path.string() + ": metadata version " + std::to_string(version) +
                        " is newer than the newest tread knows (" + std::to_string(kNewestMetadataVersion) +
                        "): read by the fields it knows");
      // A storage file that metadata.yaml does not list is not part of the bag for rosbag2 either; it is
      // said, since it may hold a split the metadata missed (`ros2 bag reindex` adds it).
      for (const auto& e : fs::directory_iterator(p, ec)) {
        const fs::path ext = withoutZstdSuffix(e.path()).extension();
        if (ext != ".db3" && ext != ".mcap") continue;
        if (std::none_of(files.begin(), files.end(),
                         [&](const fs::path& f) { return f.filename() == e.path().filename(); }))
          notes.push_back(e.path().string() +
                          ": not in metadata.yaml's files, so not read (`ros2 bag reindex` " +
                          "rewrites the metadata from the files in the folder)");
      }
    } else {
      // As `ros2 bag reindex`: the storage files found in the folder, in split order.
      std::vector<fs::path> db3, mcap;
      for (const auto& e : fs::directory_iterator(p, ec)) {
        // A storage file compressed whole (FILE mode) counts as the storage it holds.
        const fs::path ext = withoutZstdSuffix(e.path()).extension();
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
      dropInterruptedCompressions(files);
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
    auto r = openStorageFile(f, storage, messages);
    if (!r) return r.status();
    readers.push_back(std::move(*r));
  }
  return std::unique_ptr<BagReader>(
      std::make_unique<MergedBagReader>(storage, std::move(names), std::move(readers), version, reindexed,
                                        declared, std::move(notes), std::move(custom_data)));
}

Expected<std::unique_ptr<BagWriter>> BagWriter::create(const std::string& path, BagStorage storage,
                                                       const std::string& mcap_compression) {
  auto w = FolderBagWriter::create(path, storage, mcap_compression);
  if (!w) return w.status();
  return std::unique_ptr<BagWriter>(std::move(*w));
}

}  // namespace tread
