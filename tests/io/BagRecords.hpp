#pragma once
/// @file BagRecords.hpp
/// Reads every message of a bag as (topic, log time, payload) so tests can compare bags byte for byte.

#include <cstdint>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "tread/io/Bag.hpp"

namespace tread::test {

using BagRecord = std::tuple<std::string, int64_t, std::vector<uint8_t>>;

/// All messages of the bag in reading order; a failure to open or read is a test failure.
inline std::vector<BagRecord> readAllRecords(const std::string& path) {
  auto bag = BagReader::open(path);
  EXPECT_TRUE(bag) << bag.status().message();
  std::vector<BagRecord> out;
  if (!bag) return out;
  BagMessage m;
  while (true) {
    auto got = (*bag)->next(m);
    EXPECT_TRUE(got) << got.status().message();
    if (!got || !*got) break;
    out.emplace_back(m.topic, m.log_time_ns, m.data);
  }
  return out;
}

}  // namespace tread::test
