#pragma once
/// @file TruthObjects.hpp
/// The scene's objects as the simulator's truth lists them (BAG/truth/objects.yaml, doc/simulator.md): what
/// each is, how high, where it stands and whether it is an obstacle for the scene's robot.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "tread/sim/Scene.hpp"
#include "tread/sim/SceneGeometry.hpp"

namespace tread {

/// One placed obstacle of a scene (Scene::obstacles, same order and index).
struct TruthObject {
  int id = 0;                              ///< index into Scene::obstacles
  std::string type;                        ///< obstacleTypeName: box, wall, stairs_down, ...
  double height = 0.0;                     ///< nominal height (+) or depth (-) [m], as the per-beam truth
  bool obstacle = false;                   ///< an obstacle for the scene's robot (the per-beam rule)
  std::vector<Eigen::Vector2d> footprint;  ///< convex outline in the world frame, counter-clockwise [m]
};

/// Every object of the scene. `obstacle` applies SceneGeometry::classify, the rule of the per-beam truth, to
/// top-surface points on a grid over each of the object's pieces (at most 24 x 24 per piece, the outline
/// included): the object is an obstacle where any of them is. A piece wholly covered by a later object says
/// nothing for this one.
std::vector<TruthObject> truthObjects(const Scene& scene, const SceneGeometry& geometry);

/// BAG/truth/objects.yaml: the robot the truth was made for (name, footprint, wheel_radius, max_speed,
/// max_decel, reaction_time) and the objects (doc/simulator.md, "Ground truth").
std::string truthObjectsYaml(const Scene& scene, const std::vector<TruthObject>& objects);

}  // namespace tread
