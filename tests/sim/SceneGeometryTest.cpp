#include "tread/sim/SceneGeometry.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "TestData.hpp"

namespace tread {
namespace {

Scene baseScene() {
  Scene s = flatFloorScene("lms111", 0.8, 0.96, 1.0, 1);
  s.materials.push_back({"concrete"});
  SceneMaterial grass;
  grass.name = "grass";
  grass.vegetation_height = 0.06;
  grass.vegetation_cell = 0.025;
  s.materials.push_back(grass);
  return s;
}

RobotModel robot(double step, double slope, double wheel) {
  RobotModel r;
  r.name = "r";
  r.max_step_up = r.max_step_down = step;
  r.max_slope = slope;
  r.wheel_radius = wheel;
  r.footprint = {{-0.3, -0.3}, {0.3, -0.3}, {0.3, 0.3}, {-0.3, 0.3}};
  return r;
}

// A hit straight down at (x, y).
RayHit down(const SceneGeometry& g, double x, double y) {
  return g.cast({x, y, 2.0}, {0, 0, -1}, 5.0);
}

TEST(SceneGeometry, CurbIsAnObstacleNearItsEdgeOnlyForALowStepRobot) {
  Scene s = baseScene();
  SceneObstacle curb;
  curb.type = "curb_up";
  curb.x = 2.0;
  curb.length = 1.0;  // x in [1.5, 2.5]
  curb.width = 4.0;
  curb.height = 0.03;
  curb.material = "concrete";
  s.obstacles.push_back(curb);
  const SceneGeometry g(s);
  const RobotModel indoor = robot(0.01, 0.15, 0.05), outdoor = robot(0.04, 0.25, 0.05);
  const RayHit on_top_edge = down(g, 1.52, 0.0), on_top_mid = down(g, 2.0, 0.0),
               floor_near = down(g, 1.47, 0.0), floor_far = down(g, 1.0, 0.0);
  ASSERT_TRUE(on_top_edge.hit);
  EXPECT_NEAR(on_top_edge.point.z(), 0.03, 1e-9);
  EXPECT_NEAR(floor_far.point.z(), 0.0, 1e-9);
  const HitTruth a = g.classify(on_top_edge, indoor);
  EXPECT_TRUE(a.obstacle);
  EXPECT_EQ(SceneGeometry::obstacleTypeNames()[static_cast<size_t>(a.obstacle_type)], "curb_up");
  EXPECT_NEAR(a.obstacle_height, 0.03, 1e-12);
  EXPECT_TRUE(g.classify(floor_near, indoor).obstacle);     // the wheel disc reaches the curb
  EXPECT_FALSE(g.classify(floor_far, indoor).obstacle);     // 0.5 m away: flat
  EXPECT_FALSE(g.classify(on_top_mid, indoor).obstacle);    // the middle of a wide curb top is flat
  EXPECT_FALSE(g.classify(on_top_edge, outdoor).obstacle);  // 3 cm < the outdoor robot's 4 cm
}

TEST(SceneGeometry, RampWithinSlopeLimitIsTraversableAboveTheStepLimit) {
  Scene s = baseScene();
  SceneObstacle ramp;
  ramp.type = "ramp";
  ramp.x = 2.0;
  ramp.length = 1.2;
  ramp.width = 1.0;
  ramp.height = 0.10;  // slope 0.083
  ramp.material = "concrete";
  s.obstacles.push_back(ramp);
  const SceneGeometry g(s);
  const RobotModel r = robot(0.04, 0.25, 0.05);
  const RayHit high = down(g, 2.5, 0.0);  // 9.2 cm up, above the 4 cm step limit
  ASSERT_TRUE(high.hit);
  EXPECT_NEAR(high.point.z(), 0.10 * (0.5 + 0.5 / 1.2), 1e-9);
  EXPECT_GT(high.point.z(), r.max_step_up);
  EXPECT_FALSE(g.classify(high, r).obstacle);
  // Near the ramp's side the surface drops by its height: a step.
  const HitTruth side = g.classify(down(g, 2.5, 0.48), r);
  EXPECT_TRUE(side.obstacle);
  EXPECT_EQ(SceneGeometry::obstacleTypeNames()[static_cast<size_t>(side.obstacle_type)], "ramp");
  // The same ramp is too steep for a robot limited to 0.05 rad.
  EXPECT_TRUE(g.classify(high, robot(0.04, 0.05, 0.05)).obstacle);
}

TEST(SceneGeometry, GrassTopsAreHitButTheLoadBearingSurfaceDecides) {
  Scene s = baseScene();
  s.regions.push_back({"grass", 1.0, 5.0, -2.0, 2.0});
  SceneObstacle battery;
  battery.type = "box";
  battery.x = 3.0;
  battery.length = 0.24;
  battery.width = 0.17;
  battery.height = 0.19;
  battery.material = "concrete";
  s.obstacles.push_back(battery);
  const SceneGeometry g(s);
  const RobotModel r = robot(0.04, 0.25, 0.05);
  int above = 0, n = 0;
  for (int i = 0; i < 50; ++i) {
    const RayHit h = down(g, 1.5 + 0.013 * i, 0.3 + 0.007 * i);
    ASSERT_TRUE(h.hit);
    EXPECT_GE(h.point.z(), -1e-9);
    EXPECT_LE(h.point.z(), 0.06 + 1e-9);
    EXPECT_NEAR(h.point.z(), g.visibleHeight(h.point.x(), h.point.y()), 1e-6);
    EXPECT_NEAR(g.supportHeight(h.point.x(), h.point.y()), 0.0, 1e-12);
    if (h.point.z() > 0.04) ++above;  // taller than the step limit, yet only grass
    EXPECT_FALSE(g.classify(h, r).obstacle);
    ++n;
  }
  EXPECT_GT(above, 0);
  const HitTruth b = g.classify(down(g, 3.0, 0.0), r);
  EXPECT_TRUE(b.obstacle);
  EXPECT_NEAR(b.obstacle_height, 0.19, 1e-12);
}

TEST(SceneGeometry, HitsLieOnTheSurfaceTheyName) {
  for (const char* name : {"outdoor_campus", "mixed_street", "indoor_hall"}) {
    auto scene = loadScene((test::sourceDir() / "data/scenes" / (std::string(name) + ".yaml")).string());
    ASSERT_TRUE(scene) << scene.status().message();
    const SceneGeometry g(*scene);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> ux(-1.0, 20.0), uy(-3.0, 4.0), ua(-3.2, 3.2), ue(0.2, 1.4);
    int faces = 0, tops = 0;
    for (int i = 0; i < 20000; ++i) {
      const Eigen::Vector3d o(ux(rng), uy(rng), 0.8);
      const double az = ua(rng), el = ue(rng);
      const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), -std::sin(el));
      if (o.z() <= g.visibleHeight(o.x(), o.y())) continue;  // starts inside a wall or pole
      const RayHit h = g.cast(o, d, 10.0);
      if (!h.hit) continue;
      EXPECT_NEAR((o + h.t * d - h.point).norm(), 0.0, 1e-9);
      const Eigen::Vector2d xy(h.point.x(), h.point.y());
      if (h.face) {
        ++faces;
        if (h.piece >= 0) {
          EXPECT_LT(g.distanceToPieceBoundary(h.piece, xy), 1e-3) << name;
          // The face spans from the surface before it to the one behind it.
          const Eigen::Vector2d dh = Eigen::Vector2d(d.x(), d.y()).normalized() * 1e-4;
          const double z0 = g.visibleHeight(xy.x() - dh.x(), xy.y() - dh.y());
          const double z1 = g.visibleHeight(xy.x() + dh.x(), xy.y() + dh.y());
          EXPECT_GE(h.point.z(), std::min(z0, z1) - 1e-3) << name;
          EXPECT_LE(h.point.z(), std::max(z0, z1) + 1e-3) << name;
        }
      } else {
        ++tops;
        EXPECT_LT(std::abs(h.point.z() - g.visibleHeight(xy.x(), xy.y())), 1e-3)
            << name << " at " << xy.transpose();
        EXPECT_EQ(h.material, g.materialAt(xy)) << name;
      }
    }
    EXPECT_GT(tops, 1000) << name;
    if (std::string(name) != "mixed_street") {
      EXPECT_GT(faces, 10) << name;
    }
  }
}

TEST(SceneGeometry, StairsGoDownStepByStep) {
  Scene s = baseScene();
  SceneObstacle st;
  st.type = "stairs_down";
  st.x = 2.0;
  st.length = 1.2;
  st.width = 2.0;
  st.steps = 4;
  st.depth = 0.17;
  st.material = "concrete";
  s.obstacles.push_back(st);
  const SceneGeometry g(s);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(g.supportHeight(1.4 + 0.15 + 0.3 * k, 0.0), -0.17 * (k + 1), 1e-12);
  const HitTruth t = g.classify(down(g, 1.42, 0.0), robot(0.01, 0.1, 0.05));
  EXPECT_TRUE(t.obstacle);
  EXPECT_EQ(SceneGeometry::obstacleTypeNames()[static_cast<size_t>(t.obstacle_type)], "stairs_down");
}

}  // namespace
}  // namespace tread
