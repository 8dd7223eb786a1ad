#pragma once
/// @file HeldStderr.hpp
/// What a command writes to std::cerr before its work starts (warnings while its inputs load), held so that a
/// run refused as bad input prints its one error line and nothing else (doc/conventions.md, "Messages"). The
/// hold ends when the work starts (the first progress update) or when the command ends: then the held text
/// is written in order and everything after passes straight through.

#include <mutex>
#include <streambuf>
#include <string>

namespace tread::app {

class HeldStderr : public std::streambuf {
 public:
  /// @param real the stream buffer std::cerr wrote to (the terminal or the log).
  explicit HeldStderr(std::streambuf* real) : real_(real) {}
  /// Writes what is held and passes everything through from now on.
  void release();
  /// Ends the hold for a run that exits with `exit_code`: bad input (2) keeps only the last line held (the
  /// error, which reportStatus writes last), with the count of the lines before it; `verbose` or any other
  /// exit releases the whole text.
  void finish(int exit_code, bool verbose);
  /// The stream buffer it writes to, for std::cerr once the run is over.
  std::streambuf* realBuffer() const { return real_; }

 protected:
  int overflow(int c) override;
  std::streamsize xsputn(const char* s, std::streamsize n) override;
  int sync() override;

 private:
  void releaseLocked();

  std::streambuf* real_;
  std::string held_;
  bool passing_ = false;
  // std::cerr may be written from any thread (no library writes to it today, but a command's callback may
  // run on a worker): std::cerr's own buffer is stdio's, which locks, so this one does too.
  mutable std::mutex mutex_;
};

/// Releases the hold of the running command, if any (Progress calls it when the work starts).
void releaseHeldStderr();
/// Installs `held` as the one releaseHeldStderr() acts on (nullptr: none).
void setHeldStderr(HeldStderr* held);

}  // namespace tread::app
