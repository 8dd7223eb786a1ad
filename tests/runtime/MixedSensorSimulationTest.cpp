// A simulated mixed-sensor drive (data/scenes/mixed_street_3d.yaml: the tilted LMS-111 and a roof VLP-16 on
// the ISR-M1) through the runtime as the ROS node's session and `tread classify --terrain-forest
// --cloud-topic` run it, scored against the simulator's truth: the 3D obstacle detector's cells lie on the
// true obstacles, and no cloud is dropped (issue 12, "Integration with the 2D runtime", "Simulation").
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>

#include <gtest/gtest.h>

#include "SessionReplay.hpp"
#include "TestData.hpp"
#include "tread/core/OccupancyRaster.hpp"
#include "tread/eval/GridTruth.hpp"
#include "tread/io/SensorLog.hpp"
#include "tread/io/DescriptionYaml.hpp"
#include "tread/runtime/BagTerrainFeatures.hpp"
#include "tread/runtime/ClassifierSession.hpp"
#include "tread/runtime/ClassifierSetup.hpp"
#include "tread/runtime/MaterialMap.hpp"
#include "tread/sim/Simulator.hpp"
#include "tread/terrain/PointCloudPoints.hpp"
#include "tread/terrain/TerrainClassMap.hpp"
#include "tread/terrain/TerrainForest.hpp"
#include "tread/terrain/TerrainTraining.hpp"

namespace tread {
namespace mixed_sensor_simulation {
namespace {

namespace fs = std::filesystem;
using test::q;

Scene mixedStreet3d(double seconds) {
  auto s = loadScene((test::sourceDir() / "data/scenes/mixed_street_3d.yaml").string());
  if (!s) throw StatusError(s.status());
  s->duration = seconds;
  return *s;
}

/// The terrain class a scene material stands for (the forest's training labels).
TerrainClass classOfMaterial(const std::string& material) {
  if (material == "asphalt") return TerrainClass::Street;
  if (material == "grass") return TerrainClass::Grass;
  if (material == "dirt") return TerrainClass::Dirt;
  return TerrainClass::Other;
}

/// A forest trained as `tread terrain3d train` trains one, on the clouds of another drive of the same world
/// (seed 101, not the test drive's): the features of every cell registered at the true sensor pose, labelled
/// with the class of the truth materials of most of its points.
TerrainForest forestFromATrainingDrive(const Scene& scene) {
  Simulator sim(scene, 101);
  TerrainMapper mapper(ClassMapParams{}, nullptr);
  std::vector<ForestSample> samples;
  SimulatedCloud c;
  for (int k = 0; sim.nextCloud(c); ++k) {
    if (k % 4 != 0) continue;
    auto points = pointsFromPointCloud2(c.cloud);
    EXPECT_TRUE(points) << points.status().message();
    if (!points) break;
    std::vector<std::optional<TerrainClass>> labels;
    for (size_t b = 0; b < c.truth.point.size(); ++b)
      if (c.truth.point[b] >= 0) labels.push_back(classOfMaterial(scene.materials[c.truth.material[b]].name));
    if (!mapper.addScan(*points, c.sensor_pose, 1e-9 * static_cast<double>(c.cloud.stamp_ns), labels))
      continue;
    for (const CellFeature& f : mapper.lastFeatures()) {
      const auto top = std::max_element(f.label_counts.begin(), f.label_counts.end());
      if (*top < 0.9 * f.points) continue;  // a cell across a boundary teaches nothing
      samples.push_back({f.f, static_cast<TerrainClass>(top - f.label_counts.begin())});
    }
  }
  auto forest = TerrainForest::train(samples);
  EXPECT_TRUE(forest) << forest.status().message();
  return std::move(*forest);
}

/// Distance from a point to a convex polygon (counter-clockwise, as objects.yaml writes it); 0 inside.
double distanceTo(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p) {
  bool inside = true;
  double nearest = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[(i + 1) % polygon.size()];
    const Eigen::Vector2d ab = b - a, ap = p - a;
    inside &= ab.x() * ap.y() - ab.y() * ap.x() >= 0.0;
    const double u = std::clamp(ap.dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    nearest = std::min(nearest, (ap - u * ab).norm());
  }
  return inside ? 0.0 : nearest;
}

/// Odometry frame -> world frame at one truth pose (world_T_odom = true pose x odometry pose^-1,
/// doc/simulator.md).
Eigen::Vector2d toWorld(const GridTruthPose& pose, const Eigen::Vector2d& p_odom) {
  const Eigen::Rotation2Dd turn(pose.world.z() - pose.odom.z());
  return pose.world.head<2>() + turn * (p_odom - pose.odom.head<2>());
}

/// Occupied global-map cells within 0.15 m of an object's footprint (the map in the odometry frame, carried
/// into the world frame at the last true pose).
int occupiedOn(const OccupancyRaster& map, const GridTruthObject& object, const GridTruthPose& last) {
  int n = 0;
  for (int row = 0; row < map.height; ++row)
    for (int col = 0; col < map.width; ++col) {
      if (map.at(col, row) != kOccupancyObstacle) continue;
      const Eigen::Vector2d centre(map.origin_x + (col + 0.5) * map.resolution,
                                   map.origin_y + (row + 0.5) * map.resolution);
      n += distanceTo(object.footprint, toWorld(last, centre)) <= 0.15;
    }
  return n;
}

TEST(MixedSensorSimulation, The3dDetectorsObstaclesLieOnTheTrueObstaclesAndNoCloudIsDropped) {
  test::TempDir dir;
  // 1 s standing, 6 s driving at 0.8 m/s to x = 4.8: the battery box (x = 7) is 7 .. 2.2 m ahead all along,
  // the 3 cm curb (x = 3.95) is passed, the hole (x = 12.5) lies 7.7 .. 12.5 m ahead. The 2D lidar's line
  // meets the ground 0.85 m ahead of the base: it never reaches the box, so what the grid holds there is the
  // 3D lidar's.
  const Scene scene = mixedStreet3d(7.0);
  const fs::path bag = dir / "bag";
  ASSERT_TRUE(writeSimulation(scene, 21, bag.string(), BagStorage::Sqlite3).isOk());
  auto truth = loadGridTruth(bag.string());
  ASSERT_TRUE(truth) << truth.status().message();
  std::map<int64_t, GridTruthPose> pose_at;
  for (const GridTruthPose& p : truth->poses) pose_at[p.stamp_ns] = p;
  // The objects as the truth has them for the ISR-M1: the box and the hole are obstacles, the 3 cm curb is
  // not (it climbs 4 cm; and 3 cm is under the 3D detector's 5 cm for street too).
  ASSERT_EQ(truth->objects.size(), 3u);
  const GridTruthObject &box = truth->objects[0], &curb = truth->objects[1];
  ASSERT_EQ(box.type, "box");
  ASSERT_EQ(curb.type, "curb_up");
  EXPECT_TRUE(box.obstacle);
  EXPECT_FALSE(curb.obstacle);
  EXPECT_TRUE(truth->objects[2].obstacle) << "the hole";

  const fs::path robot = test::sourceDir() / "data/robots/isr_m1_mixed.yaml";
  // The VLP-16's organizer matrix, the rings from the cloud's field (terrain/config/casia-vlp16.yaml's
  // values).
  std::ofstream(dir / "vlp16.yaml") << "organizer: {rings: 16, columns: 1800, ring_source: field}\n";
  ASSERT_TRUE(forestFromATrainingDrive(mixedStreet3d(8.0)).save((dir / "forest.yml").string()));
  // One 2D boundary (an svdd run needs a store): the drive's footprint beams as street.
  auto collect = test::runTread("collect --bag " + q(bag) + " --robot " + q(robot) +
                                " --terrain street --out " + q(dir / "s.smp"));
  ASSERT_EQ(collect.exit_code, 0) << collect.err;
  auto train = test::runTread("train --samples " + q(dir / "s.smp") + " --robot " + q(robot) +
                              " --terrain street --store " + q(dir / "store") + " --subsample 2000");
  ASSERT_EQ(train.exit_code, 0) << train.err;

  ClassifierFiles files;
  files.robot = robot.string();
  files.store = (dir / "store").string();
  files.terrain_forest = (dir / "forest.yml").string();
  files.terrain_config = (dir / "vlp16.yaml").string();
  files.cloud_sensor = "roof_lidar";
  auto setup = makeClassifier(files);
  ASSERT_TRUE(setup) << setup.status().message();
  ASSERT_NE(setup->terrain_input, nullptr);
  ASSERT_TRUE(setup->terrain_input->hasDetector());
  setup->terrain_input->setSynchronous(
      true);  // as `classify` does: the result does not depend on the machine
  auto session = ClassifierSession::create(*setup->classifier);
  ASSERT_TRUE(session);

  // The session's cloud path written out (ClassifierSession::onPointCloud ->
  // TerrainCloudInput::onCloud(cloud, t, classifier): the cloud placed by the classifier's odometry, its
  // obstacle points into the classifier's grid), so that the test sees each cloud's obstacle points; the
  // session itself only counts the clouds.
  int64_t clouds = 0, points = 0, on_box = 0, on_curb = 0, on_hole = 0, off_obstacles = 0,
          beyond_odometry = 0;
  int clouds_on_box = 0;
  double nearest_ahead = std::numeric_limits<double>::infinity(), farthest_ahead = 0.0;
  std::vector<Eigen::Vector2d> obstacles;
  auto onCloud = [&](const SensorLogEvent& ev) {
    if (ev.kind != SensorLogEvent::Kind::Cloud) return;
    ++clouds;
    const PoseTrack& odometry = setup->classifier->pipeline().odometry();
    const int64_t stamp = setup->terrain_input->onCloud(ev.cloud, ev.log_time_ns, odometry, &obstacles);
    setup->classifier->onCloudObstacles(stamp, obstacles);
    const auto pose = pose_at.find(stamp);  // a turn starts with every fifth 50 Hz scan
    ASSERT_NE(pose, pose_at.end()) << stamp;
    const GridTruthPose& p = pose->second;
    bool box_seen = false;
    for (const Eigen::Vector2d& o : obstacles) {
      ++points;
      // In the world frame (the odometry's drift taken out by the true pose) within the detector's 0.1 m cell
      // of a true obstacle: the points of an obstacle cell include the floor points that share it.
      const Eigen::Vector2d w = toWorld(p, o);
      const bool box_point = distanceTo(box.footprint, w) <= 0.15;
      on_box += box_point;
      on_curb += distanceTo(curb.footprint, w) <= 0.15;
      on_hole += distanceTo(truth->objects[2].footprint, w) <= 0.15;
      off_obstacles += !box_point && distanceTo(truth->objects[2].footprint, w) > 0.15;
      // And in the odometry frame, where the runtime puts it, within that plus the odometry's error there.
      const double odometry_error = (p.world.head<2>() - p.odom.head<2>()).norm() +
                                    std::abs(p.world.z() - p.odom.z()) * (o - p.odom.head<2>()).norm();
      if (box_point) beyond_odometry += distanceTo(box.footprint, o) > 0.15 + odometry_error;
      if (box_point) {
        box_seen = true;
        const double ahead = box.footprint[0].x() - p.world.x();
        nearest_ahead = std::min(nearest_ahead, ahead);
        farthest_ahead = std::max(farthest_ahead, ahead);
      }
    }
    clouds_on_box += box_seen;
  };
  SensorLogTopics topics;
  topics.cloud = "/points";
  test::replayThroughSession(bag, **session, topics, onCloud);
  std::printf(
      "%lld clouds, %d with obstacle points on the box (its near face %.2f .. %.2f m ahead of the base); "
      "%lld obstacle points: %lld on the box, %lld on the curb, %lld on the hole, %lld elsewhere\n",
      static_cast<long long>(clouds), clouds_on_box, nearest_ahead, farthest_ahead,
      static_cast<long long>(points), static_cast<long long>(on_box), static_cast<long long>(on_curb),
      static_cast<long long>(on_hole), static_cast<long long>(off_obstacles));

  // No cloud dropped: every turn of the simulation reached the terrain input with a pose and was read.
  Simulator sim(scene, 21);
  EXPECT_EQ(clouds, sim.cloudCount());
  EXPECT_EQ((*session)->stats().point_clouds, clouds);
  const TerrainCloudStats& st = setup->terrain_input->stats();
  EXPECT_EQ(st.submitted, clouds);
  EXPECT_EQ(st.no_pose + st.bad + st.busy, 0);
  EXPECT_EQ(st.obstacle_points, points);

  // The detector's obstacles lie on the true obstacles (no false obstacle on the street, the grass or the
  // curb), and the box is found on several turns.
  EXPECT_GT(on_box, 50);
  EXPECT_GE(clouds_on_box, 5);
  EXPECT_LE(off_obstacles, points / 20) << "at most 5 % of the obstacle points away from the true obstacles";
  EXPECT_EQ(on_curb, 0);
  EXPECT_EQ(beyond_odometry, 0) << "odometry-frame box points within the odometry's error of the box";

  // They are in the classifier's grid: global-map cells on the box are occupied, which no 2D beam reached.
  EXPECT_GT(occupiedOn(setup->classifier->grid().globalMap(), box, truth->poses.back()), 0);

  // `tread classify` on the same bag, reading the clouds from the simulator's topic: the same clouds in, none
  // dropped, the same 3D obstacle points.
  auto classify = test::runTread(
      "classify --method svdd --bag " + q(bag) + " --robot " + q(robot) + " --store " + q(dir / "store") +
      " --terrain-forest " + q(dir / "forest.yml") + " --terrain-config " + q(dir / "vlp16.yaml") +
      " --cloud-sensor roof_lidar --cloud-topic /points --out " + q(dir / "p.tbt"));
  ASSERT_EQ(classify.exit_code, 0) << classify.err;
  EXPECT_NE(classify.out.find("terrain: " + std::to_string(clouds) +
                              " clouds into the terrain-class map, 0 without odometry at their stamp, 0 "
                              "unreadable (dropped); " +
                              std::to_string(points) + " 3D obstacle points"),
            std::string::npos)
      << classify.out;
}

TEST(MixedSensorSimulation, WithoutATerrainForestTheDetectorAloneFeedsTheGrid) {
  test::TempDir dir;
  const Scene scene = mixedStreet3d(7.0);  // the box stays 2.2 m or more ahead: no 2D beam reaches it
  const fs::path bag = dir / "bag";
  ASSERT_TRUE(writeSimulation(scene, 21, bag.string(), BagStorage::Sqlite3).isOk());
  auto truth = loadGridTruth(bag.string());
  ASSERT_TRUE(truth) << truth.status().message();
  std::ofstream(dir / "vlp16.yaml") << "organizer: {rings: 16, columns: 1800, ring_source: field}\n";
  // The baseline with and without the 3D lidar's entry: the same 2D path, so only the clouds differ.
  int box_2d = -1, box_3d = -1;
  TerrainCloudStats st;
  for (const bool with_clouds : {false, true}) {
    ClassifierFiles files;
    files.method = "baseline";
    files.robot = (test::sourceDir() / "data/robots/isr_m1_mixed.yaml").string();
    if (with_clouds) {
      files.cloud_sensor = "roof_lidar";
      files.terrain_config = (dir / "vlp16.yaml").string();
    }
    auto setup = makeClassifier(files);
    ASSERT_TRUE(setup) << setup.status().message();
    auto session = ClassifierSession::create(*setup->classifier);
    ASSERT_TRUE(session) << session.status().message();
    SensorLogTopics topics;
    if (with_clouds) {
      ASSERT_NE(setup->terrain_input, nullptr);
      EXPECT_EQ(setup->terrain_input->mapper(), nullptr) << "no terrain-class map without a forest";
      (*session)->setTerrainInput(setup->terrain_input);
      topics.cloud = "/points";
    }
    test::replayThroughSession(bag, **session, topics);
    const int on_box = occupiedOn(setup->classifier->grid().globalMap(), truth->objects[0], truth->poses.back());
    (with_clouds ? box_3d : box_2d) = on_box;
    if (with_clouds) st = setup->terrain_input->stats();
  }
  EXPECT_EQ(box_2d, 0);
  EXPECT_GT(box_3d, 0);
  EXPECT_EQ(st.placed, Simulator(scene, 21).cloudCount());
  EXPECT_EQ(st.submitted, 0);
  EXPECT_GT(st.obstacle_points, 50);
  // `classify` says what the clouds did.
  auto classify = test::runTread("classify --method baseline --bag " + q(bag) + " --robot " +
                                 q(test::sourceDir() / "data/robots/isr_m1_mixed.yaml") +
                                 " --cloud-sensor roof_lidar --terrain-config " + q(dir / "vlp16.yaml") +
                                 " --out " + q(dir / "p.tbt"));
  ASSERT_EQ(classify.exit_code, 0) << classify.err;
  EXPECT_NE(classify.out.find("3D: " + std::to_string(st.placed) +
                              " clouds through the obstacle detector (no terrain forest), 0 without odometry"),
            std::string::npos)
      << classify.out;
}

TEST(MixedSensorSimulation, TheTerrainForestTrainsFromTheRobotsOwnBag) {
  test::TempDir dir;
  const fs::path bag = dir / "bag";
  // 9 s: the robot drives from the street onto the grass (x = 4 .. 10), so both classes are seen.
  ASSERT_TRUE(writeSimulation(mixedStreet3d(9.0), 31, bag.string(), BagStorage::Sqlite3).isOk());
  const std::string robot = q(test::sourceDir() / "data/robots/isr_m1_mixed.yaml");
  const std::string map = q(test::sourceDir() / "data/material_maps/mixed_street.yaml");
  const std::string config = q(test::sourceDir() / "terrain/config/casia-vlp16.yaml");
  const std::string base = "terrain3d train --bag " + q(bag) + " --robot " + robot + " --cloud-sensor roof_lidar --config " + config;
  auto r = test::runTread(base + " --material-map " + map + " --out " + q(dir / "forest.trf"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::printf("%s", r.out.c_str());
  // Both classes the drive saw have labelled cells, and the model loads and votes for them.
  for (const char* cls : {"street ", "grass "}) {
    const size_t at = r.out.find(cls);
    ASSERT_NE(at, std::string::npos) << r.out;
    EXPECT_GT(std::stol(r.out.substr(at + std::string(cls).size())), 100) << cls << ": " << r.out;
  }
  auto forest = TerrainForest::load((dir / "forest.trf").string());
  ASSERT_TRUE(forest) << forest.status().message();
  EXPECT_TRUE(forest->classesInUse()[static_cast<size_t>(TerrainClass::Street)]);
  EXPECT_TRUE(forest->classesInUse()[static_cast<size_t>(TerrainClass::Grass)]);
  // The placement is right: the simulator's remission is the material's (asphalt 0.15, grass 0.3), so cells the
  // map labels street hold asphalt points and cells it labels grass hold grass points. A wrong mount, yaw or
  // odometry would put the points of one under the other's polygon.
  auto robot_model = loadRobotDescription((test::sourceDir() / "data/robots/isr_m1_mixed.yaml").string());
  ASSERT_TRUE(robot_model);
  auto mount = cloudSensorMount("isr_m1_mixed.yaml", *robot_model, "roof_lidar");
  ASSERT_TRUE(mount);
  auto material_map = MaterialMap::load((test::sourceDir() / "data/material_maps/mixed_street.yaml").string());
  ASSERT_TRUE(material_map);
  auto classes = terrainClassesOfMaterials(material_map->names(), *robot_model, "isr_m1_mixed.yaml");
  ASSERT_TRUE(classes);
  SensorLogTopics topics;
  topics.cloud = "/points";
  auto got = collectBagTerrainFeatures(bag.string(), topics, *mount, ClassMapParams{}, *material_map, *classes);
  ASSERT_TRUE(got) << got.status().message();
  EXPECT_EQ(got->placed, got->clouds);
  int64_t street = 0, street_asphalt = 0, grass = 0, grass_grass = 0;
  for (const LabelledCellFeature& f : labelCellFeatures(got->updates)) {
    const float mean_remission = f.feature.f[1];
    if (f.label == TerrainClass::Street) {
      ++street;
      street_asphalt += std::abs(mean_remission - 0.15f) < 0.05f;
    } else if (f.label == TerrainClass::Grass) {
      ++grass;
      grass_grass += std::abs(mean_remission - 0.3f) < 0.05f;
    }
  }
  std::printf("street cells %lld, %lld of them asphalt; grass cells %lld, %lld of them grass\n",
              static_cast<long long>(street), static_cast<long long>(street_asphalt), static_cast<long long>(grass),
              static_cast<long long>(grass_grass));
  EXPECT_GE(street_asphalt, 0.9 * static_cast<double>(street));
  EXPECT_GE(grass_grass, 0.9 * static_cast<double>(grass));
  // A map that labels no point of the drive, a bag without clouds, a half-given bag path: exit 2, nothing written.
  std::ofstream(dir / "far.yaml") << "materials:\n  - {name: grass, frame: odom, polygon: [[100, 100], [101, 100], [101, 101]]}\n";
  r = test::runTread(base + " --material-map " + q(dir / "far.yaml") + " --out " + q(dir / "f2.trf"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find((dir / "far.yaml").string()), std::string::npos) << r.err;
  Scene two_d = mixedStreet3d(2.0);
  two_d.lidar3d.reset();  // the 2D lidar alone: no /points
  ASSERT_TRUE(writeSimulation(two_d, 3, (dir / "bag2d").string(), BagStorage::Sqlite3).isOk());
  r = test::runTread("terrain3d train --bag " + q(dir / "bag2d") + " --robot " + robot +
                     " --cloud-sensor roof_lidar --material-map " + map + " --out " + q(dir / "f2.trf"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/points"), std::string::npos) << r.err;
  r = test::runTread("terrain3d train --bag " + q(bag) + " --robot " + robot + " --out " + q(dir / "f2.trf"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--material-map"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "f2.trf"));
}

}  // namespace
}  // namespace mixed_sensor_simulation
}  // namespace tread
