#include "tread/runtime/CorridorCollector.hpp"

#include <filesystem>
#include <fstream>
#include <map>

#include <gtest/gtest.h>

#include "../common/TestData.hpp"
#include "tread/io/DescriptionYaml.hpp"
#include "tread/runtime/DatasetReplay.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

TEST(CorridorCollector, ShippedConfigLoadsAndBadKeysAreBadInput) {
  auto c = loadCorridorConfig((test::sourceDir() / "data/casia/corridor.yaml").string());
  ASSERT_TRUE(c) << c.status().message();
  EXPECT_DOUBLE_EQ(c->x_min, 2.5);
  EXPECT_DOUBLE_EQ(c->x_max, 13.0);
  EXPECT_DOUBLE_EQ(c->half_width, 0.9);
  EXPECT_EQ(c->max_ring, 6);
  EXPECT_TRUE(c->skip_labelled_frames);
  test::TempDir dir;
  const auto bad = [&](const std::string& text, const std::string& key) {
    std::ofstream(dir / "c.yaml") << text;
    auto r = loadCorridorConfig((dir / "c.yaml").string());
    ASSERT_FALSE(r) << text;
    EXPECT_EQ(r.status().code(), StatusCode::BadInput);
    EXPECT_NE(r.status().message().find("c.yaml"), std::string::npos) << r.status().message();
    EXPECT_NE(r.status().message().find(key), std::string::npos) << r.status().message();
  };
  bad("x_min: 5\nx_max: 4\n", "x_max");
  bad("half_width: 0\n", "half_width");
  bad("half_widht: 1\n", "half_widht");
  bad("skip_labelled_frames: maybe\n", "skip_labelled_frames");
}

TEST(CorridorCollector, KeepsValidBeamsInsideTheCorridorOfUnlabelledFramesOnly) {
  CorridorConfig cfg;
  CorridorCollector c(cfg, 2, {1000});
  ScanResult r;
  r.has_features = true;
  r.features.reset(4);
  r.points.reset(4);
  r.points.point = {{3.0f, 0.0f, 0.0f}, {3.0f, 1.0f, 0.0f}, {14.0f, 0.0f, 0.0f}, {5.0f, -0.5f, 0.0f}};
  r.features.valid = {1, 1, 1, 0};
  DatasetScanLine line;
  line.ring = 2;
  line.stamp_ns = 1000 + 2;  // a ring of the labelled frame
  c.addLine(r, line, 0);
  EXPECT_EQ(c.stats().lines_skipped_labelled, 1);
  EXPECT_TRUE(c.samples().empty());
  line.stamp_ns = 2000 + 2;
  c.addLine(r, line, 0);
  ASSERT_EQ(c.samples().size(), 1u);
  EXPECT_EQ(c.samples()[0].bin, 0);
  EXPECT_EQ(c.samples()[0].material, 2);
  EXPECT_TRUE(std::isnan(c.samples()[0].x)) << "no odometry: no odometry-frame point";
  line.ring = 7;  // above max_ring
  line.stamp_ns = 2000 + 7;
  c.addLine(r, line, 0);
  EXPECT_EQ(c.samples().size(), 1u);
}

TEST(CorridorCollector, CasiaSamplesComeFromUnlabelledFramesInsideTheCorridor) {
  TREAD_REQUIRE_SHARED_DATA("casia-curb-vlp16");
  const auto robot_yaml = (test::sourceDir() / "data/robots/casia_vehicle.yaml").string();
  auto robot = loadRobotDescription(robot_yaml);
  ASSERT_TRUE(robot) << robot.status().message();
  auto sensor = loadRobotSensor(robot_yaml, *robot);
  ASSERT_TRUE(sensor) << sensor.status().message();
  EXPECT_NEAR(sensor->mount().z, 0.68, 1e-9) << "the mount classify --casia uses";
  auto cfg = loadCorridorConfig((test::sourceDir() / "data/casia/corridor.yaml").string());
  ASSERT_TRUE(cfg);
  auto replay = DatasetReplay::open((test::sharedDataDir() / "casia-curb-vlp16").string(), "casia", *sensor,
                                    ScanPipelineConfig{});
  ASSERT_TRUE(replay) << replay.status().message();
  std::set<int64_t> labelled;
  for (const auto& f : (*replay)->dataset().frames())
    if (!f.label.empty()) labelled.insert(f.stamp_ns);
  ASSERT_EQ(labelled.size(), 10u);
  CorridorCollector c(*cfg, 0, labelled);
  std::map<std::pair<int64_t, int>, Eigen::Vector3f> base;  // (stamp, bin) -> base-frame point
  Status s = (*replay)->run(
      [&](const ScanResult& r, const DatasetScanLine& line) {
        const size_t before = c.samples().size();
        c.addLine(r, line, 0);
        for (size_t k = before; k < c.samples().size(); ++k)
          base[{c.samples()[k].stamp_ns, c.samples()[k].bin}] = r.points.point[c.samples()[k].bin];
        return Status::ok();
      },
      false);
  ASSERT_TRUE(s.isOk()) << s.message();
  EXPECT_EQ(c.stats().lines_skipped_labelled, 70);
  EXPECT_EQ(c.stats().frames_used, 63);
  EXPECT_GT(c.samples().size(), 1000u);
  for (const Sample& x : c.samples()) {
    const int ring = static_cast<int>(x.stamp_ns % 1000);
    EXPECT_EQ(labelled.count(x.stamp_ns - ring), 0u) << "a sample from a labelled frame";
    const Eigen::Vector3f& p = base.at({x.stamp_ns, x.bin});
    EXPECT_TRUE(c.inside(p));
    EXPECT_LE(std::abs(p.y()), 0.9f);
    EXPECT_EQ(x.d_valid, 0) << "the car stands still: no rolling-window d";
  }
  std::cout << "casia corridor: " << c.samples().size() << " samples from " << c.stats().frames_used
            << " frames, " << c.stats().beams_hit << " beams hit\n";
}

}  // namespace
}  // namespace tread
