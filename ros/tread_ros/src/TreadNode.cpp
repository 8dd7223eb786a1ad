// tread_node's implementation (TreadNode.hpp says what it is).
#include "tread_ros/TreadNode.hpp"

#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

#include <rclcpp_components/register_node_macro.hpp>

#include "tread_ros/MessageConverter.hpp"

namespace tread_ros {

TreadNode::TreadNode(const rclcpp::NodeOptions& options) : rclcpp::Node("tread", options) {
  tread::ClassifierFiles files;
  files.method = declare_parameter<std::string>("method", files.method);
  files.robot = declare_parameter<std::string>("robot", "");
  files.sensor = declare_parameter<std::string>("sensor", "");
  files.calib = declare_parameter<std::string>("calib", "");
  files.features_config = declare_parameter<std::string>("features_config", "");
  files.pipeline_config = declare_parameter<std::string>("pipeline_config", "");
  files.runtime_config = declare_parameter<std::string>("runtime_config", "");
  files.baseline_config = declare_parameter<std::string>("baseline_config", "");
  files.store = declare_parameter<std::string>("store", "");
  files.terrain = declare_parameter<std::string>("terrain", "");
  files.material_map = declare_parameter<std::string>("material_map", "");
  files.model = declare_parameter<std::string>("model", files.model);
  files.terrain_forest = declare_parameter<std::string>("terrain_forest", "");
  files.level_forest = declare_parameter<std::string>("level_forest", "");
  files.terrain_config = declare_parameter<std::string>("terrain_config", "");
  files.cloud_sensor = declare_parameter<std::string>("cloud_sensor", "");
  tread::ClassifierSessionOptions session_options;
  session_options.grid_rate_hz = declare_parameter<double>("grid_rate_hz", session_options.grid_rate_hz);
  session_options.grid_on_new_obstacle =
      declare_parameter<bool>("grid_on_new_obstacle", session_options.grid_on_new_obstacle);
  session_options.grid_event_rate_hz =
      declare_parameter<double>("grid_event_rate_hz", session_options.grid_event_rate_hz);
  session_options.frame_id = declare_parameter<std::string>("odom_frame", session_options.frame_id);
  const auto scan_topic = declare_parameter<std::string>("scan_topic", "scan");
  const auto imu_topic = declare_parameter<std::string>("imu_topic", "imu");
  const auto odom_topic = declare_parameter<std::string>("odom_topic", "odom");
  const auto points_topic = declare_parameter<std::string>("points_topic", "points");
  const auto grid_topic = declare_parameter<std::string>("grid_topic", "tread/grid");
  const auto cloud_topic = declare_parameter<std::string>("cloud_topic", "tread/classified_points");
  const auto map_dir = declare_parameter<std::string>("map_dir", "tread_maps");

  auto setup = tread::makeClassifier(
      files, [this](const std::string& w) { RCLCPP_WARN(get_logger(), "%s", w.c_str()); });
  if (!setup) throw std::runtime_error(setup.status().message());
  setup_ = std::move(*setup);
  // Most problem kinds are said once per run by the pipeline: each is logged as it comes. Only a repeated
  // stamp recurs, scan after scan; its own limiter keeps it from hiding the others.
  setup_.classifier->setProblemCallback([this](const tread::PipelineProblem& p) {
    if (p.kind != tread::PipelineProblem::Kind::RepeatedStamp)
      RCLCPP_WARN(get_logger(), "%s", p.message.c_str());
    else if (repeated_stamp_log_.due())
      RCLCPP_WARN(get_logger(), "%s%s", p.message.c_str(),
                  repeated_stamp_log_.suppressedText("repeated stamps").c_str());
  });
  auto session = tread::ClassifierSession::create(*setup_.classifier, session_options);
  if (!session) throw std::runtime_error("grid_rate_hz / odom_frame: " + session.status().message());
  session_ = std::move(*session);
  // A mixed-sensor robot: the 3D clouds feed the obstacle detector and, with a terrain forest, build the
  // terrain-class map that picks each beam's boundary.
  if (setup_.terrain_input) session_->setTerrainInput(setup_.terrain_input);
  // Health while driving (svdd): footprint beams labelled obstacle, per material; an alarm says retrain.
  if (setup_.material_source) {
    tread::FootprintHealthParams health;
    health.footprint.footprint = setup_.robot.footprint;
    session_->enableHealth(health, setup_.material_source, [this](const tread::HealthAlarm& a) {
      RCLCPP_WARN(get_logger(),
                  "%.1f %% of the recent footprint beams on '%s' were labelled obstacle: the terrain no "
                  "longer matches its boundary; collect and retrain it",
                  100.0 * a.recent_rate,
                  setup_.material_source->names()[static_cast<size_t>(a.material)].c_str());
    });
  }

  // The grid: reliable and transient-local, so a planner or RViz that starts later gets the latest one.
  grid_pub_ =
      create_publisher<nav_msgs::msg::OccupancyGrid>(grid_topic, rclcpp::QoS(1).reliable().transient_local());
  // The labelled cloud: reliable (RViz's default subscription), shallow: a late cloud is worth nothing.
  cloud_pub_ = create_publisher<sensor_msgs::msg::PointCloud2>(cloud_topic, rclcpp::QoS(5).reliable());
  session_->setCloudCallback([this](const tread::PointCloud2Message& m) {
    sensor_msgs::msg::PointCloud2 msg;
    toRos(m, msg);
    cloud_pub_->publish(msg);
    return tread::Status::ok();
  });
  session_->setGridCallback([this](const tread::OccupancyGridMessage& m) {
    nav_msgs::msg::OccupancyGrid msg;
    toRos(m, msg);
    grid_pub_->publish(msg);
    return tread::Status::ok();
  });

  // Inputs: sensor-data QoS (best effort), what lidar, IMU and odometry drivers publish. One thread runs
  // every callback, and a scan with its grid update (or a 3D cloud, or save_map) takes milliseconds: the
  // fast IMU and odometry streams get a deeper queue than the sensor-data default of 5, so that they are
  // not dropped meanwhile (200 Hz fills 5 slots in 25 ms).
  const rclcpp::SensorDataQoS scan_qos;
  const rclcpp::QoS fast_qos = rclcpp::SensorDataQoS().keep_last(kFastQueueDepth);
  scan_sub_ = create_subscription<sensor_msgs::msg::LaserScan>(
      scan_topic, scan_qos, [this](sensor_msgs::msg::LaserScan::ConstSharedPtr msg) {
        if (tread::Status s = session_->onScan(laserScanFromRos(*msg), now().nanoseconds()); !s)
          if (scan_error_log_.due())
            RCLCPP_ERROR(get_logger(), "%s: %s%s", scan_sub_->get_topic_name(), s.message().c_str(),
                         scan_error_log_.suppressedText("scan errors").c_str());
      });
  imu_sub_ = create_subscription<sensor_msgs::msg::Imu>(
      imu_topic, fast_qos, [this](sensor_msgs::msg::Imu::ConstSharedPtr msg) {
        session_->onImu(imuFromRos(*msg), now().nanoseconds());
      });
  odom_sub_ = create_subscription<nav_msgs::msg::Odometry>(
      odom_topic, fast_qos,
      [this, frame = session_options.frame_id](nav_msgs::msg::Odometry::ConstSharedPtr msg) {
        // The grid and the cloud are published in odom_frame, placed by these poses: a different frame
        // would put them in the wrong place in RViz and the planner without a word.
        if (!odom_frame_checked_ && !msg->header.frame_id.empty()) {
          odom_frame_checked_ = true;
          if (msg->header.frame_id != frame)
            RCLCPP_WARN(get_logger(),
                        "%s is in frame '%s' but odom_frame is '%s': the grid and the cloud are published "
                        "in '%s'; set odom_frame to the odometry's frame",
                        odom_sub_->get_topic_name(), msg->header.frame_id.c_str(), frame.c_str(),
                        frame.c_str());
        }
        session_->onOdometry(odometryFromRos(*msg), now().nanoseconds());
      });
  // The 3D clouds only when a cloud sensor is configured: otherwise the session would only count them, and
  // each cloud of a busy topic would still be copied on the callback thread.
  if (setup_.terrain_input)
    points_sub_ = create_subscription<sensor_msgs::msg::PointCloud2>(
        points_topic, scan_qos, [this](sensor_msgs::msg::PointCloud2::ConstSharedPtr msg) {
          session_->onPointCloud(pointCloudFromRos(*msg), now().nanoseconds());
        });
  // The drive's final map on request: map_dir/map_<stamp ns>/{map.pgm, map.yaml, overview.png}, written
  // whole or not at all. Same callback group as the subscriptions, so it never runs during a scan.
  save_map_srv_ = create_service<std_srvs::srv::Trigger>(
      "~/save_map", [this, map_dir](const std::shared_ptr<std_srvs::srv::Trigger::Request>,
                                    std::shared_ptr<std_srvs::srv::Trigger::Response> response) {
        std::error_code ec;
        std::filesystem::create_directories(map_dir, ec);
        const std::string folder = map_dir + "/map_" + std::to_string(now().nanoseconds());
        const tread::Status s =
            ec ? tread::Status::badInput(map_dir + ": " + ec.message()) : session_->saveMap(folder);
        response->success = s.isOk();
        response->message = s.isOk() ? folder : s.message();
        if (!s.isOk()) RCLCPP_WARN(get_logger(), "save_map: %s", s.message().c_str());
      });
  RCLCPP_INFO(get_logger(), "tread %s on robot '%s', sensor '%s': %s -> %s, %s", files.method.c_str(),
              setup_.robot.name.c_str(), setup_.sensor.id().c_str(), scan_sub_->get_topic_name(),
              grid_pub_->get_topic_name(), cloud_pub_->get_topic_name());
}

TreadNode::~TreadNode() {
  const tread::ClassifierSessionStats& st = session_->stats();
  RCLCPP_INFO(
      get_logger(),
      "%ld scans, %ld IMU, %ld odometry, %ld point clouds in; %ld clouds, %ld grids out (refused scans are "
      "among the faults)",
      static_cast<long>(st.scans), static_cast<long>(st.imu), static_cast<long>(st.odometry),
      static_cast<long>(st.point_clouds), static_cast<long>(st.clouds), static_cast<long>(st.grids));
  // The same lines `tread classify` prints: only the kinds of fault that occurred.
  if (const std::string faults = tread::pipelineFaultsText(setup_.classifier->pipeline().stats());
      !faults.empty())
    RCLCPP_INFO(get_logger(), "faults:\n%s", faults.c_str());
  if (const tread::FootprintHealth* h = session_->health())
    for (size_t m = 0; m < h->byMaterial().size(); ++m)
      if (h->byMaterial()[m].footprint_beams > 0)
        RCLCPP_INFO(get_logger(), "health '%s': %ld of %ld footprint beams labelled obstacle",
                    setup_.material_source->names()[m].c_str(),
                    static_cast<long>(h->byMaterial()[m].false_alarms),
                    static_cast<long>(h->byMaterial()[m].footprint_beams));
  if (const tread::TerrainCloudInput* t = session_->terrainInput()) {
    const tread::TerrainCloudStats& ts = t->stats();
    RCLCPP_INFO(
        get_logger(),
        "3D: %ld clouds placed, %ld into the terrain-class map%s; dropped: %ld worker busy, %ld without "
        "odometry, %ld unreadable; %ld 3D obstacle points into the grid",
        static_cast<long>(ts.placed), static_cast<long>(ts.submitted),
        t->mapper() ? "" : " (no terrain forest)", static_cast<long>(ts.busy), static_cast<long>(ts.no_pose),
        static_cast<long>(ts.bad), static_cast<long>(ts.obstacle_points));
  }
}

}  // namespace tread_ros

// A component as well (rclcpp_components): a container loads it as `tread_ros::TreadNode` with the
// container's NodeOptions, so that the node can share a process (and intra-process messages) with the
// lidar driver; `tread_node` is the same class in its own process.
RCLCPP_COMPONENTS_REGISTER_NODE(tread_ros::TreadNode)
