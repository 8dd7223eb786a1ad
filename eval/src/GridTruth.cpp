#include "tread/eval/GridTruth.hpp"

#include <filesystem>

#include "tread/yaml/YamlMapReader.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

// Plausibility bounds of objects.yaml, as the robot description's (doc/descriptions.md).
constexpr double kMaxCoordinate = 1e5;  // world coordinates [m]
constexpr double kMaxHeight = 100.0;    // object heights and depths [m]

fs::path truthDir(const std::string& dir) {
  const fs::path d(dir);
  if (fs::exists(d / "labels.tbt")) return d;
  return d / "truth";
}

// Convex with a non-zero area, either orientation: the evaluator's overlap test separates convex outlines.
bool isConvex(const std::vector<Eigen::Vector2d>& p) {
  int sign = 0;
  const size_t n = p.size();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d a = p[(i + 1) % n] - p[i], b = p[(i + 2) % n] - p[(i + 1) % n];
    const double c = a.x() * b.y() - a.y() * b.x();
    if (c == 0.0) continue;
    const int s = c > 0.0 ? 1 : -1;
    if (sign != 0 && s != sign) return false;
    sign = s;
  }
  return sign != 0;
}

std::vector<Eigen::Vector2d> readPolygon(YamlMapReader& r, const std::string& key, double bound) {
  std::vector<Eigen::Vector2d> out;
  if (!r.has(key)) r.fail(key, "is missing");
  for (const auto& t : r.getDoubleTuples(key, 2, closedRange(-bound, bound))) out.emplace_back(t[0], t[1]);
  if (r.status().isOk() && (out.size() < 3 || !isConvex(out)))
    r.fail(key, "must be a convex polygon of at least three [x, y] points");
  return out;
}

Status readObjects(const std::string& file, GridTruth& truth) {
  auto node = loadYamlFile(file);
  if (!node) return node.status();
  YamlMapReader r(*node, file);
  r.getChoice("frame", "world", {"world"});
  auto rr = r.childReader("robot");
  RobotModel& robot = truth.robot;
  robot.name = rr.requireString("name");
  robot.footprint = readPolygon(rr, "footprint", kMaxCoordinate);
  robot.wheel_radius = rr.requireDouble("wheel_radius", positiveRange(kMaxHeight));
  robot.max_speed = rr.requireDouble("max_speed", positiveRange(kMaxHeight));
  robot.max_decel = rr.requireDouble("max_decel", positiveRange(kMaxHeight));
  robot.reaction_time = rr.requireDouble("reaction_time", closedRange(0.0, kMaxHeight));
  if (Status s = rr.finish(); !s.isOk()) return r.status().isOk() ? s : r.status();
  const YAML::Node objects = r.child("objects");
  if (!objects || !objects.IsSequence()) r.fail("objects", "must be a list of {id, type, height, ...}");
  if (!r.status().isOk()) return r.status();
  for (size_t k = 0; k < objects.size(); ++k) {
    YamlMapReader o(objects[k], file, "objects[" + std::to_string(k) + "]");
    GridTruthObject obj;
    obj.id = o.getInt("id", 0, 0, 1 << 30);
    obj.type = o.requireString("type");
    obj.height = o.requireDouble("height", closedRange(-kMaxHeight, kMaxHeight));
    obj.obstacle = o.getBool("obstacle", false);
    if (!o.has("obstacle")) o.fail("obstacle", "is missing");
    obj.footprint = readPolygon(o, "footprint", kMaxCoordinate);
    if (Status s = o.finish(); !s.isOk()) return s;
    truth.objects.push_back(std::move(obj));
  }
  return r.finish();
}

Status readPoses(const std::string& file, GridTruth& truth) {
  auto table = readBeamTable(file);
  if (!table) return table.status();
  const BeamTableHeader& h = table->header;
  if (h.kind != "poses" || h.beam_count != 1)
    return Status::badInput(file + ": not a poses table (kind '" + h.kind + "', " +
                            std::to_string(h.beam_count) + " values per record; expected 'poses', 1)");
  int col[6];
  const char* names[6] = {"x", "y", "yaw", "odom_x", "odom_y", "odom_yaw"};
  for (int k = 0; k < 6; ++k) {
    col[k] = h.columnIndex(names[k]);
    if (col[k] < 0) return Status::badInput(file + ": no column '" + names[k] + "'");
  }
  for (const BeamTableRecord& rec : table->records) {
    GridTruthPose p;
    p.stamp_ns = rec.stamp_ns;
    for (int k = 0; k < 3; ++k) {
      p.world[k] = rec.columns[static_cast<size_t>(col[k])][0];
      p.odom[k] = rec.columns[static_cast<size_t>(col[k + 3])][0];
    }
    if (!p.world.allFinite() || !p.odom.allFinite())
      return Status::badInput(file + ": pose at stamp " + std::to_string(p.stamp_ns) + " is not finite");
    if (!truth.poses.empty() && p.stamp_ns <= truth.poses.back().stamp_ns)
      return Status::badInput(file + ": stamps not increasing at " + std::to_string(p.stamp_ns));
    truth.poses.push_back(p);
  }
  if (truth.poses.size() < 2) return Status::badInput(file + ": fewer than two poses");
  return Status::ok();
}

}  // namespace

Expected<GridTruth> loadGridTruth(const std::string& dir) {
  const fs::path td = truthDir(dir);
  GridTruth truth;
  truth.dir = td.string();
  for (const char* f : {"objects.yaml", "poses.tbt", "labels.tbt"})
    if (!fs::exists(td / f))
      return Status::notFound((td / f).string() +
                              ": missing (simulate again: truth folders gained objects.yaml and poses.tbt)");
  if (Status s = readObjects((td / "objects.yaml").string(), truth); !s.isOk()) return s;
  if (Status s = readPoses((td / "poses.tbt").string(), truth); !s.isOk()) return s;
  const std::string labels = (td / "labels.tbt").string();
  auto table = readBeamTable(labels);
  if (!table) return table.status();
  if (table->header.kind != "truth") return Status::badInput(labels + ": not a truth table");
  for (const char* c : {"class", "hit_x", "hit_y"})
    if (table->header.columnIndex(c) < 0) return Status::badInput(labels + ": no column '" + c + "'");
  truth.labels = std::move(*table);
  return truth;
}

}  // namespace tread
