// Bags recorded with rosbag2's zstd compression (io/src/ZstdBagCompression.hpp): FILE mode (each storage
// file compressed whole, `x_0.db3.zstd`) and MESSAGE mode (each message a zstd frame), with and without
// metadata.yaml, in both storages; and the refusals.
#include "ZstdBagCompression.hpp"

#include <gtest/gtest.h>
#include <zstd.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "BagMetadata.hpp"
#include "ChunkCodec.hpp"
#include "TestData.hpp"
#include "tread/io/Bag.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

/// Points the system's temporary folder (where FILE-mode files are decompressed) at a folder of the test.
class TemporaryFolderScope {
 public:
  explicit TemporaryFolderScope(const fs::path& dir) {
    if (const char* old = std::getenv("TMPDIR")) old_ = old;
    fs::create_directories(dir);
    ::setenv("TMPDIR", dir.c_str(), 1);
  }
  ~TemporaryFolderScope() {
    if (old_.empty()) {
      ::unsetenv("TMPDIR");
    } else {
      ::setenv("TMPDIR", old_.c_str(), 1);
    }
  }

 private:
  std::string old_;
};

std::vector<BagMessage> sampleMessages() {
  std::vector<BagMessage> out;
  for (int i = 0; i < 40; ++i) {
    // A CDR encapsulation, then a body that compresses.
    BagMessage m{
        .topic = std::string(i % 2 ? "/a" : "/b"), .log_time_ns = 1000 + i, .data = {0x00, 0x01, 0x00, 0x00}};
    for (int k = 0; k < 200 + i; ++k) m.data.push_back(static_cast<uint8_t>(k % 7));
    out.push_back(m);
  }
  return out;
}

/// Writes a bag with tread's writer; `compress_messages` stores each payload as a zstd frame.
void writeBag(const fs::path& dir, BagStorage storage, bool compress_messages) {
  auto w = BagWriter::create(dir.string(), storage, "none");
  ASSERT_TRUE(w) << w.status().message();
  for (const char* name : {"/a", "/b"}) {
    BagTopic t;
    t.name = name;
    t.type = "std_msgs/msg/Int32";
    ASSERT_TRUE((*w)->addTopic(t));
  }
  for (BagMessage m : sampleMessages()) {
    if (compress_messages) m.data = *compressChunk(m.data, "zstd");
    ASSERT_TRUE((*w)->write(m));
  }
  ASSERT_TRUE((*w)->close());
}

std::string storageFileOf(const fs::path& dir, BagStorage storage) {
  return (dir / (dir.filename().string() + (storage == BagStorage::Sqlite3 ? "_0.db3" : "_0.mcap"))).string();
}

/// Compresses the bag's storage file whole as rosbag2's FILE mode does, and declares it in metadata.yaml.
void compressFile(const fs::path& dir, BagStorage storage, bool keep_metadata) {
  const std::string file = storageFileOf(dir, storage);
  const std::string raw = test::readBytes(file);
  auto packed = compressChunk(std::span(reinterpret_cast<const uint8_t*>(raw.data()), raw.size()), "zstd");
  ASSERT_TRUE(packed);
  test::writeBytes(file + ".zstd", std::string(packed->begin(), packed->end()));
  fs::remove(file);
  auto meta = readBagMetadata((dir / "metadata.yaml").string());
  ASSERT_TRUE(meta) << meta.status().message();
  for (auto& p : meta->relative_file_paths) p += ".zstd";
  for (auto& f : meta->files) f.path += ".zstd";
  meta->compression_format = "zstd";
  meta->compression_mode = "FILE";
  test::writeBytes(dir / "metadata.yaml", renderBagMetadata(*meta));
  if (!keep_metadata) fs::remove(dir / "metadata.yaml");
}

void declareMessageCompression(const fs::path& dir) {
  auto meta = readBagMetadata((dir / "metadata.yaml").string());
  ASSERT_TRUE(meta) << meta.status().message();
  meta->compression_format = "zstd";
  meta->compression_mode = "MESSAGE";
  test::writeBytes(dir / "metadata.yaml", renderBagMetadata(*meta));
}

Expected<std::vector<BagMessage>> readAllMessages(const fs::path& dir) {
  auto bag = BagReader::open(dir.string());
  if (!bag) return bag.status();
  std::vector<BagMessage> out;
  BagMessage m;
  while (true) {
    auto got = (*bag)->next(m);
    if (!got) return got.status();
    if (!*got) break;
    out.push_back(m);
  }
  return out;
}

void expectSampleMessages(const Expected<std::vector<BagMessage>>& got) {
  ASSERT_TRUE(got) << got.status().message();
  const auto want = sampleMessages();
  ASSERT_EQ(got->size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ((*got)[i].topic, want[i].topic);
    EXPECT_EQ((*got)[i].log_time_ns, want[i].log_time_ns);
    EXPECT_EQ((*got)[i].data, want[i].data) << i;
  }
}

TEST(ZstdBagCompression, AFileCompressedBagReadsAsTheOriginalAndLeavesNoTemporary) {
  for (BagStorage storage : {BagStorage::Sqlite3, BagStorage::Mcap}) {
    for (bool keep_metadata : {true, false}) {
      test::TempDir tmp;
      TemporaryFolderScope scope(tmp / "scratch");
      const fs::path bag = tmp / "rec";
      writeBag(bag, storage, false);
      compressFile(bag, storage, keep_metadata);
      {
        auto reader = BagReader::open(bag.string());
        ASSERT_TRUE(reader) << reader.status().message();
        EXPECT_EQ((*reader)->storage(), storage);
        ASSERT_EQ((*reader)->files().size(), 1u);
        EXPECT_EQ((*reader)->files()[0], storageFileOf(bag, storage) + ".zstd");
        // The decompressed temporary exists only while the reader does.
        EXPECT_EQ(std::distance(fs::directory_iterator(tmp / "scratch"), fs::directory_iterator()), 1);
      }
      EXPECT_TRUE(fs::is_empty(tmp / "scratch"));
      expectSampleMessages(readAllMessages(bag));
      // The single compressed file given alone reads too.
      expectSampleMessages(readAllMessages(storageFileOf(bag, storage) + ".zstd"));
      EXPECT_TRUE(fs::is_empty(tmp / "scratch"));
    }
  }
}

TEST(ZstdBagCompression, AMessageCompressedBagDecompressesEachMessage) {
  for (BagStorage storage : {BagStorage::Sqlite3, BagStorage::Mcap}) {
    test::TempDir tmp;
    const fs::path bag = tmp / "rec";
    writeBag(bag, storage, true);
    declareMessageCompression(bag);
    expectSampleMessages(readAllMessages(bag));
    // Without metadata.yaml the frames are recognised by their magic number.
    fs::remove(bag / "metadata.yaml");
    expectSampleMessages(readAllMessages(bag));
  }
}

/// Reads the whole bag and returns what its reader counted of the compression.
Expected<BagCompressionCounts> countsAfterReading(const fs::path& bag_path) {
  auto bag = BagReader::open(bag_path.string());
  if (!bag) return bag.status();
  BagMessage m;
  while (true) {
    auto got = (*bag)->next(m);
    if (!got) return got.status();
    if (!*got) break;
  }
  return (*bag)->compression();
}

TEST(ZstdBagCompression, TheReaderCountsTheFilesAndMessagesThatWereCompressed) {
  for (BagStorage storage : {BagStorage::Sqlite3, BagStorage::Mcap}) {
    test::TempDir tmp;
    TemporaryFolderScope scope(tmp / "scratch");
    writeBag(tmp / "plain", storage, false);
    auto plain = countsAfterReading(tmp / "plain");
    ASSERT_TRUE(plain) << plain.status().message();
    EXPECT_EQ(plain->compressed_files, 0);
    EXPECT_EQ(plain->compressed_messages, 0);

    writeBag(tmp / "messages", storage, true);
    declareMessageCompression(tmp / "messages");
    auto messages = countsAfterReading(tmp / "messages");
    ASSERT_TRUE(messages) << messages.status().message();
    EXPECT_EQ(messages->compressed_files, 0);
    EXPECT_EQ(messages->compressed_messages, static_cast<int64_t>(sampleMessages().size()));
    // Without metadata.yaml the frames found are counted the same way.
    fs::remove(tmp / "messages" / "metadata.yaml");
    auto framed = countsAfterReading(tmp / "messages");
    ASSERT_TRUE(framed) << framed.status().message();
    EXPECT_EQ(framed->compressed_messages, static_cast<int64_t>(sampleMessages().size()));

    writeBag(tmp / "file", storage, false);
    compressFile(tmp / "file", storage, true);
    auto file = countsAfterReading(tmp / "file");
    ASSERT_TRUE(file) << file.status().message();
    EXPECT_EQ(file->compressed_files, 1);
    EXPECT_EQ(file->compressed_messages, 0);
  }
}

TEST(ZstdBagCompression, APassAfterARewindCountsTheMessagesOnce) {
  test::TempDir tmp;
  writeBag(tmp / "rec", BagStorage::Mcap, true);
  declareMessageCompression(tmp / "rec");
  auto bag = BagReader::open((tmp / "rec").string());
  ASSERT_TRUE(bag) << bag.status().message();
  BagMessage m;
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(*(*bag)->next(m));
  ASSERT_TRUE((*bag)->rewind());
  EXPECT_EQ((*bag)->compression().compressed_messages, 0);
  int64_t read = 0;
  while (*(*bag)->next(m)) ++read;
  EXPECT_EQ(read, static_cast<int64_t>(sampleMessages().size()));
  EXPECT_EQ((*bag)->compression().compressed_messages, read);
}

TEST(ZstdBagCompression, AMessageThatIsNoFrameOrACorruptFrameIsBadInputNamingFileAndTopic) {
  test::TempDir tmp;
  const fs::path bag = tmp / "rec";
  writeBag(bag, BagStorage::Sqlite3, false);  // plain payloads, declared compressed
  declareMessageCompression(bag);
  auto got = readAllMessages(bag);
  ASSERT_FALSE(got);
  EXPECT_EQ(got.status().code(), StatusCode::BadInput);
  EXPECT_NE(got.status().message().find(storageFileOf(bag, BagStorage::Sqlite3)), std::string::npos);
  EXPECT_NE(got.status().message().find("on /b is not a zstd frame"), std::string::npos)
      << got.status().message();

  // A frame cut short.
  const fs::path cut = tmp / "cut";
  {
    auto w = BagWriter::create(cut.string(), BagStorage::Mcap, "none");
    ASSERT_TRUE(w);
    BagTopic t;
    t.name = "/a";
    t.type = "std_msgs/msg/Int32";
    ASSERT_TRUE((*w)->addTopic(t));
    BagMessage m = sampleMessages()[1];
    m.data = *compressChunk(m.data, "zstd");
    m.data.resize(m.data.size() - 3);
    ASSERT_TRUE((*w)->write(m));
    ASSERT_TRUE((*w)->close());
  }
  declareMessageCompression(cut);
  got = readAllMessages(cut);
  ASSERT_FALSE(got);
  EXPECT_EQ(got.status().code(), StatusCode::BadInput);
  EXPECT_NE(got.status().message().find("a compressed message on /a"), std::string::npos)
      << got.status().message();
}

TEST(ZstdBagCompression, ATruncatedOrForeignCompressedFileIsBadInputAndLeavesNothing) {
  test::TempDir tmp;
  TemporaryFolderScope scope(tmp / "scratch");
  const fs::path bag = tmp / "rec";
  writeBag(bag, BagStorage::Sqlite3, false);
  compressFile(bag, BagStorage::Sqlite3, true);
  const std::string file = storageFileOf(bag, BagStorage::Sqlite3) + ".zstd";
  const std::string full = test::readBytes(file);
  for (const std::string& bytes :
       {full.substr(0, full.size() / 2), std::string("not zstd at all"), std::string()}) {
    test::writeBytes(file, bytes);
    auto reader = BagReader::open(bag.string());
    ASSERT_FALSE(reader);
    EXPECT_EQ(reader.status().code(), StatusCode::BadInput);
    EXPECT_NE(reader.status().message().find(file), std::string::npos) << reader.status().message();
    EXPECT_TRUE(fs::is_empty(tmp / "scratch"));
  }
  // zstd data that is no sqlite3 file: sqlite's refusal names the compressed file, not the temporary.
  const std::string junk(5000, 'x');
  auto packed = compressChunk(std::span(reinterpret_cast<const uint8_t*>(junk.data()), junk.size()), "zstd");
  test::writeBytes(file, std::string(packed->begin(), packed->end()));
  auto reader = BagReader::open(bag.string());
  ASSERT_FALSE(reader);
  EXPECT_EQ(reader.status().code(), StatusCode::BadInput);
  EXPECT_NE(reader.status().message().find(file + " (decompressed)"), std::string::npos)
      << reader.status().message();
  EXPECT_EQ(reader.status().message().find((tmp / "scratch").string()), std::string::npos);
  EXPECT_TRUE(fs::is_empty(tmp / "scratch"));
}

TEST(ZstdBagCompression, AnotherFormatIsUnsupportedAndAnotherModeBadInput) {
  test::TempDir tmp;
  const fs::path bag = tmp / "rec";
  writeBag(bag, BagStorage::Sqlite3, false);
  auto meta = readBagMetadata((bag / "metadata.yaml").string());
  ASSERT_TRUE(meta);
  meta->compression_format = "lz4";
  meta->compression_mode = "FILE";
  test::writeBytes(bag / "metadata.yaml", renderBagMetadata(*meta));
  auto reader = BagReader::open(bag.string());
  ASSERT_FALSE(reader);
  EXPECT_EQ(reader.status().code(), StatusCode::Unsupported);
  EXPECT_NE(reader.status().message().find("'lz4' is not supported"), std::string::npos);
  meta->compression_format = "zstd";
  meta->compression_mode = "CHUNK";
  test::writeBytes(bag / "metadata.yaml", renderBagMetadata(*meta));
  reader = BagReader::open(bag.string());
  ASSERT_FALSE(reader);
  EXPECT_EQ(reader.status().code(), StatusCode::BadInput);
  EXPECT_NE(reader.status().message().find("compression_mode 'CHUNK'"), std::string::npos);
}

// A file whose decompressed size is a whole number of zstd's 128 KiB output blocks: the last block fills the
// output exactly as the frame ends (a reader that then asks for more takes the next frame's header hint for a
// frame cut short). A sqlite file is a multiple of 4 KiB, so about one in 32 is such a file.
TEST(ZstdBagCompression, AFileOfWholeOutputBlocksDecompressesWhole) {
  test::TempDir tmp;
  TemporaryFolderScope scope(tmp / "scratch");
  for (size_t size : {ZSTD_DStreamOutSize(), 2 * ZSTD_DStreamOutSize(), 2 * ZSTD_DStreamOutSize() + 1}) {
    std::string raw(size, '\0');
    for (size_t i = 0; i < size; ++i) raw[i] = static_cast<char>((i * 7919) % 253);
    auto packed = compressChunk(std::span(reinterpret_cast<const uint8_t*>(raw.data()), raw.size()), "zstd");
    ASSERT_TRUE(packed);
    const fs::path file = tmp / "x.db3.zstd";
    test::writeBytes(file, std::string(packed->begin(), packed->end()));
    auto out = DecompressedStorageFile::decompress(file.string());
    ASSERT_TRUE(out) << size << ": " << out.status().message();
    EXPECT_EQ(test::readBytes((*out)->path()), raw) << size;
  }
}

TEST(ZstdBagCompression, ATemporaryFolderThatIsNoFolderIsRefusedNotReplaced) {
  test::TempDir tmp;
  test::writeBytes(tmp / "x.db3.zstd", "whatever");
  TemporaryFolderScope scope(tmp / "scratch");
  ::setenv("TMPDIR", (tmp / "missing").c_str(), 1);
  auto out = DecompressedStorageFile::decompress((tmp / "x.db3.zstd").string());
  ASSERT_FALSE(out);
  EXPECT_EQ(out.status().code(), StatusCode::IoError);
  EXPECT_NE(out.status().message().find("TMPDIR"), std::string::npos) << out.status().message();
}

TEST(ZstdBagCompression, AMessageCompressedFileGivenAloneIsDecompressed) {
  for (BagStorage storage : {BagStorage::Sqlite3, BagStorage::Mcap}) {
    test::TempDir tmp;
    const fs::path bag = tmp / "rec";
    writeBag(bag, storage, true);
    expectSampleMessages(readAllMessages(storageFileOf(bag, storage)));
  }
}

// rosbag2 removes a split's plain file only after compressing it: both present means the compression was cut
// short, and the plain file is the whole one.
TEST(ZstdBagCompression, APlainSplitBesideItsCompressedTwinIsReadOnce) {
  test::TempDir tmp;
  const fs::path bag = tmp / "rec";
  writeBag(bag, BagStorage::Sqlite3, false);
  const std::string file = storageFileOf(bag, BagStorage::Sqlite3);
  test::writeBytes(file + ".zstd", "cut short");
  fs::remove(bag / "metadata.yaml");
  auto reader = BagReader::open(bag.string());
  ASSERT_TRUE(reader) << reader.status().message();
  EXPECT_EQ((*reader)->files(), std::vector<std::string>{file});
  expectSampleMessages(readAllMessages(bag));
}

TEST(ZstdBagCompression, FramesOfKnownAndUnknownSizeDecompressWithinTheBound) {
  std::vector<uint8_t> raw(100000);
  for (size_t i = 0; i < raw.size(); ++i) raw[i] = static_cast<uint8_t>(i * 31 % 251);
  // Two frames back to back: one that declares its size (ZSTD_compress, as rosbag2 compresses a message) and
  // one that does not (a streaming compressor that was not told the size).
  auto a = compressChunk(std::span(raw).first(60000), "zstd");
  ASSERT_TRUE(a);
  std::vector<uint8_t> b(ZSTD_compressBound(40000));
  std::unique_ptr<ZSTD_CCtx, size_t (*)(ZSTD_CCtx*)> cctx(ZSTD_createCCtx(), ZSTD_freeCCtx);
  ZSTD_inBuffer in{raw.data() + 60000, 40000, 0};
  ZSTD_outBuffer out_buffer{b.data(), b.size(), 0};
  // Input first, the end apart: a one-call end would let zstd write the size it saw.
  ASSERT_FALSE(ZSTD_isError(ZSTD_compressStream2(cctx.get(), &out_buffer, &in, ZSTD_e_continue)));
  ZSTD_inBuffer none{nullptr, 0, 0};
  ASSERT_EQ(ZSTD_compressStream2(cctx.get(), &out_buffer, &none, ZSTD_e_end), 0u);
  b.resize(out_buffer.pos);
  ASSERT_EQ(ZSTD_getFrameContentSize(b.data(), b.size()), ZSTD_CONTENTSIZE_UNKNOWN);
  std::vector<uint8_t> both = *a;
  both.insert(both.end(), b.begin(), b.end());
  EXPECT_TRUE(startsWithZstdFrame(both));
  auto out = decompressZstdFrames(both, raw.size());
  ASSERT_TRUE(out) << out.status().message();
  EXPECT_EQ(*out, raw);
  auto over = decompressZstdFrames(both, raw.size() - 1);
  ASSERT_FALSE(over);
  EXPECT_EQ(over.status().code(), StatusCode::BadInput);
  const std::vector<uint8_t> cdr = {0x00, 0x01, 0x00, 0x00, 0x28};
  EXPECT_FALSE(startsWithZstdFrame(cdr));
}

}  // namespace
}  // namespace tread
