// tread_node's entry point: one TreadNode, spun until shutdown (doc/ros.md).
#include <exception>
#include <memory>

#include <rclcpp/rclcpp.hpp>

#include "tread_ros/TreadNode.hpp"

int main(int argc, char** argv) {
  rclcpp::init(argc, argv);
  std::shared_ptr<tread_ros::TreadNode> node;
  try {
    node = std::make_shared<tread_ros::TreadNode>(rclcpp::NodeOptions());
  } catch (const std::exception& e) {
    // Bad parameters or files: one line naming the file and the problem, as `tread classify` prints it.
    RCLCPP_FATAL(rclcpp::get_logger("tread"), "%s", e.what());
    rclcpp::shutdown();
    return 2;
  }
  // An exception from a callback is not a start-up error: it propagates as rclcpp's own would.
  rclcpp::spin(node);
  node.reset();  // its destructor logs the run's counts while logging still works
  rclcpp::shutdown();
  return 0;
}
