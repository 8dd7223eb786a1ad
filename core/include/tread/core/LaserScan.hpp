#pragma once
/// @file LaserScan.hpp
/// ROS-free mirror of sensor_msgs/LaserScan: what a log reader hands to the core.

#include <cstdint>
#include <string>
#include <vector>

namespace tread {

/// One raw scan as recorded: the beam count and angle grid may differ from scan to scan.
struct LaserScan {
  int64_t stamp_ns = 0;            ///< header stamp, nanoseconds since the epoch of the log
  std::string frame_id;            ///< header frame_id
  float angle_min = 0.0f;          ///< angle of the first range [rad]
  float angle_max = 0.0f;          ///< angle of the last range [rad]
  float angle_increment = 0.0f;    ///< angular step between ranges [rad]
  float time_increment = 0.0f;     ///< time between consecutive ranges [s]
  float scan_time = 0.0f;          ///< time between scans [s]
  float range_min = 0.0f;          ///< smallest valid range [m]
  float range_max = 0.0f;          ///< largest valid range [m]
  std::vector<float> ranges;       ///< [m]; inf, NaN and values outside [range_min, range_max] are invalid
  std::vector<float> intensities;  ///< device units; empty when the driver gives none
};

}  // namespace tread
