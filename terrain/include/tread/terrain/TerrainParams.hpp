#pragma once
/// @file TerrainParams.hpp
/// Every parameter of the basic 3D obstacle detection, as terrain.yaml holds them
/// (terrain/config/terrain.yaml documents the keys, doc/terrain3d.md the algorithms and ranges).

#include "tread/terrain/GeometricMeasures.hpp"
#include "tread/terrain/ObstacleGrid.hpp"
#include "tread/terrain/ScanOrganizer.hpp"

namespace tread {

/// The organizer, the measures and the grid. The defaults are the shipped terrain.yaml (KITTI's HDL-64E).
struct TerrainParams {
  OrganizerParams organizer;
  MeasureParams measures;
  GridParams grid;
};

}  // namespace tread
