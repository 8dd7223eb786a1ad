#pragma once
/// @file RunBoundaries.hpp
/// The SVDD boundaries of one run, read from the store for a robot, a sensor and the materials a material
/// source names: each material's own boundary where the store holds one, and the tightest stored boundary of
/// the robot and sensor as the fallback for the rest (never another material's boundary silently).

#include <string>
#include <vector>

#include "tread/core/Status.hpp"
#include "tread/runtime/SvddBeamClassifier.hpp"
#include "tread/svdd/BoundaryStore.hpp"

namespace tread {

/// What loadRunBoundaries found.
struct RunBoundaries {
  SvddBoundarySet set;
  std::vector<std::string> missing;  ///< materials without a boundary of their own (they use the fallback)
  std::string fallback_terrain;      ///< the terrain whose boundary is the fallback ("" when none)
};

/// @param store the boundary store. @param robot, sensor the store keys. @param materials the material
///   source's names. @param expect what every boundary must match (beam table, feature configuration).
/// @param no_material_needs_fallback the source may give points no material that are unknown terrain
///   (MaterialSource::pointsWithoutMaterialAreUnknownTerrain): the fallback is loaded even when every
///   named material has its own boundary.
/// @return BadInput when the store holds no boundary at all for the robot and sensor (naming them and the
///   materials asked for), when no stored boundaries are comparable for the fallback while one is needed,
///   or what Boundary::load returns for a stored boundary that does not fit this run.
Expected<RunBoundaries> loadRunBoundaries(const BoundaryStore& store, const std::string& robot,
                                          const std::string& sensor,
                                          const std::vector<std::string>& materials,
                                          const BoundaryExpectations& expect,
                                          bool no_material_needs_fallback = false);

}  // namespace tread
