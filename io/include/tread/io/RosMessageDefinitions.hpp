#pragma once
/// @file RosMessageDefinitions.hpp
/// ROS 2 message definitions (ros2msg, as `ros2 bag record` stores them: the message, then each type it
/// uses after a line of 80 '=' and "MSG: package/Type") of the messages tread writes, so that an output bag
/// is self-describing and opens in Foxglove (MCAP schema data) or RViz. Comments are left out; field names,
/// types and constants are those of ros2/common_interfaces.

#include <string>

namespace tread {

/// nav_msgs/msg/OccupancyGrid with its dependencies.
const std::string& occupancyGridDefinition();
/// sensor_msgs/msg/PointCloud2 with its dependencies.
const std::string& pointCloud2Definition();

}  // namespace tread
