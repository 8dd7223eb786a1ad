#pragma once
/// @file SensorLog.hpp
/// Decoded robot logs: the LaserScan, Imu and Odometry messages of a bag (and, when asked for, a 3D lidar's
/// PointCloud2), in log-time order.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "tread/core/LaserScan.hpp"
#include "tread/core/Status.hpp"
#include "tread/io/Bag.hpp"
#include "tread/io/RosMessages.hpp"

namespace tread {

/// Which topics to decode. An empty imu / odom topic means "detect": the first topic of that type.
struct SensorLogTopics {
  /// The 2D lidar's LaserScan topic; empty only together with a cloud topic (a reader of the clouds alone).
  std::string scan = "/scan";
  std::string imu;
  std::string odom;
  /// A mixed-sensor robot's 3D lidar (sensor_msgs/PointCloud2); empty: not read (clouds are large, and only
  /// the terrain-class path uses them).
  std::string cloud;
  /// Read the scans alone: no IMU or odometry topic is looked for or decoded (a reader of the beam table,
  /// `sensor init`, which a damaged odometry topic must not stop).
  bool scans_only = false;
};

/// One decoded message.
struct SensorLogEvent {
  enum class Kind { Scan, Imu, Odometry, Cloud };
  Kind kind = Kind::Scan;
  int64_t log_time_ns = 0;
  int64_t message_index = 0;  ///< index of the message in the bag (for error messages)
  LaserScan scan;
  ImuMessage imu;
  OdometryMessage odom;
  PointCloud2Message cloud;
};

/// Streams the decoded scan, IMU and odometry messages of a bag.
class SensorLogReader {
 public:
  /// @return BadInput if the bag cannot be opened, or the scan topic is absent or not a LaserScan
  ///   (the message names the bag and the topics it has).
  static Expected<std::unique_ptr<SensorLogReader>> open(const std::string& bag_path,
                                                         const SensorLogTopics& topics);
  /// @return true with the next event, false at the end, BadInput naming the bag, topic and message index
  ///   for an undecodable payload.
  Expected<bool> next(SensorLogEvent& event);
  const std::string& scanTopic() const { return topics_.scan; }
  const std::string& imuTopic() const { return topics_.imu; }
  const std::string& odomTopic() const { return topics_.odom; }
  /// Number of scan messages the bag declares.
  int64_t scanCount() const { return scan_count_; }
  /// Topics of the bag whose name says "servo" (any case), as "name (type)": a servo that moves the lidar
  /// (the shared turboslam bags' /lidar_servo_angle nods the scan plane). tread projects every scan at the
  /// description's fixed mount, so a command says so when there is one (README, "What it does not do").
  const std::vector<std::string>& servoTopics() const { return servo_topics_; }
  /// What opening the bag noticed and read past (BagReader::notes).
  const std::vector<std::string>& bagNotes() const { return bag_->notes(); }

 private:
  std::string path_;
  SensorLogTopics topics_;
  std::unique_ptr<BagReader> bag_;
  BagMessage msg_;
  int64_t index_ = 0;
  int64_t scan_count_ = 0;
  std::vector<std::string> servo_topics_;
};

/// A whole decoded log in memory.
struct SensorLog {
  std::vector<LaserScan> scans;
  std::vector<ImuMessage> imu;
  std::vector<OdometryMessage> odom;
};
/// Reads every scan, IMU and odometry message of a bag.
Expected<SensorLog> loadSensorLog(const std::string& bag_path, const SensorLogTopics& topics);

}  // namespace tread
