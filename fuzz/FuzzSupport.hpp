#pragma once
/// @file FuzzSupport.hpp
/// What every libFuzzer harness of fuzz/ shares (doc/fuzzing.md): a per-process scratch folder for readers
/// that take a path, the check of a refusal (what the command line turns into exit 2), and an abort with a
/// message for a broken promise. Nothing here catches an exception: one that escapes a parser aborts the
/// harness, and libFuzzer reports it with the input.

#include <fcntl.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <span>
#include <string>
#include <system_error>

#include "tread/core/Status.hpp"
#include "tread/core/Utf8.hpp"
#include "tread/io/Bag.hpp"
#include "tread/io/MessageConversion.hpp"
#include "tread/io/RosMessages.hpp"

namespace tread::fuzz {

/// Prints the broken promise and aborts, so that libFuzzer keeps the input as a crasher.
[[noreturn]] inline void fail(const std::string& what) {
  std::fprintf(stderr, "\nFUZZ PROMISE BROKEN: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

/// The scratch folder of this process, removed at exit (not after a crash: scripts/test gives the harnesses
/// one folder, $TREAD_FUZZ_TMPDIR, and removes it): under $TREAD_FUZZ_TMPDIR, else /dev/shm when writable
/// (tmpfs: the atomic writers' fsync costs nothing there), else $TMPDIR or /tmp.
inline const std::filesystem::path& scratchDir() {
  static const std::filesystem::path dir = [] {
    const char* own = std::getenv("TREAD_FUZZ_TMPDIR");
    const char* tmp = std::getenv("TMPDIR");
    const std::string base = own && *own                              ? own
                             : ::access("/dev/shm", W_OK | X_OK) == 0 ? "/dev/shm"
                             : tmp && *tmp                            ? tmp
                                                                      : "/tmp";
    std::string tmpl = base + "/tread-fuzz-XXXXXX";
    if (!::mkdtemp(tmpl.data())) fail("cannot create a scratch folder under " + base);
    static const std::string made = tmpl;
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(made, ec);
    });
    return std::filesystem::path(tmpl);
  }();
  return dir;
}

/// Writes the input to `name` inside the scratch folder (replacing the previous input) and returns its path.
inline std::string writeInput(std::span<const uint8_t> data, const std::string& name) {
  const std::filesystem::path p = scratchDir() / name;
  std::error_code ec;
  std::filesystem::create_directories(p.parent_path(), ec);
  const int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("cannot write the input to " + p.string());
  size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n <= 0) fail("short write of the input to " + p.string());
    done += static_cast<size_t>(n);
  }
  ::close(fd);
  return p.string();
}

/// The bytes of a file now (empty if it cannot be read).
inline std::string readBack(const std::string& path) {
  std::string out;
  if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
    char buf[65536];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
    std::fclose(f);
  }
  return out;
}

/// Copies the repository's data/<sub> files into the scratch folder's <sub>, once, so that a robot or scene
/// input naming `../sensors/xv11.yaml` or `../robots/tetra_ds.yaml` (as the shipped files do) finds them.
inline void provideData(const std::string& sub) {
  std::error_code ec;
  const std::filesystem::path from = std::filesystem::path(TREAD_SOURCE_DIR) / "data" / sub;
  std::filesystem::create_directories(scratchDir() / sub, ec);
  for (const auto& e : std::filesystem::directory_iterator(from, ec))
    std::filesystem::copy_file(e.path(), scratchDir() / sub / e.path().filename(),
                               std::filesystem::copy_options::overwrite_existing, ec);
}

/// A refusal must be what the command line reports as bad input (exit 2: BadInput, NotFound or Unsupported)
/// with a message; `file`, when given, must be named in it. Internal and IoError (exit 1) break the promise.
inline void checkRefusal(const Status& s, const std::string& api, const std::string& file = "") {
  if (s.isOk()) fail(api + ": no value and an Ok status");
  const StatusCode c = s.code();
  if (c != StatusCode::BadInput && c != StatusCode::NotFound && c != StatusCode::Unsupported)
    fail(api + ": refused with code " + std::to_string(static_cast<int>(c)) +
         " (not bad input, exit 1 in the CLI): " + s.message());
  if (s.message().empty()) fail(api + ": refusal without a message");
  if (!file.empty() && s.message().find(file) == std::string::npos)
    fail(api + ": refusal does not name the file " + file + ": " + s.message());
}

/// Decodes a message of a type tread decodes (RosMessages.hpp) and converts it as the pipeline does; a
/// payload that does not decode must be refused with BadInput.
inline void decodeAs(const std::string& type, std::span<const uint8_t> cdr) {
  auto refused = [&](const Status& s) {
    if (s.code() != StatusCode::BadInput) fail("decode " + type + ": not BadInput: " + s.message());
  };
  if (type == ros_types::kLaserScan) {
    if (auto m = decodeLaserScan(cdr); !m) refused(m.status());
  } else if (type == ros_types::kImu) {
    if (auto m = decodeImu(cdr); !m)
      refused(m.status());
    else
      (void)toImuSample(*m, 1);
  } else if (type == ros_types::kOdometry) {
    if (auto m = decodeOdometry(cdr); !m)
      refused(m.status());
    else
      (void)toOdometrySample(*m, 1);
  } else if (type == ros_types::kTf) {
    if (auto m = decodeTf(cdr); !m) refused(m.status());
  } else if (type == ros_types::kInt32) {
    if (auto m = decodeInt32(cdr); !m) refused(m.status());
  } else if (type == ros_types::kPointCloud2) {
    if (auto m = decodePointCloud2(cdr); !m) refused(m.status());
  } else if (type == ros_types::kOccupancyGrid) {
    if (auto m = decodeOccupancyGrid(cdr); !m) refused(m.status());
  }
}

/// Reads every message of an opened bag (storage reader or whole bag) and decodes those of known types.
/// `next` must end in false or a refusal naming `file`. @return the messages read, -1 after a refusal.
template <typename Reader>
int64_t drainBag(Reader& reader, const std::string& api, const std::string& file) {
  BagMessage msg;
  for (int64_t count = 0; count < 1000000; ++count) {
    auto more = reader.next(msg);
    if (!more) {
      checkRefusal(more.status(), api + " next", file);
      return -1;
    }
    if (!*more) return count;
    for (const auto& t : reader.topics())
      if (t.name == msg.topic) {
        decodeAs(t.type, msg.data);
        break;
      }
  }
  fail(api + ": a bag of this size cannot hold a million messages");
}

}  // namespace tread::fuzz
