// tread_node's entry point: one TreadNode, spun until shutdown (doc/ros.md).
#include <exception>
#include <memory>

#include <rclcpp/rclcpp.hpp>

#include "tread_ros/TreadNode.hpp"

int main(int argc, char** argv) {
  rclcpp::init(argc, argv);
  int exit_code = 0;
  try {
    rclcpp::spin(std::make_shared<tread_ros::TreadNode>(rclcpp::NodeOptions()));
  } catch (const std::exception& e) {
    // Bad parameters or files: one line naming the file and the problem, as `tread classify` prints it.
    RCLCPP_FATAL(rclcpp::get_logger("tread"), "%s", e.what());
    exit_code = 2;
  }
  rclcpp::shutdown();
  return exit_code;
}
