#include "Progress.hpp"

#include <unistd.h>

#include <cstdio>

#include "HeldStderr.hpp"

namespace tread::app {

Progress::Progress(std::string label, int64_t total)
    : label_(std::move(label)), total_(total), tty_(isatty(STDERR_FILENO) != 0) {
  start_ = last_ = std::chrono::steady_clock::now();
}

Progress::~Progress() {
  finish();
}

void Progress::update(int64_t done) {
  // The work has started: warnings of the inputs are no longer held back for a refusal (HeldStderr.hpp).
  releaseHeldStderr();
  done_ = done;
  const auto now = std::chrono::steady_clock::now();
  const auto since = std::chrono::duration<double>(now - last_).count();
  if (since < (tty_ ? 0.1 : 5.0)) return;
  last_ = now;
  const double frac = total_ > 0 ? static_cast<double>(done) / static_cast<double>(total_) : 0.0;
  if (tty_) {
    const int width = 30;
    const int fill = static_cast<int>(frac * width);
    std::fprintf(stderr, "\r%s [%.*s%*s] %3d%%", label_.c_str(), fill, "##############################",
                 width - fill, "", static_cast<int>(frac * 100));
  } else {
    std::fprintf(stderr, "%s: %lld/%lld\n", label_.c_str(), static_cast<long long>(done),
                 static_cast<long long>(total_));
  }
  std::fflush(stderr);
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (tty_ && done_ > 0) std::fprintf(stderr, "\r%s done%40s\n", label_.c_str(), "");
}

}  // namespace tread::app
