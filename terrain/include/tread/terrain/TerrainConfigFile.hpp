#pragma once
/// @file TerrainConfigFile.hpp
/// terrain.yaml: the parameters of the basic 3D obstacle detection (terrain/config/terrain.yaml documents the
/// keys and their accepted ranges, doc/terrain3d.md the algorithms).

#include <string>

#include "tread/core/Status.hpp"
#include "tread/terrain/TerrainParams.hpp"

namespace tread {

/// Reads a terrain configuration; absent keys keep the TerrainParams defaults.
/// @return BadInput naming the file, line and key for an unknown key, a wrong type or shape, or a value out
/// of
///   its documented range (also: elevations missing or not one per ring with ring_source elevation, and
///   max_along_ring_reach below along_ring_reach); NotFound if the file is absent.
Expected<TerrainParams> loadTerrainConfig(const std::string& path);

}  // namespace tread
