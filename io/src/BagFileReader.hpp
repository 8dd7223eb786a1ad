#pragma once
/// @file BagFileReader.hpp
/// One storage file of a bag (a `.db3` or an `.mcap`), read in log-time order (private to the io module).

#include <vector>

#include "tread/core/Status.hpp"
#include "tread/io/Bag.hpp"

namespace tread {

/// What the folder-level reader merges: the topics of one file with counts taken from its data, and its
/// messages in non-decreasing log time.
class BagFileReader {
 public:
  virtual ~BagFileReader() = default;
  /// Topics declared in the file, message_count counted from the file's messages.
  virtual const std::vector<BagTopic>& topics() const = 0;
  /// @return true with the next message, false at the end, BadInput on corrupt data.
  virtual Expected<bool> next(BagMessage& msg) = 0;
  virtual Status rewind() = 0;
};

}  // namespace tread
