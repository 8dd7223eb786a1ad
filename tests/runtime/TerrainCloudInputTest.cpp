// The 3D lidar path of a mixed-sensor robot: clouds placed by the 2D pipeline's odometry feed the
// terrain-class map, and the map picks each 2D beam's boundary (runtime issue, material source 3; terrain
// issue, "2D integration").
#include "tread/runtime/TerrainCloudInput.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "../terrain/TerrainTestData.hpp"
#include "SessionReplay.hpp"
#include "TestData.hpp"
#include "tread/io/Bag.hpp"
#include "tread/io/PredictionsFile.hpp"
#include "tread/io/SensorLog.hpp"
#include "tread/runtime/ClassifierSession.hpp"
#include "tread/runtime/ClassifierSetup.hpp"
#include "tread/runtime/SvddBeamClassifier.hpp"
#include "tread/terrain/PointCloudPoints.hpp"
#include "tread/terrain/TraversabilityTraining.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;
using test::q;

constexpr uint8_t kCloudFloat32 = 7;  // sensor_msgs/PointField FLOAT32
constexpr double kLidarHeight = 1.0;  // the 3D lidar above the base frame [m]

/// Ground around a 3D lidar at (x, y, yaw) in the odometry frame, kLidarHeight above it, as a PointCloud2 in
/// the sensor frame: a 0.05 m lattice within 4 m; where the odometry-frame x is below `grass_from` a smooth dark
/// street, beyond it bright uneven grass (2 cm bumps, remission 0.7-0.9), so that every feature of the forest
/// tells them apart.
PointCloud2Message groundCloud(int64_t stamp_ns, double x, double y, double yaw, double grass_from) {
  std::vector<float> xyzi;
  const double c = std::cos(yaw), s = std::sin(yaw);
  for (double u = -4.0; u <= 4.0; u += 0.05)
    for (double v = -4.0; v <= 4.0; v += 0.05) {
      if (u * u + v * v > 16.0) continue;
      const double wx = x + c * u - s * v, wy = y + s * u + c * v;
      const bool grass = wx >= grass_from;
      const double bump = grass ? 0.02 * std::sin(23.0 * wx) * std::cos(19.0 * wy) : 0.0;
      const double remission = grass ? 0.8 + 0.1 * std::sin(31.0 * wx + 7.0 * wy) : 0.2;
      xyzi.insert(xyzi.end(), {static_cast<float>(u), static_cast<float>(v),
                               static_cast<float>(-kLidarHeight + bump), static_cast<float>(remission)});
    }
  PointCloud2Message m;
  m.stamp_ns = stamp_ns;
  m.frame_id = "velodyne";
  m.height = 1;
  m.width = static_cast<uint32_t>(xyzi.size() / 4);
  m.fields = {{"x", 0, kCloudFloat32, 1},
              {"y", 4, kCloudFloat32, 1},
              {"z", 8, kCloudFloat32, 1},
              {"intensity", 12, kCloudFloat32, 1}};
  m.point_step = 16;
  m.row_step = m.point_step * m.width;
  m.data.resize(m.row_step);
  std::memcpy(m.data.data(), xyzi.data(), m.data.size());  // little-endian host, as the messages say
  m.is_dense = true;
  return m;
}

/// A forest trained as `tread terrain3d train` trains one: the cell features of labelled clouds (one all
/// street, one all grass), each cell labelled with its cloud's class.
TerrainForest streetGrassForest() {
  std::vector<ForestSample> samples;
  for (const TerrainClass cls : {TerrainClass::Street, TerrainClass::Grass}) {
    TerrainMapper mapper(ClassMapParams{}, nullptr);
    auto points = pointsFromPointCloud2(groundCloud(0, 0.0, 0.0, 0.0, cls == TerrainClass::Grass ? -1e9 : 1e9));
    EXPECT_TRUE(points) << points.status().message();
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation().z() = kLidarHeight;
    mapper.addScan(*points, pose, 0.0);
    for (const CellFeature& f : mapper.lastFeatures()) samples.push_back({f.f, cls});
  }
  auto forest = TerrainForest::train(samples);
  EXPECT_TRUE(forest) << forest.status().message();
  return std::move(*forest);
}

double yawOf(const OdometryMessage& o) {
  const auto& qt = o.orientation;  // x, y, z, w
  return std::atan2(2.0 * (qt[3] * qt[2] + qt[0] * qt[1]), 1.0 - 2.0 * (qt[1] * qt[1] + qt[2] * qt[2]));
}

TEST(TerrainCloudInput, CountsCloudsWithoutPoseAndCloudsItCannotRead) {
  const TerrainForest forest = streetGrassForest();
  auto mapper = std::make_shared<TerrainMapperThread>(ClassMapParams{}, forest);
  TerrainCloudInput input(mapper, MountPose{0.0, 0.0, kLidarHeight, 0.0, 0.0, 0.0});
  PoseTrack odometry;
  input.onCloud(groundCloud(1'000'000'000, 0, 0, 0, 1e9), 0, odometry);
  EXPECT_EQ(input.stats().no_pose, 1) << "no odometry yet";
  odometry.add({1'000'000'000, 0.0, 0.0, 0.0});
  odometry.add({2'000'000'000, 1.0, 0.0, 0.0});
  PointCloud2Message broken = groundCloud(1'500'000'000, 0.5, 0, 0, 1e9);
  broken.fields.pop_back();
  broken.fields.pop_back();  // no z
  input.onCloud(broken, 0, odometry);
  EXPECT_EQ(input.stats().bad, 1);
  // Stamp 0: the receive time stands in; the pose is interpolated there (x = 0.5).
  input.onCloud(groundCloud(0, 0.5, 0, 0, 2.0), 1'500'000'000, odometry);
  EXPECT_EQ(input.stats().submitted, 1);
  mapper->drain();
  auto map = mapper->map();
  ASSERT_NE(map, nullptr);
  // Placed by the pose: the cloud's local origin is odometry x = 0.5, the bright half starts at x = 2.
  EXPECT_EQ(map->classAt(0.5 - 3.0, 0.0), TerrainClass::Street);
  EXPECT_EQ(map->classAt(3.5, 0.0), TerrainClass::Grass);
  EXPECT_THROW(TerrainCloudInput(nullptr, MountPose{}), std::invalid_argument);
}

/// A PointCloud2 of dataset points as a Velodyne driver publishes them: x, y, z, intensity FLOAT32, ring UINT16.
PointCloud2Message ringCloud(const std::vector<DatasetPoint>& points, int64_t stamp_ns) {
  constexpr uint8_t kUint16 = 4;
  PointCloud2Message m;
  m.stamp_ns = stamp_ns;
  m.frame_id = "velodyne";
  m.height = 1;
  m.width = static_cast<uint32_t>(points.size());
  m.fields = {{"x", 0, kCloudFloat32, 1},
              {"y", 4, kCloudFloat32, 1},
              {"z", 8, kCloudFloat32, 1},
              {"intensity", 12, kCloudFloat32, 1},
              {"ring", 16, kUint16, 1}};
  m.point_step = 18;
  m.row_step = m.point_step * m.width;
  m.data.resize(m.row_step);
  for (size_t i = 0; i < points.size(); ++i) {
    uint8_t* at = m.data.data() + i * m.point_step;
    std::memcpy(at, points[i].xyz.data(), 12);
    std::memcpy(at + 12, &points[i].intensity, 4);
    const auto ring = static_cast<uint16_t>(points[i].ring);
    std::memcpy(at + 16, &ring, 2);
  }
  m.is_dense = true;
  return m;
}

/// The obstacle points of one synthetic VLP-16 turn (0.7 m above a flat floor, a 0.3 m box whose face lies 3 m
/// ahead of the levelled sensor, |y| < 1) seen from a mount and a robot pose; the turn is tilted into the
/// sensor frame by the mount's roll and pitch, as a tilted lidar would see it.
std::vector<Eigen::Vector2d> syntheticBoxObstacles(const MountPose& mount, const PlanarPose& robot,
                                                   TerrainCloudStats* stats = nullptr) {
  const TerrainForest forest = streetGrassForest();
  auto mapper = std::make_shared<TerrainMapperThread>(ClassMapParams{}, forest);
  const TerrainParams params = test::syntheticTurnParams();
  TerrainCloudInput input(mapper, mount, &params, TerrainThresholds{});
  EXPECT_TRUE(input.hasDetector());
  std::vector<DatasetPoint> turn = test::syntheticTurn(test::SyntheticBoxes::Ahead);
  const Eigen::Matrix3f to_sensor = Attitude{mount.roll, mount.pitch}.rotation().transpose().cast<float>();
  for (DatasetPoint& p : turn) p.xyz = to_sensor * p.xyz;
  PoseTrack odometry;
  odometry.add({1'000'000'000, robot.x, robot.y, robot.yaw});
  odometry.add({2'000'000'000, robot.x, robot.y, robot.yaw});
  std::vector<Eigen::Vector2d> obstacles;
  EXPECT_EQ(input.onCloud(ringCloud(turn, 1'500'000'000), 0, odometry, &obstacles), 1'500'000'000);
  EXPECT_EQ(input.stats().obstacle_points, static_cast<int64_t>(obstacles.size()));
  if (stats) *stats = input.stats();
  return obstacles;
}

TEST(TerrainCloudInput, TheObstacleDetectorPlacesA3dObstacleInTheOdometryFrame) {
  // A level mount on a robot at (10, 5) facing +y, and a mount turned to +y (and pitched 0.1 rad down) on a
  // robot facing +x: both see the box at y = 8 .. 8.5, |x - 10| < 1 in the odometry frame.
  const double quarter = std::numbers::pi / 2;
  for (const auto& [mount, robot] :
       {std::pair{MountPose{0.0, 0.0, 0.7, 0.0, 0.0, 0.0}, PlanarPose{0, 10.0, 5.0, quarter}},
        std::pair{MountPose{0.0, 0.0, 0.7, 0.0, 0.1, quarter}, PlanarPose{0, 10.0, 5.0, 0.0}}}) {
    const std::vector<Eigen::Vector2d> obstacles = syntheticBoxObstacles(mount, robot);
    ASSERT_GT(obstacles.size(), 20u) << "mount pitch " << mount.pitch;
    for (const Eigen::Vector2d& p : obstacles) {
      // The detector's 0.1 m cells around the face: the floor points in front of it share their cells.
      EXPECT_NEAR(p.y(), 8.1, 0.35) << p.transpose() << ", mount pitch " << mount.pitch;
      EXPECT_LT(std::abs(p.x() - 10.0), 1.15) << p.transpose() << ", mount pitch " << mount.pitch;
    }
  }
  // Without a detector, the same cloud goes to the map only.
  const TerrainForest forest = streetGrassForest();
  auto mapper = std::make_shared<TerrainMapperThread>(ClassMapParams{}, forest);
  TerrainCloudInput map_only(mapper, MountPose{0.0, 0.0, 0.7, 0.0, 0.0, 0.0});
  EXPECT_FALSE(map_only.hasDetector());
  PoseTrack odometry;
  odometry.add({1'000'000'000, 10.0, 5.0, 0.0});
  std::vector<Eigen::Vector2d> obstacles{{1.0, 1.0}};
  map_only.onCloud(ringCloud(test::syntheticTurn(test::SyntheticBoxes::Ahead), 1'000'000'000), 0, odometry,
                   &obstacles);
  EXPECT_TRUE(obstacles.empty());
  EXPECT_EQ(map_only.stats().submitted, 1);
}

/// A level forest learnt from one synthetic turn (test::syntheticTurn, the box 3 m ahead obstacle, the floor
/// whose 0.6 m block holds the box risky, as the derived rule's "ground near an obstacle", the rest safe).
/// @param risky_truth receives the turn's risky-labelled points.
TraversabilityForest boxLevelForest(const TerrainParams& params, size_t& risky_truth) {
  const std::vector<DatasetPoint> turn = test::syntheticTurn(test::SyntheticBoxes::Ahead);
  TraversabilityParams fp;
  fp.ground = params.ground;
  TraversabilityFeatureExtractor extractor(fp);
  TraversabilityFeatures features;
  EXPECT_TRUE(extractor.compute(turn, Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, 0.7)), nullptr, {}, 0,
                                features));
  std::vector<TraversabilityLevel> labels(turn.size(), TraversabilityLevel::Safe);
  risky_truth = 0;
  for (size_t i = 0; i < turn.size(); ++i) {
    const bool face = std::abs(turn[i].xyz.x() - 3.0f) < 1e-3f && turn[i].xyz.z() > -0.65f;
    if (face) {
      labels[i] = TraversabilityLevel::Obstacle;
    } else if (features.valid[i] && features.row(i)[1] > 0.1f) {  // block_step: the box is within 0.3 m
      labels[i] = TraversabilityLevel::Risky;
      ++risky_truth;
    }
  }
  TraversabilityTrainingSet set;
  appendTrainingPoints(features, labels, std::vector<uint8_t>(turn.size(), 1), set);
  ForestParams forest_params;
  forest_params.min_sample_count = 2;
  auto levels = TraversabilityForest::train(set.rows, 0, set.labels, forest_params);
  EXPECT_TRUE(levels) << levels.status().message();
  return levels ? std::move(*levels) : TraversabilityForest{};
}

TEST(TerrainCloudInput, TheLevelForestsRiskyPointsGoToTheGridAsRiskyLooks) {
  // The same turn through the input: the risky points are the floor around the box's foot, and they enter a
  // grid as risky cells. In-sample: this checks the path, not the forest.
  const TerrainParams params = test::syntheticTurnParams();
  const MountPose mount{0.0, 0.0, 0.7, 0.0, 0.0, 0.0};
  const std::vector<DatasetPoint> turn = test::syntheticTurn(test::SyntheticBoxes::Ahead);
  size_t risky_truth = 0;
  auto shared = std::make_shared<const TraversabilityForest>(boxLevelForest(params, risky_truth));
  ASSERT_GT(risky_truth, 10u);
  TerrainCloudInput input(nullptr, mount, &params, TerrainThresholds{}, shared);
  EXPECT_TRUE(input.hasLevelForest());
  PoseTrack odometry;
  odometry.add({1'000'000'000, 0.0, 0.0, 0.0});
  odometry.add({2'000'000'000, 0.0, 0.0, 0.0});
  std::vector<Eigen::Vector2d> obstacles, risky;
  input.onCloud(ringCloud(turn, 1'500'000'000), 0, odometry, &obstacles, &risky);
  EXPECT_GT(risky.size(), risky_truth / 2);
  EXPECT_GT(obstacles.size(), 20u);
  EXPECT_EQ(input.stats().risky_points, static_cast<int64_t>(risky.size()));
  for (const Eigen::Vector2d& p : risky) {
    EXPECT_NEAR(p.x(), 3.0, 0.45) << p.transpose();  // around the box's foot
    EXPECT_LT(std::abs(p.y()), 1.45) << p.transpose();
  }
  // Into a grid, as Classifier::onCloudLevels adds them: risky cells around the box.
  ObstacleGrid grid;
  ASSERT_FALSE(risky.empty());
  grid.addCloudObstacles(1'500'000'000, obstacles);
  grid.addCloudRisky(1'500'000'000, risky);
  int risky_cells = 0;
  for (const Eigen::Vector2d& p : risky)
    risky_cells += grid.valueAt(p.x(), p.y(), 1'500'000'000) == grid.params().risky_value;
  EXPECT_GT(risky_cells, 0);
  // Without a level forest nothing is risky (the output is cleared, the count stays 0); a level forest needs
  // the detector.
  TerrainCloudInput plain(nullptr, mount, &params, TerrainThresholds{});
  EXPECT_FALSE(plain.hasLevelForest());
  plain.onCloud(ringCloud(turn, 1'500'000'000), 0, odometry, &obstacles, &risky);
  EXPECT_TRUE(risky.empty());
  EXPECT_EQ(plain.stats().risky_points, 0);
  EXPECT_FALSE(obstacles.empty());
  EXPECT_THROW(TerrainCloudInput(nullptr, mount, nullptr, TerrainThresholds{}, shared), std::invalid_argument);
  // A level forest that takes camera probabilities has no input on a robot.
  const size_t cols = traversabilityFeatureNames(1).size();
  std::vector<float> rows;
  std::vector<TraversabilityLevel> camera_labels;
  for (int i = 0; i < 300; ++i) {
    for (size_t c = 0; c < cols; ++c) rows.push_back(static_cast<float>(i % 3) + 0.01f * static_cast<float>(c));
    camera_labels.push_back(static_cast<TraversabilityLevel>(i % 3));
  }
  auto camera = TraversabilityForest::train(rows, 1, camera_labels);
  ASSERT_TRUE(camera) << camera.status().message();
  auto camera_shared = std::make_shared<const TraversabilityForest>(std::move(*camera));
  EXPECT_THROW(TerrainCloudInput(nullptr, mount, &params, TerrainThresholds{}, camera_shared),
               std::invalid_argument);
}

/// The hall robot with a 3D lidar entry (a name and a mount only), its sensor file made absolute.
fs::path mixedSensorRobot(const test::TempDir& dir) {
  std::ifstream in(test::sourceDir() / "data/robots/tetra_ds.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::string key = "sensor: ../sensors/";
  text.replace(text.find(key), key.size(), "sensor: " + (test::sourceDir() / "data/sensors").string() + "/");
  text += "  - name: velodyne\n    mount: {x: 0.0, y: 0.0, z: " + std::to_string(kLidarHeight) + "}\n";
  const fs::path p = dir / "mixed_robot.yaml";
  std::ofstream(p) << text;
  return p;
}

/// The simulated bag with a 3D lidar's clouds added on /points: after every odometry message 0.2 s apart, the
/// ground as groundCloud() makes it around that pose (1 ns later, so it sorts after its odometry).
/// @return the odometry-frame x where grass begins: 2 m ahead of the start (the hall's first leg runs along +x).
double writeMixedBag(const fs::path& in, const fs::path& out) {
  auto reader = BagReader::open(in.string());
  EXPECT_TRUE(reader) << reader.status().message();
  auto writer = BagWriter::create(out.string(), BagStorage::Sqlite3);
  EXPECT_TRUE(writer) << writer.status().message();
  if (!reader || !writer) return 0.0;
  std::string odom_topic;
  for (BagTopic t : (*reader)->topics()) {
    if (t.type == ros_types::kOdometry) odom_topic = t.name;
    t.message_count = 0;
    EXPECT_TRUE((*writer)->addTopic(t));
  }
  BagTopic points;
  points.name = "/points";
  points.type = ros_types::kPointCloud2;
  EXPECT_TRUE((*writer)->addTopic(points));
  std::optional<double> grass_from;
  int64_t last_cloud_ns = 0;
  BagMessage msg;
  for (;;) {
    auto more = (*reader)->next(msg);
    EXPECT_TRUE(more) << more.status().message();
    if (!more || !*more) break;
    EXPECT_TRUE((*writer)->write(msg));
    if (msg.topic != odom_topic) continue;
    auto odom = decodeOdometry(msg.data);
    EXPECT_TRUE(odom) << odom.status().message();
    if (!grass_from) grass_from = odom->position[0] + 2.0;
    if (odom->stamp_ns - last_cloud_ns < 200'000'000) continue;
    last_cloud_ns = odom->stamp_ns;
    const PointCloud2Message cloud =
        groundCloud(odom->stamp_ns, odom->position[0], odom->position[1], yawOf(*odom), *grass_from);
    EXPECT_TRUE((*writer)->write(BagMessage{"/points", msg.log_time_ns + 1, encodePointCloud2(cloud)}));
  }
  EXPECT_TRUE((*writer)->close());
  return grass_from.value_or(0.0);
}

/// The files of an svdd run on the terrain-class map with one boundary in the store: `terrain`, trained on
/// dir/train's footprint beams; the street / grass forest; the robot's 3D entry `velodyne`.
void oneBoundaryRun(const test::TempDir& dir, const fs::path& robot, const std::string& terrain, int subsample,
                    ClassifierFiles& files) {
  auto collect = test::runTread("collect --bag " + q(dir / "train") + " --robot " + q(robot) + " --terrain " +
                                terrain + " --out " + q(dir / "s.smp"));
  ASSERT_EQ(collect.exit_code, 0) << collect.err;
  auto train = test::runTread("train --samples " + q(dir / "s.smp") + " --robot " + q(robot) + " --terrain " +
                              terrain + " --store " + q(dir / "store") + " --subsample " + std::to_string(subsample));
  ASSERT_EQ(train.exit_code, 0) << train.err;
  ASSERT_TRUE(streetGrassForest().save((dir / "forest.yml").string()));
  files.robot = robot.string();
  files.store = (dir / "store").string();
  files.terrain_forest = (dir / "forest.yml").string();
  files.cloud_sensor = "velodyne";
}

TEST(TerrainCloudInput, AMixedSensorRunPicksEachBeamsBoundaryByTheTerrainClassUnderIt) {
  test::TempDir dir;
  const fs::path robot = mixedSensorRobot(dir);
  for (const auto& [seed, bag] : {std::pair{"4", "train"}, {"12", "test"}}) {
    auto sim = test::runTread("simulate --scene " + q(test::shortHallScene(dir.path(), 10.0)) + " --seed " +
                              seed + " --out " + q(dir / bag));
    ASSERT_EQ(sim.exit_code, 0) << sim.err;
  }
  const double grass_from = writeMixedBag(dir / "test", dir / "mixed");
  // Only street has a boundary: the hall's floor, trained under the class name.
  ClassifierFiles files;
  oneBoundaryRun(dir, robot, "street", 2000, files);
  if (HasFatalFailure()) return;

  // The node's path: the mixed bag's messages in order through a session, the worker drained after each cloud
  // (as `classify` does, so the test does not depend on the machine's speed).
  std::vector<std::string> warnings;
  auto setup = makeClassifier(files, [&](const std::string& w) { warnings.push_back(w); });
  ASSERT_TRUE(setup) << setup.status().message();
  ASSERT_NE(setup->terrain_input, nullptr);
  setup->terrain_input->setSynchronous(true);
  auto session = ClassifierSession::create(*setup->classifier);
  ASSERT_TRUE(session);
  (*session)->setTerrainInput(setup->terrain_input);

  // Each classified beam with a hit point: its odometry-frame x and the material and level it got; and each
  // scan's labels and levels, for the comparison with `classify`.
  struct Beam {
    double x;
    int material;
    bool at_least_risky;
  };
  std::vector<Beam> beams;
  std::map<int64_t, std::pair<std::vector<uint8_t>, std::vector<uint8_t>>> by_scan;
  setup->classifier->setResultCallback([&](const ScanResult& scan, const BeamDecisions& d) {
    by_scan[scan.stamp_ns] = {d.label, d.level};
    if (setup->terrain_input->stats().submitted == 0) return;  // before the first cloud: no map at all
    for (size_t b = 0; b < d.label.size(); ++b)
      if (scan.point_odom[b].allFinite() && d.label[b] != labelCode(PredictedLabel::Unknown))
        beams.push_back({scan.point_odom[b].x(), d.material[b], d.at_least_risky[b] != 0});
  });
  SensorLogTopics topics;
  topics.cloud = "/points";
  int clouds = 0;
  test::replayThroughSession(dir / "mixed", **session, topics,
                             [&](const SensorLogEvent& ev) { clouds += ev.kind == SensorLogEvent::Kind::Cloud; });
  const TerrainCloudStats& st = setup->terrain_input->stats();
  EXPECT_GT(clouds, 40);
  EXPECT_EQ((*session)->stats().point_clouds, clouds);
  EXPECT_EQ(st.submitted, clouds) << "every cloud had a pose and was read";
  EXPECT_EQ(st.no_pose + st.bad + st.busy, 0);

  // Beams well inside each half: street beams get street's own boundary; grass has none, so grass beams get
  // the tightest stored one (street's) but are at least risky, and the run says so once. A hit point in a
  // cell the map has not classified (beyond the clouds' 4 m, a cell with too few points) has no material and
  // is at least risky too.
  struct Tally {
    int beams = 0, with_material = 0, right = 0, unknown_not_risky = 0;
  };
  Tally street, grass;
  for (const Beam& b : beams) {
    const bool in_street = b.x < grass_from - 0.3, in_grass = b.x > grass_from + 0.3;
    if (!in_street && !in_grass) continue;
    Tally& t = in_street ? street : grass;
    ++t.beams;
    if (b.material < 0) {
      t.unknown_not_risky += !b.at_least_risky;
      continue;
    }
    ++t.with_material;
    t.right += in_street ? (b.material == 0 && !b.at_least_risky) : (b.material == 1 && b.at_least_risky);
  }
  std::printf("street: %d beams, %d with a material, %d right; grass: %d beams, %d with a material, %d right\n",
              street.beams, street.with_material, street.right, grass.beams, grass.with_material, grass.right);
  for (const Tally* t : {&street, &grass}) {
    ASSERT_GT(t->beams, 1000);
    EXPECT_GE(t->with_material, 0.95 * t->beams);
    EXPECT_GE(t->right, 0.99 * t->with_material);
    EXPECT_EQ(t->unknown_not_risky, 0);
  }
  auto* svdd = dynamic_cast<SvddBeamClassifier*>(&setup->classifier->beamClassifier());
  ASSERT_NE(svdd, nullptr);
  EXPECT_GT(svdd->borrowedBeams()[1], 0) << "grass borrowed street's boundary";
  int grass_warnings = 0;
  for (const auto& w : warnings) grass_warnings += w.find("'grass'") != std::string::npos;
  EXPECT_EQ(grass_warnings, 1);

  // `tread classify` on the same bag labels and levels every beam as the node's session did.
  auto classify = test::runTread("classify --method svdd --bag " + q(dir / "mixed") + " --robot " + q(robot) +
                                 " --store " + q(dir / "store") + " --terrain-forest " + q(dir / "forest.yml") +
                                 " --cloud-sensor velodyne --out " + q(dir / "p.tbt"));
  ASSERT_EQ(classify.exit_code, 0) << classify.err;
  EXPECT_NE(classify.out.find("terrain: " + std::to_string(clouds) + " clouds into the terrain-class map"),
            std::string::npos)
      << classify.out;
  EXPECT_NE(classify.err.find("grass): they were scored with the tightest stored boundary ('street')"),
            std::string::npos)
      << classify.err;
  // With a level forest (no camera channel) the clouds' risky points reach the grid; the beams' labels do not
  // change. A level forest without the terrain forest is refused.
  size_t risky_truth = 0;
  ASSERT_TRUE(boxLevelForest(test::syntheticTurnParams(), risky_truth).save((dir / "levels.trf").string()));
  auto with_levels = test::runTread("classify --method svdd --bag " + q(dir / "mixed") + " --robot " + q(robot) +
                                    " --store " + q(dir / "store") + " --terrain-forest " + q(dir / "forest.yml") +
                                    " --level-forest " + q(dir / "levels.trf") + " --cloud-sensor velodyne --out " +
                                    q(dir / "p_levels.tbt"));
  ASSERT_EQ(with_levels.exit_code, 0) << with_levels.err;
  EXPECT_NE(with_levels.out.find("risky (level forest)"), std::string::npos) << with_levels.out;
  std::printf("%s", with_levels.out.c_str());
  auto missing = test::runTread("classify --method svdd --bag " + q(dir / "mixed") + " --robot " + q(robot) +
                                " --store " + q(dir / "store") + " --terrain-forest " + q(dir / "forest.yml") +
                                " --level-forest " + q(dir / "none.trf") + " --cloud-sensor velodyne --out " +
                                q(dir / "p_none.tbt"));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("none.trf"), std::string::npos) << missing.err;
  auto pred = readPredictions((dir / "p.tbt").string());
  ASSERT_TRUE(pred) << pred.status().message();
  auto pred_levels = readPredictions((dir / "p_levels.tbt").string());
  ASSERT_TRUE(pred_levels) << pred_levels.status().message();
  ASSERT_EQ(pred_levels->scans.size(), pred->scans.size());
  for (size_t k = 0; k < pred->scans.size(); ++k) EXPECT_EQ(pred_levels->scans[k].label, pred->scans[k].label);
  EXPECT_EQ(pred_levels->meta.at("level_forest"), (dir / "levels.trf").string());
  ASSERT_EQ(pred->scans.size(), by_scan.size());
  for (const PredictionScan& p : pred->scans) {
    const auto it = by_scan.find(p.stamp_ns);
    ASSERT_NE(it, by_scan.end()) << p.stamp_ns;
    EXPECT_EQ(p.label, it->second.first) << "scan " << p.stamp_ns;
    EXPECT_EQ(p.level, it->second.second) << "scan " << p.stamp_ns;
  }
  // Without the cloud topic in the bag: exit 2, naming the bag and the topic.
  auto no_topic = test::runTread("classify --method svdd --bag " + q(dir / "test") + " --robot " + q(robot) +
                                 " --store " + q(dir / "store") + " --terrain-forest " + q(dir / "forest.yml") +
                                 " --cloud-sensor velodyne --out " + q(dir / "p2.tbt"));
  EXPECT_EQ(no_topic.exit_code, 2);
  EXPECT_NE(no_topic.err.find("/points"), std::string::npos) << no_topic.err;
  EXPECT_FALSE(fs::exists(dir / "p2.tbt"));
}

TEST(TerrainCloudInput, TheRobotNamesTheBoundaryOfEachTerrainClass) {
  test::TempDir dir;
  fs::path robot = mixedSensorRobot(dir);
  std::ofstream(robot, std::ios::app) << "terrain_materials: {street: hall_floor, other: hall_floor}\n";
  auto sim = test::runTread("simulate --scene " + q(test::shortHallScene(dir.path(), 6.0)) + " --seed 4 --out " +
                            q(dir / "train"));
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  ClassifierFiles files;
  oneBoundaryRun(dir, robot, "hall_floor", 1000, files);
  if (HasFatalFailure()) return;
  auto setup = makeClassifier(files);
  ASSERT_TRUE(setup) << setup.status().message();
  // Street and other are the hall floor's boundary; grass and dirt keep their class names and have none.
  EXPECT_EQ(setup->material_source->names(),
            (std::vector<std::string>{"hall_floor", "grass", "dirt", "hall_floor"}));
  EXPECT_EQ(setup->material_source->scanView()->names(), setup->material_source->names());
  EXPECT_EQ(setup->terrains_without_boundary, (std::vector<std::string>{"grass", "dirt"}));
  // A name that cannot name a boundary folder: exit 2 naming the robot file and the entry.
  const fs::path bad = dir / "bad_robot.yaml";
  {
    std::ifstream in(robot);
    std::stringstream ss;
    ss << in.rdbuf();
    std::string text = ss.str();
    text.replace(text.find("street: hall_floor"), 18, "street: ../floor");
    std::ofstream(bad) << text;
  }
  files.robot = bad.string();
  auto refused = makeClassifier(files);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.status().code(), StatusCode::BadInput);
  EXPECT_NE(refused.status().message().find(bad.string()), std::string::npos) << refused.status().message();
  EXPECT_NE(refused.status().message().find("terrain_materials.street"), std::string::npos)
      << refused.status().message();
}

TEST(TerrainCloudInput, TheSetupRefusesAHalfGivenTerrainPathAndAnUnknownSensorEntry) {
  test::TempDir dir;
  const fs::path robot = mixedSensorRobot(dir);
  ClassifierFiles files;
  files.robot = robot.string();
  files.store = (dir / "store").string();
  files.terrain_forest = (dir / "forest.yml").string();
  auto no_sensor = makeClassifier(files);
  ASSERT_FALSE(no_sensor);
  EXPECT_NE(no_sensor.status().message().find("cloud_sensor"), std::string::npos) << no_sensor.status().message();
  files.cloud_sensor = "lidar3d";
  auto unknown = makeClassifier(files);
  ASSERT_FALSE(unknown);
  EXPECT_NE(unknown.status().message().find("'lidar3d'"), std::string::npos) << unknown.status().message();
  files.cloud_sensor = "front_lidar";
  files.terrain = "street";
  auto two = makeClassifier(files);
  ASSERT_FALSE(two);
  EXPECT_NE(two.status().message().find("one of terrain"), std::string::npos) << two.status().message();
  const auto refused = [](const ClassifierFiles& f, const std::string& fragment) {
    auto r = makeClassifier(f);
    ASSERT_FALSE(r) << fragment;
    EXPECT_NE(r.status().message().find(fragment), std::string::npos) << r.status().message();
  };
  // A terrain.yaml without the 3D lidar's entry has nothing to configure.
  ClassifierFiles config_only = files;
  config_only.terrain_forest.clear();
  config_only.cloud_sensor.clear();
  config_only.terrain_config = "terrain.yaml";
  refused(config_only, "terrain_config: applies with cloud_sensor only");
  // The level forest reads the terrain classes: it needs the terrain forest.
  ClassifierFiles levels_only = files;
  levels_only.terrain_forest.clear();
  levels_only.level_forest = "levels.trf";
  refused(levels_only, "level_forest needs terrain_forest");
  files.terrain.clear();
  files.method = "baseline";
  files.store.clear();
  auto baseline = makeClassifier(files);
  ASSERT_FALSE(baseline);
  EXPECT_NE(baseline.status().message().find("svdd only"), std::string::npos) << baseline.status().message();
}

TEST(TerrainCloudInput, ClassifyRefusesTerrainOptionsThatDoNotFit) {
  const std::string base = "classify --out /nonexistent/p.tbt --robot r.yaml ";
  const std::pair<std::string, std::string> cases[] = {
      {"--method baseline --bag b --terrain-forest f --cloud-sensor v", "svdd only"},
      {"--method svdd --store s --bag b --terrain-forest f", "--cloud-sensor"},
      {"--method svdd --store s --bag b --terrain t --terrain-config c", "with --cloud-sensor only"},
      {"--method baseline --casia c --cloud-sensor v", "needs --bag"},
      {"--method svdd --store s --casia c --terrain-forest f --cloud-sensor v", "needs --bag"},
      {"--method svdd --store s --bag b --terrain t --terrain-forest f --cloud-sensor v", "one of --terrain"},
      {"--method svdd --store s --bag b --terrain t --level-forest l --cloud-sensor v", "needs --terrain-forest"}};
  for (const auto& [args, fragment] : cases) {
    auto r = test::runTread(base + args);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << args << ": " << r.err;
  }
}

}  // namespace
}  // namespace tread
