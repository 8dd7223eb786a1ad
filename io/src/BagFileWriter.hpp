#pragma once
/// @file BagFileWriter.hpp
/// One storage file being written (a `.db3` or an `.mcap`) (private to the io module).

#include <cstdint>
#include <string>

#include "tread/core/Status.hpp"
#include "tread/io/Bag.hpp"

namespace tread {

/// The storage-specific half of BagWriter: topics get ids 1, 2, ... in declaration order.
class BagFileWriter {
 public:
  virtual ~BagFileWriter() = default;
  virtual Status addTopic(const BagTopic& topic, uint16_t id) = 0;
  virtual Status write(const BagMessage& msg, uint16_t topic_id) = 0;
  /// Completes and closes the file. @param metadata_yaml what metadata.yaml will hold (sqlite3 keeps a copy).
  virtual Status finish(const std::string& metadata_yaml) = 0;
};

}  // namespace tread
