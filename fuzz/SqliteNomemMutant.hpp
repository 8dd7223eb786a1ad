#pragma once
/// @file SqliteNomemMutant.hpp
/// The db3 that fuzz_bag_db3 once failed on, rebuilt at run time so that no binary file is committed: both
/// fuzz_make_seeds (the regression replay of scripts/test --fuzz) and tests/io/BagReaderTest.cpp make it
/// here.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <string>
#include <vector>

#include "tread/core/Status.hpp"
#include "tread/io/Bag.hpp"

namespace tread::fuzz {

/// Applies the corruption fuzz/fuzz_bag_db3 found (a mutant of rosbag2's test bag multiple_files_2.db3) to a
/// bag file: in the first table-leaf page with at least 16 cells (a page of the messages table; the other
/// tables hold one row each) the cell at the start of the cell content area, the last row written there, is
/// overwritten with a record that claims a 4 GB payload (a payload-size varint of nine 0xff bytes: 2^32 - 1)
/// and whose topic_id is a 1000-byte blob, beyond the 489 bytes such a cell keeps on its page. Counting the
/// messages reads topic_id through the overflow chain of a 4 GB record, and sqlite 3.40 answers
/// SQLITE_NOMEM ("out of memory"), not SQLITE_CORRUPT. The fuzzer's mutant has the same nine 0xff bytes at a
/// cell's start; what follows there (the old timestamp read as rowid and record header) puts a column beyond
/// the page the same way. The lowest cell of a page leaves room for the 489 local bytes inside the page.
/// @return false when the file has no such page.
inline bool corruptLikeTheSqliteNomemMutant(std::vector<uint8_t>& db) {
  if (db.size() < 100) return false;
  const size_t page = (size_t{db[16]} << 8) | db[17];
  if (page < 512) return false;
  static const uint8_t kRecord[] = {0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff,  // payload 2^32 - 1
                                    0x01,                                                  // rowid 1
                                    0x06,        // record header of 6 bytes:
                                    0x00,        //   id: NULL (the rowid alias)
                                    0x8f, 0x5c,  //   topic_id: serial type 2012, a 1000-byte blob
                                    0x06,        //   timestamp: 8-byte integer
                                    0x2c};       //   data: a 16-byte blob
  for (size_t at = page; at + page <= db.size(); at += page) {  // page 1 holds the schema
    const uint8_t* h = db.data() + at;
    const size_t cells = (size_t{h[3]} << 8) | h[4];
    const size_t content = (size_t{h[5]} << 8) | h[6];
    if (h[0] != 0x0d || cells < 16 || content + 1024 > page) continue;
    std::copy(std::begin(kRecord), std::end(kRecord), db.begin() + static_cast<std::ptrdiff_t>(at + content));
    return true;
  }
  return false;
}

/// Writes the mutant's source into the new bag folder `dir`: like rosbag2's multiple_files_2.db3, one
/// /chatter std_msgs/msg/String topic with 529 messages "test", written by the repository's writer.
inline Status writeNomemSourceBag(const std::string& dir) {
  auto w = BagWriter::create(dir, BagStorage::Sqlite3);
  if (!w) return w.status();
  BagTopic topic;
  topic.name = "/chatter";
  topic.type = "std_msgs/msg/String";
  if (Status s = (*w)->addTopic(topic); !s) return s;
  const std::vector<uint8_t> test_string = {0, 1, 0, 0, 5, 0, 0, 0, 't', 'e', 's', 't', 0, 0, 0, 0};
  for (int k = 0; k < 529; ++k)
    if (Status s = (*w)->write({"/chatter", 1616653338330343018 + k * 1500000LL, test_string}); !s) return s;
  return (*w)->close();
}

}  // namespace tread::fuzz
