#pragma once
/// @file LogLimiter.hpp
/// At most one log line per period for a message that can recur on every scan, counting the ones held back.
/// rclcpp's *_THROTTLE macros are not used for this: they start from time 0 and take the node's clock, so
/// under simulated time (or before the first /clock message) they drop every line of the first period,
/// the first error included.

#include <chrono>
#include <cstdint>
#include <string>

namespace tread_ros {

/// A rate limit for one kind of log line, on the steady clock. Not thread-safe: one per callback.
class LogLimiter {
 public:
  explicit LogLimiter(std::chrono::steady_clock::duration period = std::chrono::seconds(5))
      : period_(period) {}

  /// @return true for the first call and then once a period has passed since the last true; false calls
  ///   are counted for suppressedText().
  bool due() {
    const auto now = std::chrono::steady_clock::now();
    if (logged_ && now - last_ < period_) {
      ++held_back_;
      return false;
    }
    logged_ = true;
    last_ = now;
    return true;
  }

  /// " (N more <what> since the last)" for the lines held back since the last due() that returned true,
  /// "" when none; resets the count. @param what the kind of line, plural ("scan errors").
  std::string suppressedText(const std::string& what) {
    if (held_back_ == 0) return "";
    std::string text = " (";
    text += std::to_string(held_back_);
    text += " more ";
    text += what;
    text += " since the last)";
    held_back_ = 0;
    return text;
  }

 private:
  std::chrono::steady_clock::duration period_;
  std::chrono::steady_clock::time_point last_{};
  bool logged_ = false;
  int64_t held_back_ = 0;
};

}  // namespace tread_ros
