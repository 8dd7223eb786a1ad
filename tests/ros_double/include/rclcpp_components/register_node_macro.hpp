#pragma once
/// @file register_node_macro.hpp
/// Test double of rclcpp_components/register_node_macro.hpp (ros_double/README.md). rclcpp_components'
/// macro registers a class_loader factory that a component container calls with the container's
/// rclcpp::NodeOptions; this one registers the same call in a table that a test can look up by the class's
/// name, so that a test can load the node as a container would.

#include <functional>
#include <map>
#include <memory>
#include <string>

#include "rclcpp/rclcpp.hpp"

namespace rclcpp_components {

/// What the double's registration keeps per class: a container's call, NodeOptions in, a node out.
using TestNodeFactory = std::function<std::shared_ptr<rclcpp::Node>(const rclcpp::NodeOptions&)>;

/// The registered classes by the name written in the macro (test_... names are the double's own).
inline std::map<std::string, TestNodeFactory>& test_registered_nodes() {
  static std::map<std::string, TestNodeFactory> nodes;
  return nodes;
}

struct TestNodeRegistration {
  TestNodeRegistration(const char* name, TestNodeFactory factory) {
    test_registered_nodes()[name] = std::move(factory);
  }
};

}  // namespace rclcpp_components

/// As rclcpp_components' macro: once per component, in one translation unit, for a class with a constructor
/// taking rclcpp::NodeOptions.
#define RCLCPP_COMPONENTS_REGISTER_NODE(NodeClass)                                              \
  namespace {                                                                                   \
  const ::rclcpp_components::TestNodeRegistration test_node_registration(                       \
      #NodeClass, [](const ::rclcpp::NodeOptions& options) -> std::shared_ptr<::rclcpp::Node> { \
        return std::make_shared<NodeClass>(options);                                            \
      });                                                                                       \
  }
