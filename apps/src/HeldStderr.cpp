#include "HeldStderr.hpp"

#include <algorithm>

#include "Command.hpp"

namespace tread::app {
namespace {

HeldStderr* g_held = nullptr;  // the program's one command run (main); no library code sees it

}  // namespace

void HeldStderr::release() {
  const std::lock_guard<std::mutex> lock(mutex_);
  releaseLocked();
}

void HeldStderr::releaseLocked() {
  if (passing_) return;
  passing_ = true;
  if (!held_.empty()) real_->sputn(held_.data(), static_cast<std::streamsize>(held_.size()));
  held_.clear();
  real_->pubsync();
}

void HeldStderr::finish(int exit_code, bool verbose) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (!passing_ && exit_code == kExitBadInput && !verbose) {
    // The error line is the last one written; the warnings before it would make the refusal several lines.
    // They are counted on it, and `tread --verbose` shows them.
    std::string text = held_;
    while (!text.empty() && text.back() == '\n') text.pop_back();
    const size_t start = text.rfind('\n');
    std::string line = start == std::string::npos ? text : text.substr(start + 1);
    const auto earlier =
        start == std::string::npos
            ? 0
            : std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(start) + 1, '\n');
    if (earlier > 0)
      line += " (after " + std::to_string(earlier) + " warning line" + (earlier == 1 ? "" : "s") +
              " while loading the inputs: tread --verbose shows them)";
    held_ = line.empty() ? line : line + "\n";
  }
  releaseLocked();
}

int HeldStderr::overflow(int c) {
  if (c == traits_type::eof()) return traits_type::not_eof(c);
  const std::lock_guard<std::mutex> lock(mutex_);
  if (passing_) return real_->sputc(static_cast<char>(c));
  held_ += static_cast<char>(c);
  return c;
}

std::streamsize HeldStderr::xsputn(const char* s, std::streamsize n) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (passing_) return real_->sputn(s, n);
  held_.append(s, static_cast<size_t>(n));
  return n;
}

int HeldStderr::sync() {
  const std::lock_guard<std::mutex> lock(mutex_);
  return passing_ ? real_->pubsync() : 0;
}

void releaseHeldStderr() {
  if (g_held) g_held->release();
}

void setHeldStderr(HeldStderr* held) {
  g_held = held;
}

}  // namespace tread::app
