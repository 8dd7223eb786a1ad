#pragma once
/// @file MaterialSource.hpp
/// Where the terrain material at a point comes from (runtime issue, "Material at a hit point"): one material
/// for the whole run (`--terrain`), material polygons (`--material-map`, MaterialMap) or, on a mixed-sensor
/// robot, the 3D terrain-class map (TerrainClassMaterialSource); FixedMaterialSource.hpp is the one-material
/// source. Collection labels samples with it; the classifier picks the boundary with it.

#include <memory>
#include <string>
#include <vector>

namespace tread {

/// The material at one point and how sure the source is of it.
struct MaterialEstimate {
  int material = -1;         ///< index into MaterialSource::names(); -1: the point has no material
  float probability = 1.0f;  ///< the source's belief in `material`, in [0, 1] (1 for maps and fixed terrain)
};

/// A material lookup in the odometry frame. materialAt() is const and must be safe to call from the scan
/// thread while the source's owner updates it elsewhere (a terrain-class map updates on its own thread).
class MaterialSource {
 public:
  virtual ~MaterialSource() = default;
  /// The material at an odometry-frame point [m]; NaN coordinates (a hit point without odometry) must give
  /// a position-free answer (a fixed terrain) or -1.
  virtual MaterialEstimate materialAt(double x, double y) const = 0;
  /// The material names, indexed by MaterialEstimate::material.
  virtual const std::vector<std::string>& names() const = 0;
  /// An unchanging view to answer one scan's lookups from, so that a source another thread updates is read
  /// once per scan rather than locked per beam (TerrainClassMaterialSource); nullptr, the default, means the
  /// source itself never changes: ask it.
  virtual std::shared_ptr<const MaterialSource> scanView() const { return nullptr; }
  /// Whether a point this source gives no material (-1) is unknown terrain, scored with the tightest stored
  /// boundary and at least risky (doc/runtime.md, "Unknown terrain"): a material map's points outside every
  /// polygon without a default. The default, false: such points are not yet known (a terrain-class map's
  /// unobserved cells) and their beams stay unknown.
  virtual bool pointsWithoutMaterialAreUnknownTerrain() const { return false; }
};

}  // namespace tread
