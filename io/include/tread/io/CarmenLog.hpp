#pragma once
/// @file CarmenLog.hpp
/// CARMEN robot logs (Radish "corrected" logs, gzip text): the FLASER laser records.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "tread/core/LaserScan.hpp"
#include "tread/core/Status.hpp"

namespace tread {

/// One `FLASER n r1..rn x y theta odom_x odom_y odom_theta ipc_timestamp [hostname] [logger_timestamp]`
/// record.
struct CarmenScan {
  LaserScan scan;                     ///< ranges [m]; beams over 180 deg starting at -90 deg
  std::array<double, 3> pose{};       ///< corrected x, y [m], theta [rad]
  std::array<double, 3> odom_pose{};  ///< raw odometry x, y [m], theta [rad]
  double ipc_timestamp = 0.0;         ///< [s]
  std::string hostname;               ///< empty when the record has none
  double logger_timestamp = 0.0;      ///< [s]; equals ipc_timestamp when the record has none
  int64_t line = 0;                   ///< 1-based line in the file
};

/// The laser scans of a CARMEN log.
struct CarmenLog {
  std::vector<CarmenScan> scans;
  int64_t other_records = 0;        ///< ODOM, PARAM, NEFF, comments, ...: skipped
  double max_range_sentinel = 0.0;  ///< 50, 51.2 or 81.9 when the log uses one, else 0
  bool gzip = false;                ///< the file was gzip data (else plain text)
};

/// Reads a CARMEN log, gzip-compressed or plain (zlib reads both). Timestamps may be irregular (they are
/// kept as recorded) and the hostname may be missing. Every scan gets range_min 0.01 m (0 is "no return")
/// and range_max just below the log's max-range sentinel (the known sentinel nearest the largest range,
/// minus 0.2 m, since drivers report it slightly low, e.g. 81.83 or 51.05), so sentinel readings count as
/// invalid; without a sentinel range_max is the largest range in the log.
/// @return NotFound for a missing file, BadInput naming the file and line for a malformed FLASER record
///   or corrupt gzip data.
Expected<CarmenLog> loadCarmenLog(const std::string& path);

}  // namespace tread
