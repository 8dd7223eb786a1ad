#include "tread/io/AtomicFile.hpp"

#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>

#include "TestData.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

/// Caps the size of files this process may write (RLIMIT_FSIZE) with SIGXFSZ ignored, so a write past the
/// cap fails with EFBIG instead of killing the process; restores both on destruction.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &old_);
    old_handler_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit lim = old_;
    lim.rlim_cur = bytes;
    ok_ = setrlimit(RLIMIT_FSIZE, &lim) == 0;
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &old_);
    std::signal(SIGXFSZ, old_handler_);
  }
  bool ok() const { return ok_; }

 private:
  rlimit old_{};
  void (*old_handler_)(int) = nullptr;
  bool ok_ = false;
};

TEST(AtomicFile, WritesEveryByteValueAndTextExactly) {
  test::TempDir tmp;
  std::vector<uint8_t> bytes;
  for (int rep = 0; rep < 3; ++rep)
    for (int v = 0; v < 256; ++v) bytes.push_back(static_cast<uint8_t>(v));
  const auto bin = tmp / "all.bin";
  ASSERT_TRUE(writeFileAtomic(bin.string(), bytes).isOk());
  EXPECT_EQ(fs::file_size(bin), 768u);
  const std::string back = test::readBytes(bin);
  ASSERT_EQ(back.size(), bytes.size());
  EXPECT_EQ(std::memcmp(back.data(), bytes.data(), bytes.size()), 0);

  const std::string text("line 1\r\nline\0two\n", 17);  // CR, LF and NUL kept as they are
  ASSERT_TRUE(writeFileAtomic((tmp / "t.txt").string(), text).isOk());
  EXPECT_EQ(test::readBytes(tmp / "t.txt"), text);
  ASSERT_TRUE(writeFileAtomic((tmp / "empty").string(), std::string()).isOk());
  EXPECT_TRUE(fs::exists(tmp / "empty"));
  EXPECT_EQ(fs::file_size(tmp / "empty"), 0u);

  auto r = readFile(bin.string());
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_EQ(*r, back);
  EXPECT_EQ(test::strayEntries(tmp.path(), {"all.bin", "t.txt", "empty"}), std::vector<std::string>{});
}

TEST(AtomicFile, ReplacesAnExistingFileWhole) {
  test::TempDir tmp;
  const auto path = (tmp / "f.txt").string();
  ASSERT_TRUE(writeFileAtomic(path, std::string(10000, 'a')).isOk());
  ASSERT_TRUE(writeFileAtomic(path, std::string("short")).isOk());
  // No tail of the longer old content survives: the file is replaced, not overwritten in place.
  EXPECT_EQ(test::readBytes(path), "short");
  EXPECT_EQ(test::strayEntries(tmp.path(), {"f.txt"}), std::vector<std::string>{});
}

TEST(AtomicFile, ReadersSeeTheOldOrTheNewFileNeverAMix) {
  test::TempDir tmp;
  const auto path = tmp / "shared.bin";
  constexpr size_t kSize = 256 * 1024;
  const std::string a(kSize, 'a'), b(kSize / 2, 'b');
  ASSERT_TRUE(writeFileAtomic(path.string(), a).isOk());
  std::atomic<bool> done{false};
  std::atomic<int> reads{0}, torn{0};
  std::thread reader([&] {
    while (!done) {
      const std::string s = test::readBytes(path);
      ++reads;
      if (s != a && s != b) ++torn;
    }
  });
  for (int k = 0; k < 40; ++k) ASSERT_TRUE(writeFileAtomic(path.string(), k % 2 ? a : b).isOk());
  done = true;
  reader.join();
  EXPECT_GT(reads.load(), 0);
  EXPECT_EQ(torn.load(), 0) << "of " << reads.load() << " reads";
  EXPECT_EQ(test::readBytes(path), a);  // the last write, k = 39
}

TEST(AtomicFile, AMissingFolderIsBadInputNamingThePath) {
  test::TempDir tmp;
  const auto path = (tmp / "no-such-folder" / "f.txt").string();
  const Status s = writeFileAtomic(path, std::string("x"));
  // The user's mistake (issue 13): exit 2, not an internal error.
  EXPECT_EQ(s.code(), StatusCode::BadInput);
  EXPECT_NE(s.message().find(path), std::string::npos) << s.message();
  EXPECT_FALSE(fs::exists(tmp / "no-such-folder"));
  EXPECT_EQ(test::strayEntries(tmp.path(), {}), std::vector<std::string>{});
}

TEST(AtomicFile, AFailedWriteKeepsTheOldFileAndLeavesNoTemporary) {
  test::TempDir tmp;
  const auto path = (tmp / "f.bin").string();
  const std::string old(1000, 'o');
  ASSERT_TRUE(writeFileAtomic(path, old).isOk());
  Status s;
  {
    // The temporary may grow to 4 KiB only: the 64 KiB write fails part way with EFBIG.
    FileSizeLimit limit(4096);
    ASSERT_TRUE(limit.ok());
    s = writeFileAtomic(path, std::string(64 * 1024, 'n'));
  }
  EXPECT_EQ(s.code(), StatusCode::BadInput);  // EFBIG: the user's limit, exit 2
  EXPECT_NE(s.message().find("too large"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find(path), std::string::npos) << s.message();
  EXPECT_EQ(test::readBytes(path), old);
  EXPECT_EQ(test::strayEntries(tmp.path(), {"f.bin"}), std::vector<std::string>{});
}

TEST(AtomicFile, AFolderAtTheTargetIsRefusedAndLeavesNoTemporary) {
  test::TempDir tmp;
  // A non-empty folder at the target path: refused before anything is written.
  const auto target = tmp / "taken";
  fs::create_directories(target / "inside");
  const Status s = writeFileAtomic(target.string(), std::string("data"));
  EXPECT_EQ(s.code(), StatusCode::BadInput);
  EXPECT_NE(s.message().find(target.string()), std::string::npos) << s.message();
  EXPECT_TRUE(fs::is_directory(target / "inside"));
  EXPECT_EQ(test::strayEntries(tmp.path(), {"taken"}), std::vector<std::string>{});
}

TEST(AtomicFile, APathWithoutFolderIsWrittenInTheWorkingFolder) {
  test::TempDir tmp;
  const fs::path before = fs::current_path();
  fs::current_path(tmp.path());
  const Status s = writeFileAtomic("plain.txt", std::string("here"));
  fs::current_path(before);
  ASSERT_TRUE(s.isOk()) << s.message();
  EXPECT_EQ(test::readBytes(tmp / "plain.txt"), "here");
  EXPECT_EQ(test::strayEntries(tmp.path(), {"plain.txt"}), std::vector<std::string>{});
}

TEST(AtomicFile, ReadFileErrorsNameThePath) {
  test::TempDir tmp;
  const auto missing = (tmp / "missing.txt").string();
  auto r = readFile(missing);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::NotFound);
  EXPECT_NE(r.status().message().find(missing), std::string::npos);
  // A folder is not a file: an error, not an empty string.
  auto d = readFile(tmp.path().string());
  ASSERT_FALSE(d) << "read " << d->size() << " bytes from a folder";
  EXPECT_EQ(d.status().code(), StatusCode::BadInput);
  EXPECT_NE(d.status().message().find(tmp.path().string()), std::string::npos);
}

TEST(AtomicFileWriter, PiecesAppearOnlyOnCommitAndAnAbandonedWriterLeavesNothing) {
  test::TempDir tmp;
  const auto path = (tmp / "f.bin").string();
  ASSERT_TRUE(writeFileAtomic(path, std::string("old")).isOk());
  {
    auto w = AtomicFileWriter::create(path);
    ASSERT_TRUE(w) << w.status().message();
    ASSERT_TRUE(w->write("ne", 2));
    EXPECT_EQ(test::readBytes(path), "old");  // nothing visible before commit
    // Dropped without commit (a failed or killed run): the old file stays, no temporary is left.
  }
  EXPECT_EQ(test::readBytes(path), "old");
  EXPECT_EQ(test::strayEntries(tmp.path(), {"f.bin"}), std::vector<std::string>{});
  auto w = AtomicFileWriter::create(path);
  ASSERT_TRUE(w);
  AtomicFileWriter moved = std::move(*w);  // ownership of the temporary moves with the writer
  ASSERT_TRUE(moved.write("ne", 2) && moved.write("w", 1));
  ASSERT_TRUE(moved.commit().isOk());
  EXPECT_EQ(test::readBytes(path), "new");
  EXPECT_FALSE(moved.isOpen());
  EXPECT_EQ(moved.commit().code(), StatusCode::IoError);
  EXPECT_EQ(test::strayEntries(tmp.path(), {"f.bin"}), std::vector<std::string>{});
}

TEST(AtomicFileWriter, AShortWriteFailsTheCommitAndKeepsTheOldFile) {
  test::TempDir tmp;
  const auto path = (tmp / "f.bin").string();
  ASSERT_TRUE(writeFileAtomic(path, std::string(100, 'o')).isOk());
  Status s;
  {
    FileSizeLimit limit(4096);
    ASSERT_TRUE(limit.ok());
    auto w = AtomicFileWriter::create(path);
    ASSERT_TRUE(w);
    const std::string big(64 * 1024, 'n');
    (void)w->write(big.data(), big.size());  // fails part way; commit must notice
    s = w->commit();
  }
  EXPECT_EQ(s.code(), StatusCode::BadInput);
  EXPECT_EQ(test::readBytes(path), std::string(100, 'o'));
  EXPECT_EQ(test::strayEntries(tmp.path(), {"f.bin"}), std::vector<std::string>{});
}

TEST(AtomicFile, ANonRegularTargetIsNeverReplaced) {
  test::TempDir tmp;
  const auto fifo = tmp / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  const Status s = writeFileAtomic(fifo.string(), std::string("x"));
  EXPECT_EQ(s.code(), StatusCode::BadInput);
  EXPECT_NE(s.message().find("not a regular file"), std::string::npos) << s.message();
  EXPECT_EQ(fs::status(fifo).type(), fs::file_type::fifo);
  EXPECT_EQ(test::strayEntries(tmp.path(), {"fifo"}), std::vector<std::string>{});
}

TEST(AtomicFileWriter, AKilledWriterLeavesNoTemporaryAndStaleOnesAreRemoved) {
  test::TempDir tmp;
  const auto path = (tmp / "f.bin").string();
  ASSERT_TRUE(writeFileAtomic(path, std::string("old")).isOk());
  const pid_t child = ::fork();
  if (child == 0) {
    auto w = AtomicFileWriter::create(path);
    if (!w || !w->write("partial", 7)) ::_exit(1);
    ::kill(::getpid(), SIGKILL);  // dies with the writer open
    ::_exit(2);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(test::readBytes(path), "old");
  EXPECT_EQ(test::strayEntries(tmp.path(), {"f.bin"}), std::vector<std::string>{});
  // A named temporary of a process that is gone (a writer without O_TMPFILE, killed) is removed by the next
  // writer of the same path; one of a live process (this one) is not.
  const std::string stale = ".f.bin.tmp" + std::to_string(child) + "_1";
  const std::string live = ".f.bin.tmp" + std::to_string(::getpid()) + "_1";
  test::writeBytes(tmp / stale, "x");
  test::writeBytes(tmp / live, "x");
  ASSERT_TRUE(writeFileAtomic(path, std::string("new")).isOk());
  EXPECT_EQ(test::readBytes(path), "new");
  EXPECT_EQ(test::strayEntries(tmp.path(), {"f.bin"}), std::vector<std::string>{live});
}

}  // namespace
}  // namespace tread
