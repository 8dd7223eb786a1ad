// The scene's objects for BAG/truth/objects.yaml (doc/simulator.md, "Ground truth").
#include "tread/sim/TruthObjects.hpp"
#include "tread/yaml/YamlText.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <yaml-cpp/yaml.h>

namespace tread {
namespace {

// A pole's disc as a polygon: 16 corners on the circle, so the outline holds no point outside the disc.
constexpr int kDiscCorners = 16;
// Samples per side of a piece for the obstacle test: the 1 cm boxes need points within a wheel of their
// edges, a 4 m stair flight no more than 24 x 24 classify calls per tread.
constexpr int kMaxSamplesPerSide = 24;
constexpr double kSampleSpacing = 0.01;  // [m]
// Samples sit this far inside the piece's outline, so that a point on the edge is on the piece.
constexpr double kInset = 1e-4;  // [m]

Eigen::Vector2d toWorld(const SceneObstacle& o, double lx, double ly) {
  const double c = std::cos(o.yaw), s = std::sin(o.yaw);
  return {o.x + c * lx - s * ly, o.y + s * lx + c * ly};
}

std::vector<Eigen::Vector2d> outline(const SceneObstacle& o) {
  std::vector<Eigen::Vector2d> p;
  if (o.type == obstacleTypeName(ObstacleType::Pole)) {
    for (int k = 0; k < kDiscCorners; ++k) {
      const double a = 2.0 * std::numbers::pi * k / kDiscCorners;
      p.push_back(toWorld(o, o.radius * std::cos(a), o.radius * std::sin(a)));
    }
    return p;
  }
  const double hx = o.length / 2.0, hy = o.width / 2.0;
  for (const auto& [lx, ly] : {std::pair{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}})
    p.push_back(toWorld(o, lx, ly));
  return p;
}

// True if a top-surface point of the piece at p is an obstacle by the per-beam rule.
bool obstacleAt(const SceneGeometry& g, const RobotModel& robot, int piece, const Eigen::Vector2d& p) {
  if (g.pieceAt(p) != piece) return false;  // covered by a later piece: not this object's surface
  RayHit hit;
  hit.hit = true;
  hit.point = Eigen::Vector3d(p.x(), p.y(), g.supportHeight(p.x(), p.y()));
  hit.piece = piece;
  hit.face = false;
  return g.classify(hit, robot).obstacle;
}

bool pieceIsObstacle(const SceneGeometry& g, const RobotModel& robot, int index) {
  const ScenePiece& pc = g.pieces()[static_cast<size_t>(index)];
  const double hx = std::max(pc.half_x - kInset, 0.0), hy = std::max(pc.half_y - kInset, 0.0);
  auto samples = [](double half) {
    return std::clamp(static_cast<int>(std::ceil(2.0 * half / kSampleSpacing)) + 1, 2, kMaxSamplesPerSide);
  };
  const int nx = samples(hx), ny = samples(hy);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const double lx = -hx + 2.0 * hx * i / (nx - 1), ly = -hy + 2.0 * hy * j / (ny - 1);
      if (pc.disc && lx * lx + ly * ly > hx * hx) continue;
      const Eigen::Vector2d p =
          pc.centre + Eigen::Vector2d(pc.cos_yaw * lx - pc.sin_yaw * ly, pc.sin_yaw * lx + pc.cos_yaw * ly);
      if (obstacleAt(g, robot, index, p)) return true;
    }
  return false;
}

void emitPolygon(YAML::Emitter& out, const std::vector<Eigen::Vector2d>& polygon) {
  out << YAML::Flow << YAML::BeginSeq;
  for (const auto& p : polygon) out << YAML::Flow << YAML::BeginSeq << p.x() << p.y() << YAML::EndSeq;
  out << YAML::EndSeq;
}

}  // namespace

std::vector<TruthObject> truthObjects(const Scene& scene, const SceneGeometry& geometry) {
  std::vector<TruthObject> objects(scene.obstacles.size());
  for (size_t k = 0; k < scene.obstacles.size(); ++k) {
    const SceneObstacle& o = scene.obstacles[k];
    TruthObject& t = objects[k];
    t.id = static_cast<int>(k);
    t.type = o.type;
    t.footprint = outline(o);
  }
  const auto& pieces = geometry.pieces();
  for (size_t i = 0; i < pieces.size(); ++i) {
    TruthObject& t = objects.at(static_cast<size_t>(pieces[i].obstacle));
    // The nominal height of its pieces, as the per-beam obstacle_height (stairs: the depth of one step).
    if (std::abs(pieces[i].nominal) > std::abs(t.height)) t.height = pieces[i].nominal;
    if (!t.obstacle) t.obstacle = pieceIsObstacle(geometry, scene.robot, static_cast<int>(i));
  }
  return objects;
}

std::string truthObjectsYaml(const Scene& scene, const std::vector<TruthObject>& objects) {
  const RobotModel& r = scene.robot;
  YAML::Emitter out;
  out.SetDoublePrecision(10);
  out << YAML::BeginMap;
  out << YAML::Key << "frame" << YAML::Value << "world";
  out << YAML::Key << "robot" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << YamlText{r.name};
  out << YAML::Key << "footprint" << YAML::Value;
  emitPolygon(out, r.footprint);
  out << YAML::Key << "wheel_radius" << YAML::Value << r.wheel_radius;
  out << YAML::Key << "max_speed" << YAML::Value << r.max_speed;
  out << YAML::Key << "max_decel" << YAML::Value << r.max_decel;
  out << YAML::Key << "reaction_time" << YAML::Value << r.reaction_time;
  out << YAML::EndMap;
  out << YAML::Key << "objects" << YAML::Value << YAML::BeginSeq;
  for (const TruthObject& t : objects) {
    out << YAML::BeginMap;
    out << YAML::Key << "id" << YAML::Value << t.id;
    out << YAML::Key << "type" << YAML::Value << t.type;
    out << YAML::Key << "height" << YAML::Value << t.height;
    out << YAML::Key << "obstacle" << YAML::Value << t.obstacle;
    out << YAML::Key << "footprint" << YAML::Value;
    emitPolygon(out, t.footprint);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace tread
