// The scene's optional rotating 3D lidar (sim/RotatingLidar, Simulator::nextCloud; doc/simulator.md, "3D
// lidar"): points on the true surfaces, the preset's rings, remission per material, obstacle truth,
// determinism, and the 2D frames left as they were.
#include "tread/sim/RotatingLidar.hpp"

#include <cmath>
#include <cstring>
#include <map>
#include <numbers>

#include <gtest/gtest.h>

#include "TestData.hpp"
#include "tread/core/Labels.hpp"
#include "tread/sim/Simulator.hpp"

namespace tread {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

Scene shippedScene3d(const std::string& name, double seconds) {
  auto s = loadScene((test::sourceDir() / "data/scenes" / (name + ".yaml")).string());
  if (!s) throw StatusError(s.status());
  s->duration = seconds;
  return *s;
}

/// One point of a simulated cloud, read back from the message bytes by the declared field offsets.
struct CloudPoint {
  Eigen::Vector3f xyz;
  float intensity = 0.0f;
  uint16_t ring = 0;
};

std::vector<CloudPoint> cloudPoints(const PointCloud2Message& m) {
  std::map<std::string, uint32_t> offset;
  for (const PointFieldMessage& f : m.fields) offset[f.name] = f.offset;
  std::vector<CloudPoint> out(m.width);
  for (uint32_t i = 0; i < m.width; ++i) {
    const uint8_t* at = m.data.data() + static_cast<size_t>(i) * m.point_step;
    std::memcpy(&out[i].xyz.x(), at + offset["x"], 4);
    std::memcpy(&out[i].xyz.y(), at + offset["y"], 4);
    std::memcpy(&out[i].xyz.z(), at + offset["z"], 4);
    std::memcpy(&out[i].intensity, at + offset["intensity"], 4);
    std::memcpy(&out[i].ring, at + offset["ring"], 2);
  }
  return out;
}

/// The turns of a scene's 3D lidar (all of them within its duration).
std::vector<SimulatedCloud> allClouds(const Scene& s, uint64_t seed) {
  Simulator sim(s, seed);
  std::vector<SimulatedCloud> out;
  SimulatedCloud c;
  while (sim.nextCloud(c)) out.push_back(c);
  EXPECT_EQ(static_cast<int64_t>(out.size()), sim.cloudCount());
  return out;
}

TEST(RotatingLidar, PointsLieOnTheTrueSurfacesWithinTheRangeNoise) {
  // 1.0 .. 2.5 s: the robot drives at 0.8 m/s with vibration, so the turns are cast from a moving, pitching
  // base.
  Scene s = shippedScene3d("mixed_street_3d", 2.5);
  const std::vector<SimulatedCloud> clouds = allClouds(s, 7);
  ASSERT_EQ(clouds.size(), 25u);
  const SceneGeometry geometry(s);
  const int asphalt = s.materialIndex("asphalt");
  double sum = 0.0, sum_sq = 0.0;
  int64_t n_asphalt = 0, points = 0;
  for (size_t k = 10; k < clouds.size(); ++k) {
    const SimulatedCloud& c = clouds[k];
    const std::vector<CloudPoint> pts = cloudPoints(c.cloud);
    for (size_t b = 0; b < c.truth.cls.size(); ++b) {
      const int32_t at = c.truth.point[b];
      if (at < 0) continue;
      ++points;
      const Eigen::Vector3d p = pts[static_cast<size_t>(at)].xyz.cast<double>();
      const Eigen::Vector3d hit = c.truth.hit[b].cast<double>();
      // The point lies on the beam through the true hit point: off it by float rounding only ...
      const Eigen::Vector3d beam = (c.sensor_pose.inverse() * hit).normalized();
      ASSERT_LT((p - p.dot(beam) * beam).norm(), 1e-4 * std::max(1.0, p.norm())) << "beam " << b;
      // ... and away from it along the beam by the range noise (roughness at most 5 mm / 0.2 on dirt).
      const double err = p.norm() - static_cast<double>(c.truth.true_range[b]);
      ASSERT_LT(std::abs(err), 5.0 * std::hypot(0.02, 0.005 / 0.2)) << "beam " << b;
      // The true hit is on the visible surface (asphalt: the undulating terrain itself).
      if (c.truth.material[b] == asphalt && c.truth.obstacle_type[b] == 0) {
        EXPECT_NEAR(hit.z(), geometry.terrainHeight(hit.x(), hit.y()), 1e-4) << "beam " << b;
        // The modelled sigma of this beam: the preset's 0.02 m and asphalt's 2 mm roughness over the cosine
        // of the incidence (the ground's normal is within 0.03 rad of vertical: undulation and vibration).
        const double cos_a = std::abs((c.sensor_pose.linear() * beam).z());
        const double sigma = std::hypot(0.02, 0.002 / std::max(cos_a, 0.2));
        sum += err / sigma;
        sum_sq += (err / sigma) * (err / sigma);
        ++n_asphalt;
      }
    }
  }
  ASSERT_GT(n_asphalt, 10000);
  const double mean = sum / n_asphalt, sd = std::sqrt(sum_sq / n_asphalt - mean * mean);
  std::printf("%lld points, %lld on asphalt: range error / modelled sigma: mean %.4f, sd %.4f\n",
              static_cast<long long>(points), static_cast<long long>(n_asphalt), mean, sd);
  EXPECT_LT(std::abs(mean), 0.01);  // unbiased (the standard error of the mean is 0.0025)
  EXPECT_GT(sd, 0.98);
  EXPECT_LT(sd, 1.02);
}

TEST(RotatingLidar, RingsAndElevationsAreThePresets) {
  Scene s = shippedScene3d("mixed_street_3d", 0.3);
  Simulator sim(s, 1);
  ASSERT_NE(sim.lidar3d(), nullptr);
  const RotatingLidar& lidar = *sim.lidar3d();
  EXPECT_EQ(lidar.rings(), 16);
  EXPECT_EQ(lidar.columns(), 1800);
  EXPECT_EQ(lidar.beamCount(), 28800);
  EXPECT_EQ(lidar.periodNs(), 100'000'000);
  EXPECT_EQ(sim.cloudCount(), 3);
  SimulatedCloud c;
  ASSERT_TRUE(sim.nextCloud(c));
  EXPECT_EQ(c.log_time_ns, c.cloud.stamp_ns + 100'000'000);
  const PointCloud2Message& m = c.cloud;
  EXPECT_EQ(m.frame_id, "velodyne");
  EXPECT_EQ(m.height, 1u);
  EXPECT_EQ(m.point_step, 18u);
  EXPECT_EQ(m.row_step, 18u * m.width);
  EXPECT_EQ(m.data.size(), m.row_step);
  EXPECT_FALSE(m.is_bigendian);
  ASSERT_EQ(m.fields.size(), 5u);
  const std::pair<const char*, uint8_t> want[] = {
      {"x", 7}, {"y", 7}, {"z", 7}, {"intensity", 7}, {"ring", 4}};
  for (size_t f = 0; f < 5; ++f) {
    EXPECT_EQ(m.fields[f].name, want[f].first);
    EXPECT_EQ(m.fields[f].datatype, want[f].second) << want[f].first;
    EXPECT_EQ(m.fields[f].count, 1u);
  }
  // Every returned beam is a point: ring and elevation as the VLP-16's, azimuth at its column's centre.
  const std::vector<CloudPoint> pts = cloudPoints(m);
  ASSERT_EQ(c.truth.cls.size(), 28800u);
  std::vector<int> per_ring(16, 0);
  uint32_t returned = 0;
  for (int b = 0; b < lidar.beamCount(); ++b) {
    const int32_t at = c.truth.point[static_cast<size_t>(b)];
    EXPECT_EQ(at >= 0, c.truth.cls[static_cast<size_t>(b)] != labelCode(TruthClass::NoReturn));
    if (at < 0) continue;
    EXPECT_EQ(static_cast<uint32_t>(at), returned++) << "points in beam order";
    const CloudPoint& p = pts[static_cast<size_t>(at)];
    const int ring = b % 16, column = b / 16;
    ASSERT_EQ(p.ring, ring);
    ++per_ring[static_cast<size_t>(ring)];
    const double elevation = std::atan2(p.xyz.z(), std::hypot(p.xyz.x(), p.xyz.y()));
    EXPECT_NEAR(elevation, (-15.0 + 2.0 * ring) * kDegree, 1e-5) << "beam " << b;
    const double azimuth = std::atan2(p.xyz.y(), p.xyz.x());
    EXPECT_NEAR(
        std::remainder(azimuth - (-std::numbers::pi + (column + 0.5) * 0.2 * kDegree), 2 * std::numbers::pi),
        0.0, 1e-5)
        << "beam " << b;
    EXPECT_GE(p.xyz.norm(), 0.5f);
    EXPECT_LE(p.xyz.norm(), 100.0f);
  }
  EXPECT_EQ(returned, m.width);
  // Open ground and nothing that reaches above the sensor: the 8 rings below the horizon return (but for a
  // few dropouts; the -1 deg ring meets the ground 57 m out), the 8 above it never.
  for (int r = 0; r < 8; ++r) EXPECT_GT(per_ring[static_cast<size_t>(r)], 1700) << "ring " << r;
  for (int r = 8; r < 16; ++r) EXPECT_EQ(per_ring[static_cast<size_t>(r)], 0) << "ring " << r;
}

TEST(RotatingLidar, RemissionIsTheMaterialsIntensity) {
  Scene s = shippedScene3d("mixed_street_3d", 0.5);
  std::map<int, int64_t> per_material;
  for (const SimulatedCloud& c : allClouds(s, 3)) {
    const std::vector<CloudPoint> pts = cloudPoints(c.cloud);
    for (size_t b = 0; b < c.truth.cls.size(); ++b) {
      const int32_t at = c.truth.point[b];
      if (at < 0) continue;
      const int material = c.truth.material[b];
      ASSERT_EQ(pts[static_cast<size_t>(at)].intensity,
                static_cast<float>(s.materials[static_cast<size_t>(material)].intensity))
          << s.materials[static_cast<size_t>(material)].name;
      ++per_material[material];
    }
  }
  // Asphalt, grass, dirt and the battery case are all in view from the start (the box at 7 m, dirt beyond 10
  // m).
  for (const char* name : {"asphalt", "grass", "dirt", "battery_case", "concrete"})
    EXPECT_GT(per_material[s.materialIndex(name)], 10) << name;
}

TEST(RotatingLidar, TheBoxIsAnObstacleInTruthAndTheCurbOnlyForARobotThatCannotClimbIt) {
  // The ISR-M1 climbs 4 cm: the 19 cm battery box is an obstacle, the 3 cm curb is not. For a robot that
  // climbs 1 cm the curb is one too. Both seen from the start (at 3 .. 7 m).
  Scene s = shippedScene3d("mixed_street_3d", 0.5);
  Scene strict = s;
  strict.robot.max_step_up = 0.01;
  strict.robot.max_step_down = 0.01;
  const SceneObstacle& box = s.obstacles[0];
  ASSERT_EQ(box.type, "box");
  const auto box_type = static_cast<uint8_t>(ObstacleType::Box);
  const auto curb_type = static_cast<uint8_t>(ObstacleType::CurbUp);
  const auto obstacle = labelCode(TruthClass::Obstacle), traversable = labelCode(TruthClass::Traversable);
  for (const Scene* scene : {&s, &strict}) {
    std::map<std::pair<uint8_t, uint8_t>, int64_t> count;  // (obstacle type, class) of the returned beams
    for (const SimulatedCloud& c : allClouds(*scene, 5))
      for (size_t b = 0; b < c.truth.cls.size(); ++b) {
        if (c.truth.point[b] < 0) continue;
        const uint8_t type = c.truth.obstacle_type[b];
        ++count[{type, c.truth.cls[b]}];
        if (type != box_type) continue;
        // On the box: within its footprint, at most its height above the terrain.
        const Eigen::Vector3f& h = c.truth.hit[b];
        EXPECT_LE(std::abs(h.x() - box.x), box.length / 2 + 1e-4) << h.transpose();
        EXPECT_LE(std::abs(h.y() - box.y), box.width / 2 + 1e-4) << h.transpose();
        EXPECT_LE(h.z(), box.height + 0.02) << h.transpose();
      }
    const auto seen = [&](uint8_t type, uint8_t cls) { return count[std::make_pair(type, cls)]; };
    EXPECT_GT(seen(box_type, obstacle), 20);
    EXPECT_EQ(seen(box_type, traversable), 0);
    const bool climbs_curb = scene == &s;
    const uint8_t curb_class = climbs_curb ? traversable : obstacle,
                  other_class = climbs_curb ? obstacle : traversable;
    EXPECT_GT(seen(curb_type, curb_class), 20) << "strict robot " << !climbs_curb;
    // A few hits near the curb's edge are obstacles for the ISR-M1 too: within a wheel radius of the step
    // its 3 cm adds to the undulation. Most of the curb's hits are not.
    EXPECT_LT(seen(curb_type, other_class), seen(curb_type, curb_class) / 5 + 1)
        << "strict robot " << !climbs_curb;
  }
}

TEST(RotatingLidar, SameSeedGivesIdenticalCloudsAnotherSeedOtherNoise) {
  Scene s = shippedScene3d("mixed_street_3d", 1.5);
  const std::vector<SimulatedCloud> a = allClouds(s, 42), b = allClouds(s, 42), c = allClouds(s, 43);
  ASSERT_EQ(a.size(), 15u);
  ASSERT_EQ(b.size(), a.size());
  ASSERT_EQ(c.size(), a.size());
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].cloud.stamp_ns, b[k].cloud.stamp_ns);
    EXPECT_EQ(a[k].cloud.data, b[k].cloud.data) << "turn " << k;
    EXPECT_EQ(a[k].truth.cls, b[k].truth.cls) << "turn " << k;
    EXPECT_NE(a[k].cloud.data, c[k].cloud.data) << "turn " << k;
  }
}

/// Every 2D output of two simulators is the same bit for bit: scan, truth, odometry, IMU, true pose.
void expectSame2dFrames(Simulator& a, Simulator& b, bool draw_clouds_from_a) {
  SimulatedFrame fa, fb;
  SimulatedCloud cloud;
  int n = 0;
  while (a.next(fa)) {
    // Turns drawn between the scans (as writeSimulation interleaves them) take nothing from the 2D stream.
    if (draw_clouds_from_a && n % 5 == 0) {
      EXPECT_TRUE(a.nextCloud(cloud)) << "scan " << n;
    }
    ASSERT_TRUE(b.next(fb));
    const auto bytes = [](const auto& v) {
      return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(v[0]));
    };
    ASSERT_EQ(bytes(fa.scan.ranges), bytes(fb.scan.ranges)) << "scan " << n;
    ASSERT_EQ(bytes(fa.scan.intensities), bytes(fb.scan.intensities)) << "scan " << n;
    ASSERT_EQ(fa.scan.stamp_ns, fb.scan.stamp_ns);
    ASSERT_EQ(fa.truth.cls, fb.truth.cls) << "scan " << n;
    ASSERT_EQ(fa.truth.obstacle_type, fb.truth.obstacle_type) << "scan " << n;
    ASSERT_EQ(fa.truth.material, fb.truth.material) << "scan " << n;
    ASSERT_EQ(bytes(fa.truth.height), bytes(fb.truth.height)) << "scan " << n;
    ASSERT_EQ(bytes(fa.truth.hit), bytes(fb.truth.hit)) << "scan " << n;
    ASSERT_EQ(fa.truth.mixed, fb.truth.mixed) << "scan " << n;
    ASSERT_EQ(fa.odom.position, fb.odom.position) << "scan " << n;
    ASSERT_EQ(fa.odom.orientation, fb.odom.orientation) << "scan " << n;
    ASSERT_EQ(fa.imu.orientation, fb.imu.orientation) << "scan " << n;
    ASSERT_EQ(fa.imu.angular_velocity, fb.imu.angular_velocity) << "scan " << n;
    ASSERT_EQ(fa.true_pose.x, fb.true_pose.x);
    ASSERT_EQ(fa.true_pose.yaw, fb.true_pose.yaw);
    ++n;
  }
  EXPECT_FALSE(b.next(fb));
  EXPECT_EQ(n, a.frameCount());
  EXPECT_GT(n, 50);
}

TEST(RotatingLidar, AddingThe3dLidarLeavesThe2dFramesBitIdentical) {
  Scene with = shippedScene3d("mixed_street_3d", 2.0);
  Scene without = with;
  without.lidar3d.reset();
  Simulator a(with, 11), b(without, 11);
  ASSERT_NE(a.lidar3d(), nullptr);
  ASSERT_EQ(b.lidar3d(), nullptr);
  EXPECT_EQ(b.cloudCount(), 0);
  SimulatedCloud none;
  EXPECT_FALSE(b.nextCloud(none));
  expectSame2dFrames(a, b, true);
}

TEST(RotatingLidar, TheMixedStreet3dSceneKeepsTheMixedStreet2dFrames) {
  // The shipped 3D scene is mixed_street with the lidar (and the robot file that declares it): the scans,
  // their truth and the odometry of mixed_street, unchanged.
  const Scene street = shippedScene3d("mixed_street", 2.0), street3d = shippedScene3d("mixed_street_3d", 2.0);
  EXPECT_FALSE(street.lidar3d);
  ASSERT_TRUE(street3d.lidar3d);
  EXPECT_EQ(street.robot.name, street3d.robot.name);
  Simulator a(street3d, 5), b(street, 5);
  expectSame2dFrames(a, b, true);
}

TEST(RotatingLidar, RefusesALidarWithoutRingsOrColumns) {
  auto preset = lidar3dPreset("vlp16");
  ASSERT_TRUE(preset) << preset.status().message();
  SceneLidar3d none = *preset;
  none.elevations.clear();
  EXPECT_THROW(RotatingLidar(none, 1), std::invalid_argument);
  none = *preset;
  none.columns = 0;
  EXPECT_THROW(RotatingLidar(none, 1), std::invalid_argument);
  EXPECT_FALSE(lidar3dPreset("hdl32"));
}

}  // namespace
}  // namespace tread
