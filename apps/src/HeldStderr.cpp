#include "HeldStderr.hpp"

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

void HeldStderr::finish(int exit_code) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (!passing_ && exit_code == kExitBadInput) {
    // The error line is the last one written; a warning before it would make the refusal two lines.
    std::string text = held_;
    while (!text.empty() && text.back() == '\n') text.pop_back();
    const size_t start = text.rfind('\n');
    held_ = text.empty() ? text : (start == std::string::npos ? text : text.substr(start + 1)) + "\n";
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
