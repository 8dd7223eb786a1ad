#pragma once
/// @file TerrainParams.hpp
/// Every parameter of the 3D obstacle detection and the terrain-class map, as terrain.yaml holds them
/// (terrain/config/terrain.yaml documents the keys, doc/terrain3d.md the algorithms and ranges).

#include "tread/terrain/ConcentricZoneGround.hpp"
#include "tread/terrain/GeometricMeasures.hpp"
#include "tread/terrain/ScanOrganizer.hpp"
#include "tread/terrain/StepObstacleGrid.hpp"
#include "tread/terrain/TerrainFeatureGrid.hpp"
#include "tread/terrain/TerrainForest.hpp"

namespace tread {

/// The organizer, the measures, the obstacle grid, the ground planes, the terrain-class map and its forest. The defaults are the
/// shipped terrain.yaml (KITTI's HDL-64E).
struct TerrainParams {
  OrganizerParams organizer;
  MeasureParams measures;
  StepGridParams grid;
  GroundParams ground;
  ClassMapParams class_map;
  ForestParams forest;
};

}  // namespace tread
