#pragma once
/// @file Progress.hpp
/// Progress of long work: a bar on a terminal, plain periodic lines when stderr is not a tty.

#include <chrono>
#include <cstdint>
#include <string>

namespace tread::app {

class Progress {
 public:
  /// @param label what is being done. @param total units of work (0 if unknown).
  Progress(std::string label, int64_t total);
  ~Progress();
  void update(int64_t done);
  void finish();

 private:
  std::string label_;
  int64_t total_;
  int64_t done_ = 0;
  bool tty_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace tread::app
