#pragma once
// rclcpp test double (tests/ros_double/README.md): the rosidl header of the same name.
#include "tread_ros_double/Messages.hpp"
