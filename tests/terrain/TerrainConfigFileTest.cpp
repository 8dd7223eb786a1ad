// terrain.yaml (terrain/src/TerrainConfigFile.cpp): the shipped files, every key, the documented ranges and
// the loader against mutated files.
#include "tread/terrain/TerrainConfigFile.hpp"

#include <fstream>

#include <gtest/gtest.h>

#include "../common/TestData.hpp"
#include "../common/YamlMutation.hpp"
#include "tread/terrain/TerrainClassMap.hpp"

namespace tread {
namespace {

const char* const kEveryKey = R"(organizer:
  rings: 4
  columns: 900
  ring_source: elevation
  elevations: [-0.2, -0.1, 0.0, 0.1]
  elevation_tolerance: 0.02
  min_ring_points: 50
  ring_end_drop: 0.5
measures:
  along_ring_reach: 3
  across_ring_reach: 1
  min_distance: 0.04
  smoothing_half_window: 2
  scale_along_ring_reach: false
  reach_margin: 1.5
  max_along_ring_reach: 20
grid:
  resolution: 0.2
  size: 300
  max_step_height: 0.25
  max_incline: 0.3
ground:
  enabled: false
  zone_min_ranges: [1.0, 5.0]
  zone_rings: [3, 2]
  zone_sectors: [8, 24]
  max_range: 40.0
  sensor_height: 0.8
  seed_floor: -1.5
  lowest_points: 15
  seed_threshold: 0.1
  thickness: 0.08
  iterations: 2
  min_points: 12
  min_uprightness: 0.9
class_map:
  resolution: 0.25
  size: 200
  update_distance: 1.5
  min_points: 6
  lock_views: 7
  lock_probability: 0.8
  reset_period: 30.0
forest:
  trees: 9
  max_depth: 12
  active_vars: 3
  min_sample_count: 40
)";

std::string shipped(const char* name) {
  return (test::sourceDir() / "terrain/config" / name).string();
}

TEST(TerrainConfigFile, TheShippedConfigHoldsTheDefaults) {
  auto p = loadTerrainConfig(shipped("terrain.yaml"));
  ASSERT_TRUE(p) << p.status().message();
  const TerrainParams d;
  EXPECT_EQ(p->organizer.rings, d.organizer.rings);
  EXPECT_EQ(p->organizer.columns, d.organizer.columns);
  EXPECT_EQ(p->organizer.ring_source, d.organizer.ring_source);
  EXPECT_EQ(p->organizer.elevations, d.organizer.elevations);
  EXPECT_EQ(p->organizer.elevation_tolerance, d.organizer.elevation_tolerance);
  EXPECT_EQ(p->organizer.firing_order.min_ring_points, d.organizer.firing_order.min_ring_points);
  EXPECT_EQ(p->organizer.firing_order.ring_end_drop, d.organizer.firing_order.ring_end_drop);
  EXPECT_EQ(p->measures.along_ring_reach, d.measures.along_ring_reach);
  EXPECT_EQ(p->measures.across_ring_reach, d.measures.across_ring_reach);
  EXPECT_EQ(p->measures.min_distance, d.measures.min_distance);
  EXPECT_EQ(p->measures.smoothing_half_window, d.measures.smoothing_half_window);
  EXPECT_EQ(p->measures.scale_along_ring_reach, d.measures.scale_along_ring_reach);
  EXPECT_EQ(p->measures.reach_margin, d.measures.reach_margin);
  EXPECT_EQ(p->measures.max_along_ring_reach, d.measures.max_along_ring_reach);
  EXPECT_EQ(p->grid.resolution, d.grid.resolution);
  EXPECT_EQ(p->grid.size, d.grid.size);
  EXPECT_EQ(p->grid.max_step_height, d.grid.max_step_height);
  EXPECT_EQ(p->grid.max_incline, d.grid.max_incline);
  EXPECT_EQ(p->ground.enabled, d.ground.enabled);
  ASSERT_EQ(p->ground.zones.size(), d.ground.zones.size());
  for (size_t z = 0; z < d.ground.zones.size(); ++z) {
    EXPECT_EQ(p->ground.zones[z].min_range, d.ground.zones[z].min_range);
    EXPECT_EQ(p->ground.zones[z].rings, d.ground.zones[z].rings);
    EXPECT_EQ(p->ground.zones[z].sectors, d.ground.zones[z].sectors);
  }
  EXPECT_EQ(p->ground.max_range, d.ground.max_range);
  EXPECT_EQ(p->ground.sensor_height, d.ground.sensor_height);
  EXPECT_EQ(p->ground.seed_floor, d.ground.seed_floor);
  EXPECT_EQ(p->ground.lowest_points, d.ground.lowest_points);
  EXPECT_EQ(p->ground.seed_threshold, d.ground.seed_threshold);
  EXPECT_EQ(p->ground.thickness, d.ground.thickness);
  EXPECT_EQ(p->ground.iterations, d.ground.iterations);
  EXPECT_EQ(p->ground.min_points, d.ground.min_points);
  EXPECT_EQ(p->ground.min_uprightness, d.ground.min_uprightness);
  EXPECT_EQ(p->class_map.resolution, d.class_map.resolution);
  EXPECT_EQ(p->class_map.size, d.class_map.size);
  EXPECT_EQ(p->class_map.update_distance, d.class_map.update_distance);
  EXPECT_EQ(p->class_map.min_points, d.class_map.min_points);
  EXPECT_EQ(p->class_map.lock_views, d.class_map.lock_views);
  EXPECT_EQ(p->class_map.lock_probability, d.class_map.lock_probability);
  EXPECT_EQ(p->class_map.reset_period, d.class_map.reset_period);
  EXPECT_EQ(p->forest.trees, d.forest.trees);
  EXPECT_EQ(p->forest.max_depth, d.forest.max_depth);
  EXPECT_EQ(p->forest.active_vars, d.forest.active_vars);
  EXPECT_EQ(p->forest.min_sample_count, d.forest.min_sample_count);
  // The paper's terrain map and forest (Sec. IV, VI).
  EXPECT_EQ(d.class_map.resolution, 0.2);
  EXPECT_EQ(d.class_map.size, 300);
  EXPECT_EQ(d.class_map.update_distance, 0.5);
  EXPECT_EQ(d.class_map.lock_views, 10);
  EXPECT_EQ(d.class_map.lock_probability, 0.9);
  EXPECT_EQ(d.forest.trees, 6);
  EXPECT_EQ(d.forest.active_vars, 2);
  EXPECT_EQ(d.forest.min_sample_count, 100);
  // The paper's values (Sec. III-B, III-C, V).
  EXPECT_EQ(d.measures.along_ring_reach, 5);
  EXPECT_EQ(d.measures.across_ring_reach, 2);
  EXPECT_EQ(d.measures.min_distance, 0.05);
  EXPECT_EQ(d.grid.size, 600);
  EXPECT_NEAR(d.grid.max_incline * 180 / std::numbers::pi, 20.5, 1e-12);
}

TEST(TerrainConfigFile, TheShippedCasiaConfigSetsTheVlp16Matrix) {
  auto p = loadTerrainConfig(shipped("casia-vlp16.yaml"));
  ASSERT_TRUE(p) << p.status().message();
  EXPECT_EQ(p->organizer.rings, 16);
  EXPECT_EQ(p->organizer.columns, 1800);
  EXPECT_EQ(p->organizer.ring_source, RingSource::Field);
  EXPECT_EQ(p->measures.along_ring_reach, 5);
}

TEST(TerrainConfigFile, EveryKeyIsRead) {
  test::TempDir dir;
  const std::string path = (dir / "t.yaml").string();
  std::ofstream(path) << kEveryKey;
  auto p = loadTerrainConfig(path);
  ASSERT_TRUE(p) << p.status().message();
  EXPECT_EQ(p->organizer.rings, 4);
  EXPECT_EQ(p->organizer.columns, 900);
  EXPECT_EQ(p->organizer.ring_source, RingSource::Elevation);
  EXPECT_EQ(p->organizer.elevations, (std::vector<double>{-0.2, -0.1, 0.0, 0.1}));
  EXPECT_EQ(p->organizer.elevation_tolerance, 0.02);
  EXPECT_EQ(p->organizer.firing_order.min_ring_points, 50u);
  EXPECT_EQ(p->organizer.firing_order.ring_end_drop, 0.5f);
  EXPECT_EQ(p->measures.along_ring_reach, 3);
  EXPECT_EQ(p->measures.across_ring_reach, 1);
  EXPECT_EQ(p->measures.min_distance, 0.04);
  EXPECT_EQ(p->measures.smoothing_half_window, 2);
  EXPECT_FALSE(p->measures.scale_along_ring_reach);
  EXPECT_EQ(p->measures.reach_margin, 1.5);
  EXPECT_EQ(p->measures.max_along_ring_reach, 20);
  EXPECT_EQ(p->grid.resolution, 0.2);
  EXPECT_EQ(p->grid.size, 300);
  EXPECT_EQ(p->grid.max_step_height, 0.25);
  EXPECT_EQ(p->grid.max_incline, 0.3);
  EXPECT_FALSE(p->ground.enabled);
  ASSERT_EQ(p->ground.zones.size(), 2u);
  EXPECT_EQ(p->ground.zones[0].min_range, 1.0);
  EXPECT_EQ(p->ground.zones[1].min_range, 5.0);
  EXPECT_EQ(p->ground.zones[0].rings, 3);
  EXPECT_EQ(p->ground.zones[1].rings, 2);
  EXPECT_EQ(p->ground.zones[0].sectors, 8);
  EXPECT_EQ(p->ground.zones[1].sectors, 24);
  EXPECT_EQ(p->ground.max_range, 40.0);
  EXPECT_EQ(p->ground.sensor_height, 0.8);
  EXPECT_EQ(p->ground.seed_floor, -1.5);
  EXPECT_EQ(p->ground.lowest_points, 15);
  EXPECT_EQ(p->ground.seed_threshold, 0.1);
  EXPECT_EQ(p->ground.thickness, 0.08);
  EXPECT_EQ(p->ground.iterations, 2);
  EXPECT_EQ(p->ground.min_points, 12);
  EXPECT_EQ(p->ground.min_uprightness, 0.9);
  EXPECT_EQ(p->class_map.resolution, 0.25);
  EXPECT_EQ(p->class_map.size, 200);
  EXPECT_EQ(p->class_map.update_distance, 1.5);
  EXPECT_EQ(p->class_map.min_points, 6);
  EXPECT_EQ(p->class_map.lock_views, 7);
  EXPECT_EQ(p->class_map.lock_probability, 0.8);
  EXPECT_EQ(p->class_map.reset_period, 30.0);
  EXPECT_EQ(p->forest.trees, 9);
  EXPECT_EQ(p->forest.max_depth, 12);
  EXPECT_EQ(p->forest.active_vars, 3);
  EXPECT_EQ(p->forest.min_sample_count, 40);
}

TEST(TerrainConfigFile, UnknownKeyIsBadInputNamingFileLineAndKey) {
  test::TempDir dir;
  const std::string path = (dir / "bad.yaml").string();
  std::ofstream(path) << "measures:\n  along_ring_reach: 5\n  acros_ring_reach: 2\n";
  auto p = loadTerrainConfig(path);
  ASSERT_FALSE(p);
  EXPECT_EQ(p.status().code(), StatusCode::BadInput);
  const std::string m = p.status().message();
  EXPECT_NE(m.find(path), std::string::npos) << m;
  EXPECT_NE(m.find("line 3"), std::string::npos) << m;
  EXPECT_NE(m.find("acros_ring_reach"), std::string::npos) << m;
  std::ofstream(path, std::ios::trunc) << "grids:\n  size: 600\n";
  p = loadTerrainConfig(path);
  ASSERT_FALSE(p);
  EXPECT_NE(p.status().message().find("grids"), std::string::npos) << p.status().message();
  auto absent = loadTerrainConfig((dir / "absent.yaml").string());
  ASSERT_FALSE(absent);
  EXPECT_EQ(absent.status().code(), StatusCode::NotFound);
}

TEST(TerrainConfigFile, ValuesOutsideTheirDocumentedRangeAreRefused) {
  test::TempDir dir;
  const std::string path = (dir / "t.yaml").string();
  test::expectRefusedNamingKey(
      path,
      {
          {"organizer:\n  rings: 0\n", "organizer.rings"},
          {"organizer:\n  rings: 257\n", "organizer.rings"},
          {"organizer:\n  columns: 0\n", "organizer.columns"},
          {"organizer:\n  ring_source: ring\n", "organizer.ring_source"},
          {"organizer:\n  ring_source: elevation\n", "organizer.elevations"},
          {"organizer:\n  rings: 2\n  ring_source: elevation\n  elevations: [0.1]\n", "organizer.elevations"},
          {"organizer:\n  elevations: [2.0]\n", "organizer.elevations"},
          {"organizer:\n  elevation_tolerance: -0.1\n", "organizer.elevation_tolerance"},
          {"organizer:\n  min_ring_points: 0\n", "organizer.min_ring_points"},
          {"organizer:\n  ring_end_drop: 0\n", "organizer.ring_end_drop"},
          {"measures:\n  along_ring_reach: -1\n", "measures.along_ring_reach"},
          {"measures:\n  along_ring_reach: 256\n", "measures.along_ring_reach"},
          {"measures:\n  across_ring_reach: -1\n", "measures.across_ring_reach"},
          {"measures:\n  min_distance: 0\n", "measures.min_distance"},
          {"measures:\n  smoothing_half_window: -1\n", "measures.smoothing_half_window"},
          {"measures:\n  reach_margin: 0\n", "measures.reach_margin"},
          {"measures:\n  along_ring_reach: 10\n  max_along_ring_reach: 9\n", "measures.max_along_ring_reach"},
          {"grid:\n  resolution: 0\n", "grid.resolution"},
          {"grid:\n  size: 10001\n", "grid.size"},
          {"grid:\n  max_step_height: -0.05\n", "grid.max_step_height"},
          {"grid:\n  max_incline: 1.6\n", "grid.max_incline"},
          {"grid: 3\n", "grid"},
          {"ground:\n  zone_min_ranges: [1.0, 1.0]\n  zone_rings: [1, 1]\n  zone_sectors: [1, 1]\n",
           "ground.zone_min_ranges"},
          {"ground:\n  zone_min_ranges: [1.0]\n", "ground.zone_min_ranges"},
          {"ground:\n  zone_min_ranges: [1.0]\n  zone_rings: [1.5]\n  zone_sectors: [4]\n",
           "ground.zone_rings"},
          {"ground:\n  zone_min_ranges: [1.0]\n  zone_rings: [1]\n  zone_sectors: [0]\n",
           "ground.zone_sectors"},
          {"ground:\n  zone_min_ranges: [-1.0]\n  zone_rings: [1]\n  zone_sectors: [1]\n",
           "ground.zone_min_ranges"},
          {"ground:\n  zone_min_ranges: [1.0]\n  zone_rings: [10000]\n  zone_sectors: [11]\n",
           "ground.zone_sectors"},  // 110,000 bins
          {"ground:\n  max_range: 41.0\n", "ground.max_range"},
          {"ground:\n  sensor_height: 0\n", "ground.sensor_height"},
          {"ground:\n  seed_floor: 0.5\n", "ground.seed_floor"},
          {"ground:\n  lowest_points: 0\n", "ground.lowest_points"},
          {"ground:\n  seed_threshold: 0\n", "ground.seed_threshold"},
          {"ground:\n  thickness: 0\n", "ground.thickness"},
          {"ground:\n  iterations: -1\n", "ground.iterations"},
          {"ground:\n  min_points: 2\n", "ground.min_points"},
          {"ground:\n  min_uprightness: 1.1\n", "ground.min_uprightness"},
          {"class_map:\n  resolution: 0\n", "class_map.resolution"},
          {"class_map:\n  size: 0\n", "class_map.size"},
          {"class_map:\n  update_distance: 0\n", "class_map.update_distance"},
          {"class_map:\n  min_points: 2\n", "class_map.min_points"},
          {"class_map:\n  lock_views: -1\n", "class_map.lock_views"},
          {"class_map:\n  lock_probability: 1.5\n", "class_map.lock_probability"},
          {"class_map:\n  reset_period: 0\n", "class_map.reset_period"},
          {"forest:\n  trees: 0\n", "forest.trees"},
          {"forest:\n  max_depth: 0\n", "forest.max_depth"},
          {"forest:\n  active_vars: 6\n", "forest.active_vars"},
          {"forest:\n  min_sample_count: 0\n", "forest.min_sample_count"},
      },
      loadTerrainConfig);
}

TEST(TerrainConfigFile, MutatedFilesLoadOrNameTheKey) {
  test::TempDir dir;
  EXPECT_GT(test::checkYamlMutations(kEveryKey, dir.path(), "terrain.yaml", loadTerrainConfig), 150);
}

TEST(TerrainConfigFile, TheLoadedParametersBuildEveryAlgorithm) {
  // A loaded file never makes a constructor throw: the loader's ranges are the constructors' ranges.
  test::TempDir dir;
  const std::string path = (dir / "edge.yaml").string();
  std::ofstream(path)
      << "measures:\n  along_ring_reach: 255\n  max_along_ring_reach: 255\n  across_ring_reach: 0\n"
         "  smoothing_half_window: 0\ngrid:\n  size: 1\n  resolution: 100\n"
         "ground:\n  zone_min_ranges: [0]\n  zone_rings: [1]\n  zone_sectors: [1]\n  max_range: 0.001\n"
         "  seed_floor: 0\n  lowest_points: 1\n  iterations: 0\n  min_points: 3\n  min_uprightness: 0\n";
  auto p = loadTerrainConfig(path);
  ASSERT_TRUE(p) << p.status().message();
  EXPECT_NO_THROW(ScanOrganizer{p->organizer});
  EXPECT_NO_THROW(GeometricMeasures{p->measures});
  EXPECT_NO_THROW(StepObstacleGrid{p->grid});
  EXPECT_NO_THROW(ConcentricZoneGround{p->ground});
  EXPECT_NO_THROW(TerrainFeatureGrid{p->class_map});
  EXPECT_NO_THROW(TerrainClassMap{p->class_map});
}

}  // namespace
}  // namespace tread
