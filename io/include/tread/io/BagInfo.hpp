#pragma once
/// @file BagInfo.hpp
/// What `tread bag info` reports: storage, files, topics with counts, duration, LaserScan range faults.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tread/core/LaserScan.hpp"
#include "tread/core/Status.hpp"
#include "tread/io/Bag.hpp"

namespace tread {

/// Beam counts and range faults of the scans of one LaserScan topic (or of a CARMEN log).
/// Every range falls in exactly one of: valid, nan, inf, negative, below_min (>= 0 and < range_min),
/// above_max (> range_max).
struct ScanStats {
  int64_t scans = 0;
  int64_t empty_scans = 0;  ///< scans with no beams
  int64_t beams_min = 0, beams_median = 0, beams_max = 0;
  int64_t ranges = 0;
  int64_t nan = 0, inf = 0, negative = 0, below_min = 0, above_max = 0;
  int64_t distinct_increments = 0;    ///< distinct finite angle_increment values
  int64_t non_finite_increments = 0;  ///< scans whose angle_increment is NaN or infinite
  int64_t invalid() const { return nan + inf + negative + below_min + above_max; }
  double invalidFraction() const { return ranges > 0 ? static_cast<double>(invalid()) / ranges : 0.0; }
};

/// Accumulates ScanStats scan by scan.
class ScanStatsAccumulator {
 public:
  void add(const LaserScan& scan);
  /// @return the totals with min / median / max beam counts.
  ScanStats finish() const;

 private:
  ScanStats stats_;
  std::vector<int64_t> beams_;
  std::vector<float> increments_;
};

/// One topic of a bag, with scan statistics for LaserScan topics.
struct BagTopicInfo {
  BagTopic topic;
  std::optional<ScanStats> scan;
};

/// Summary of a whole bag.
struct BagInfo {
  std::string path;
  BagStorage storage = BagStorage::Sqlite3;
  std::vector<std::string> files;
  int metadata_version = 0;
  bool reindexed = false;
  int64_t message_count = 0;
  BagCompressionCounts compression;  ///< rosbag2's zstd compression, counted over the whole bag
  int64_t start_ns = 0, end_ns = 0;  ///< log times of the first and last message (0 when empty)
  std::vector<BagTopicInfo> topics;
  std::vector<std::string> notes;  ///< BagReader::notes: what the open noticed and read past
  BagCustomData custom_data;       ///< metadata.yaml's custom_data
};

/// Reads every message of a bag (decoding LaserScan topics) and summarizes it.
/// @param only_topic if not empty, report only this topic (BadInput if the bag lacks it).
/// @return BadInput naming the bag (and topic and message index) for unreadable or undecodable data.
Expected<BagInfo> inspectBag(const std::string& path, const std::string& only_topic = "");

}  // namespace tread
