// tread_node's own source (ros/tread_ros/src/TreadNode.cpp), compiled against the rclcpp test double
// (tests/ros_double/) and driven message by message: what the node publishes for a bag is what a
// ClassifierSession emits for it, through the node's parameters, subscriptions, converter and service.
#include "tread_ros/TreadNode.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>
#include <rclcpp_components/register_node_macro.hpp>

#include "RosMessagesFromLog.hpp"
#include "SessionReplay.hpp"
#include "TestData.hpp"
#include "tread/io/SensorLog.hpp"
#include "tread/runtime/ClassifierSession.hpp"
#include "tread/runtime/ClassifierSetup.hpp"
#include "tread_ros/MessageConverter.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

using LaserScanSub = rclcpp::Subscription<sensor_msgs::msg::LaserScan>;
using ImuSub = rclcpp::Subscription<sensor_msgs::msg::Imu>;
using OdometrySub = rclcpp::Subscription<nav_msgs::msg::Odometry>;
using GridPub = rclcpp::Publisher<nav_msgs::msg::OccupancyGrid>;
using CloudPub = rclcpp::Publisher<sensor_msgs::msg::PointCloud2>;

/// The grid rate the node and the reference session both run at [Hz of scan time].
constexpr double kGridRateHz = 4.0;

/// The baseline on the Tetra-DS with the grid at kGridRateHz of scan time, as node parameters.
rclcpp::NodeOptions baselineOptions(const fs::path& map_dir) {
  const std::string robot = (test::sourceDir() / "data/robots/tetra_ds.yaml").string();
  return rclcpp::NodeOptions().parameter_overrides({{"method", "baseline"},
                                                    {"robot", robot},
                                                    {"grid_rate_hz", kGridRateHz},
                                                    {"grid_on_new_obstacle", false},
                                                    {"map_dir", map_dir.string()}});
}

/// Every message of `bag` to the node's subscriptions in log order, the clock at each message's log time
/// (as `ros2 bag play BAG --clock` with use_sim_time).
void deliverBag(const fs::path& bag, tread_ros::TreadNode& node) {
  auto scan = node.test_endpoint<LaserScanSub>("scan");
  auto imu = node.test_endpoint<ImuSub>("imu");
  auto odom = node.test_endpoint<OdometrySub>("odom");
  ASSERT_TRUE(scan && imu && odom) << "the node subscribes to scan, imu and odom by default";
  test::forEachLogEvent(bag, SensorLogTopics{}, [&](const SensorLogEvent& ev) {
    node.get_clock()->test_set_now(ev.log_time_ns);
    if (ev.kind == SensorLogEvent::Kind::Scan) scan->test_deliver(test::asRos(ev.scan));
    if (ev.kind == SensorLogEvent::Kind::Imu) imu->test_deliver(test::asRos(ev.imu));
    if (ev.kind == SensorLogEvent::Kind::Odometry) odom->test_deliver(test::asRos(ev.odom));
  });
}

/// What a ClassifierSession with the same files and options emits for the bag (no end of stream: the node
/// runs until it is stopped), converted as the node converts it.
struct SessionOutput {
  std::vector<nav_msgs::msg::OccupancyGrid> grids;
  std::vector<sensor_msgs::msg::PointCloud2> clouds;
};

SessionOutput sessionOutput(const fs::path& bag) {
  SessionOutput out;
  ClassifierFiles files;
  files.method = "baseline";
  files.robot = (test::sourceDir() / "data/robots/tetra_ds.yaml").string();
  auto setup = makeClassifier(files);
  EXPECT_TRUE(setup) << setup.status().message();
  if (!setup) return out;
  ClassifierSessionOptions options;
  options.grid_rate_hz = kGridRateHz;  // as baselineOptions() sets the node
  options.grid_on_new_obstacle = false;
  auto session = ClassifierSession::create(*setup->classifier, options);
  EXPECT_TRUE(session) << session.status().message();
  if (!session) return out;
  (*session)->setGridCallback([&](const OccupancyGridMessage& m) {
    tread_ros::toRos(m, out.grids.emplace_back());
    return Status::ok();
  });
  (*session)->setCloudCallback([&](const PointCloud2Message& m) {
    tread_ros::toRos(m, out.clouds.emplace_back());
    return Status::ok();
  });
  test::replayThroughSession(bag, **session, {}, {}, false);
  return out;
}

/// A simulated hall drive of `seconds` in `dir`/sim and a baseline node with its two publishers.
struct NodeOnHallDrive {
  NodeOnHallDrive(const test::TempDir& dir, double seconds, int seed) {
    auto sim = test::runTread("simulate --scene " + test::q(test::shortHallScene(dir.path(), seconds)) +
                              " --seed " + std::to_string(seed) + " --out " + test::q(dir / "sim"));
    EXPECT_EQ(sim.exit_code, 0) << sim.err;
    node = std::make_shared<tread_ros::TreadNode>(baselineOptions(dir / "maps"));
    grid = node->test_endpoint<GridPub>("tread/grid");
    cloud = node->test_endpoint<CloudPub>("tread/classified_points");
    EXPECT_TRUE(grid && cloud);
  }
  std::shared_ptr<tread_ros::TreadNode> node;
  std::shared_ptr<GridPub> grid;
  std::shared_ptr<CloudPub> cloud;
};

TEST(TreadNode, PublishesForABagWhatTheSessionEmitsAndSavesTheMapOnRequest) {
  test::TempDir dir;
  NodeOnHallDrive run(dir, 6.0, 11);
  ASSERT_TRUE(run.grid && run.cloud);
  const auto& [node, grid, cloud] = std::tie(run.node, run.grid, run.cloud);
  // doc/ros.md's QoS table: a latched, reliable grid; a reliable cloud; sensor-data QoS on the inputs.
  EXPECT_TRUE(grid->test_qos().test_reliable());
  EXPECT_TRUE(grid->test_qos().test_transient_local());
  EXPECT_EQ(grid->test_qos().depth(), 1u);
  EXPECT_TRUE(cloud->test_qos().test_reliable());
  EXPECT_FALSE(node->test_endpoint<LaserScanSub>("scan")->test_qos().test_reliable());

  deliverBag(dir / "sim", *node);
  const SessionOutput expected = sessionOutput(dir / "sim");
  ASSERT_GT(expected.clouds.size(), 50u);
  ASSERT_GT(expected.grids.size(), 10u);
  ASSERT_EQ(cloud->test_published().size(), expected.clouds.size());
  ASSERT_EQ(grid->test_published().size(), expected.grids.size());
  for (size_t k = 0; k < expected.clouds.size(); ++k)
    EXPECT_TRUE(cloud->test_published()[k] == expected.clouds[k]) << "cloud " << k << " differs";
  for (size_t k = 0; k < expected.grids.size(); ++k)
    EXPECT_TRUE(grid->test_published()[k] == expected.grids[k]) << "grid " << k << " differs";
  EXPECT_EQ(grid->test_published().back().header.frame_id, "odom");

  auto save = node->test_endpoint<rclcpp::Service<std_srvs::srv::Trigger>>("~/save_map");
  ASSERT_TRUE(save);
  const std_srvs::srv::Trigger::Response saved = save->test_call({});
  ASSERT_TRUE(saved.success) << saved.message;
  EXPECT_EQ(fs::path(saved.message).parent_path(), dir / "maps");
  for (const char* f : {"map.pgm", "map.yaml", "overview.png"})
    EXPECT_TRUE(fs::is_regular_file(fs::path(saved.message) / f)) << f;
  // The same stamp again: the folder exists, and the map is not overwritten.
  const std_srvs::srv::Trigger::Response again = save->test_call({});
  EXPECT_FALSE(again.success);
  EXPECT_NE(again.message.find(saved.message), std::string::npos) << again.message;
}

TEST(TreadNode, FastInputsQueueDeeperNoCloudsWithoutACloudSensorAndAnOdometryFrameMismatchIsSaidOnce) {
  test::TempDir dir;
  auto node = std::make_shared<tread_ros::TreadNode>(baselineOptions(dir / "maps"));
  auto scan = node->test_endpoint<LaserScanSub>("scan");
  auto imu = node->test_endpoint<ImuSub>("imu");
  auto odom = node->test_endpoint<OdometrySub>("odom");
  ASSERT_TRUE(scan && imu && odom);
  // One thread runs every callback: a 200 Hz IMU must not overflow its queue during a scan's work.
  EXPECT_EQ(scan->test_qos().depth(), 5u);
  EXPECT_EQ(imu->test_qos().depth(), 100u);
  EXPECT_EQ(odom->test_qos().depth(), 100u);
  EXPECT_FALSE(imu->test_qos().test_reliable());
  // No cloud sensor configured: no subscription that would copy every cloud only to count it.
  EXPECT_FALSE(node->test_endpoint<rclcpp::Subscription<sensor_msgs::msg::PointCloud2>>("points"));

  const auto warnings = [] {
    return std::count_if(rclcpp::double_detail::logLines().begin(), rclcpp::double_detail::logLines().end(),
                         [](const std::string& l) { return l.find("set odom_frame") != std::string::npos; });
  };
  const auto before = warnings();
  nav_msgs::msg::Odometry o;
  o.header.frame_id = "robot1/odom";
  o.pose.pose.orientation.w = 1.0;
  for (int k = 0; k < 3; ++k) {
    o.header.stamp.sec = k;
    node->get_clock()->test_set_now(int64_t{k} * 1'000'000'000);
    odom->test_deliver(o);
  }
  EXPECT_EQ(warnings(), before + 1);
}

TEST(TreadNode, AComponentContainerLoadsItByItsClassNameWithTheContainersOptions) {
  test::TempDir dir;
  const auto& registered = rclcpp_components::test_registered_nodes();
  const auto it = registered.find("tread_ros::TreadNode");
  ASSERT_NE(it, registered.end()) << "RCLCPP_COMPONENTS_REGISTER_NODE(tread_ros::TreadNode) in TreadNode.cpp";
  const std::shared_ptr<rclcpp::Node> loaded = it->second(baselineOptions(dir / "maps"));
  auto* node = dynamic_cast<tread_ros::TreadNode*>(loaded.get());
  ASSERT_NE(node, nullptr);
  EXPECT_TRUE(node->test_endpoint<LaserScanSub>("scan"));
  EXPECT_TRUE(node->test_endpoint<GridPub>("tread/grid"));
  // A start-up error reaches the container as the exception tread_node's main reports.
  rclcpp::NodeOptions bad = baselineOptions(dir / "maps");
  std::vector<rclcpp::Parameter> overrides = bad.parameter_overrides();
  for (rclcpp::Parameter& p : overrides)
    if (p.get_name() == "robot") p = {"robot", (dir / "no_such_robot.yaml").string()};
  bad.parameter_overrides(overrides);
  try {
    (void)it->second(bad);
    ADD_FAILURE() << "a missing robot file must stop the load";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_robot.yaml"), std::string::npos) << e.what();
  }
}

TEST(TreadNode, TheFirstScanErrorIsLoggedAtClockZeroAndAConfiguredCloudSensorIsSubscribed) {
  // Simulated time starts at 0, where rcutils' throttle (and the double's, which copies it) logs nothing for
  // its first period: the node's own limiter must still say the first error.
  test::TempDir dir;
  auto node = std::make_shared<tread_ros::TreadNode>(baselineOptions(dir / "maps"));
  auto scan = node->test_endpoint<LaserScanSub>("scan");
  ASSERT_TRUE(scan);
  auto preset = findSensorPreset("urg04lx");
  ASSERT_TRUE(preset);
  sensor_msgs::msg::LaserScan msg;
  msg.header.stamp.sec = 3;
  msg.angle_min = static_cast<float>(preset->angle_min);
  msg.angle_increment = static_cast<float>(preset->angle_increment);
  msg.angle_max = msg.angle_min + msg.angle_increment * static_cast<float>(preset->beam_count - 1);
  msg.range_min = 0.02f;
  msg.range_max = 5.6f;
  msg.ranges.assign(static_cast<size_t>(preset->beam_count), 1.0f);
  const auto errors = [] {
    return std::count_if(
        rclcpp::double_detail::logLines().begin(), rclcpp::double_detail::logLines().end(),
        [](const std::string& l) { return l.rfind("ERROR", 0) == 0 && l.find("scan") != std::string::npos; });
  };
  const auto before = errors();
  node->get_clock()->test_set_now(0);
  scan->test_deliver(msg);
  scan->test_deliver(msg);  // the same stamp again: refused under the default `stamps.repeated: error`
  EXPECT_EQ(errors(), before + 1);

  // With a cloud sensor the node subscribes to the clouds (without one it does not, above).
  rclcpp::NodeOptions options = baselineOptions(dir / "maps");
  std::vector<rclcpp::Parameter> overrides = options.parameter_overrides();
  for (rclcpp::Parameter& p : overrides)
    if (p.get_name() == "robot")
      p = rclcpp::Parameter("robot", (test::sourceDir() / "data/robots/isr_m1_mixed.yaml").string());
  overrides.emplace_back("cloud_sensor", "roof_lidar");
  options.parameter_overrides(overrides);
  auto mixed = std::make_shared<tread_ros::TreadNode>(options);
  EXPECT_TRUE(mixed->test_endpoint<rclcpp::Subscription<sensor_msgs::msg::PointCloud2>>("points"));
}

TEST(LogLimiter, SaysTheFirstLineAtOnceAndCountsWhatItHoldsBack) {
  // rclcpp's throttle macros start at time 0: under simulated time the first error would be dropped.
  tread_ros::LogLimiter limit(std::chrono::hours(1));
  EXPECT_TRUE(limit.due());
  EXPECT_EQ(limit.suppressedText("scan errors"), "");
  EXPECT_FALSE(limit.due());
  EXPECT_FALSE(limit.due());
  EXPECT_EQ(limit.suppressedText("scan errors"), " (2 more scan errors since the last)");
  EXPECT_EQ(limit.suppressedText("scan errors"), "");
  tread_ros::LogLimiter every(std::chrono::nanoseconds(0));
  EXPECT_TRUE(every.due());
  EXPECT_TRUE(every.due());
}

TEST(TreadNode, ABagPlayedInALoopGivesTheSameGridsAndCloudsOnEveryPass) {
  // `ros2 bag play --loop` with use_sim_time: the clock and the stamps jump back to the bag's start. The
  // pipeline starts its history over (stamps.jump_back_restart), the classifier its rolling grid and the
  // session its grid timer, so the second pass publishes what the first did, instead of nothing.
  test::TempDir dir;
  NodeOnHallDrive run(dir, 4.0, 5);
  ASSERT_TRUE(run.grid && run.cloud);
  const auto& [node, grid, cloud] = std::tie(run.node, run.grid, run.cloud);
  deliverBag(dir / "sim", *node);
  const size_t grids = grid->test_published().size(), clouds = cloud->test_published().size();
  ASSERT_GT(clouds, 20u);
  ASSERT_GT(grids, 5u);
  deliverBag(dir / "sim", *node);
  ASSERT_EQ(cloud->test_published().size(), 2 * clouds);
  ASSERT_EQ(grid->test_published().size(), 2 * grids);
  for (size_t k = 0; k < clouds; ++k)
    EXPECT_TRUE(cloud->test_published()[clouds + k] == cloud->test_published()[k]) << "cloud " << k;
  for (size_t k = 0; k < grids; ++k)
    EXPECT_TRUE(grid->test_published()[grids + k] == grid->test_published()[k]) << "grid " << k;
}

TEST(TreadNode, ItsParametersFileAndLaunchFileKeepUpWithWhatItDeclares) {
  test::TempDir dir;
  auto node = std::make_shared<tread_ros::TreadNode>(baselineOptions(dir / "maps"));
  const fs::path package = test::sourceDir() / "ros/tread_ros";
  // config/tread.yaml holds every parameter the node declares, with the node's default, and nothing else.
  const YAML::Node params =
      YAML::LoadFile((package / "config/tread.yaml").string())["/**"]["ros__parameters"];
  ASSERT_TRUE(params.IsMap());
  std::set<std::string> declared, launchable;
  for (const rclcpp::Parameter& p : node->test_declared()) {
    declared.insert(p.get_name());
    ASSERT_TRUE(params[p.get_name()]) << "config/tread.yaml lacks " << p.get_name();
    const YAML::Node value = params[p.get_name()];
    if (const auto* text = std::get_if<std::string>(&p.value())) {
      EXPECT_EQ(value.as<std::string>(), *text) << p.get_name();
      const bool topic_or_frame = p.get_name().ends_with("_topic") || p.get_name().ends_with("_frame");
      if (!topic_or_frame) launchable.insert(p.get_name());
    } else if (const auto* number = std::get_if<double>(&p.value())) {
      EXPECT_DOUBLE_EQ(value.as<double>(), *number) << p.get_name();
    } else if (const auto* flag = std::get_if<bool>(&p.value())) {
      EXPECT_EQ(value.as<bool>(), *flag) << p.get_name();
    }
  }
  for (const auto& entry : params) EXPECT_TRUE(declared.count(entry.first.as<std::string>())) << entry.first;
  // The launch file lets every string parameter but the topics and frames (remapped in ROS) be overridden.
  std::ifstream launch(package / "launch/tread.launch.py");
  std::stringstream text;
  text << launch.rdbuf();
  std::smatch list;
  const std::string source = text.str();
  ASSERT_TRUE(std::regex_search(source, list, std::regex(R"(FILE_PARAMETERS = \[([^\]]*)\])")));
  std::set<std::string> in_launch;
  const std::string names = list[1].str();
  const std::regex quoted("'([a-z_]+)'");
  for (std::sregex_iterator it(names.begin(), names.end(), quoted), end; it != end; ++it)
    in_launch.insert((*it)[1].str());
  EXPECT_EQ(in_launch, launchable);
}

TEST(TreadNode, ABadFileStopsItAtStartWithOneLineNamingTheFile) {
  test::TempDir dir;
  const fs::path bad = dir / "runtime.yaml";
  std::ofstream(bad) << "grid:\n  resolution: banana\n";
  rclcpp::NodeOptions options = baselineOptions(dir / "maps");
  std::vector<rclcpp::Parameter> overrides = options.parameter_overrides();
  overrides.emplace_back("runtime_config", bad.string());
  options.parameter_overrides(overrides);
  try {
    tread_ros::TreadNode node(options);
    FAIL() << "a bad runtime_config file was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }
  // A parameter of the wrong type is refused by the parameter layer, before any file is read.
  options.parameter_overrides({{"robot", 3}});
  EXPECT_THROW(tread_ros::TreadNode{options}, std::invalid_argument);
}

}  // namespace
}  // namespace tread
