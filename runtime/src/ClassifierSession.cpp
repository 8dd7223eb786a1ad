#include "tread/runtime/ClassifierSession.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "tread/core/Limits.hpp"
#include "tread/io/MessageConversion.hpp"
#include "tread/io/Nav2MapFile.hpp"
#include "tread/io/StagedFolder.hpp"
#include "tread/runtime/MapOverviewPlot.hpp"

namespace tread {
namespace {

using point_field::kFloat32;
using point_field::kUint8;
constexpr uint32_t kPointStep = 18;       // x y z score (4 x 4 bytes) + label + level
constexpr double kMaxGridRateHz = 100.0;  // above a planner's needs; a full 400 x 400 grid is 160 kB

void put(std::vector<uint8_t>& data, size_t at, float v) {
  std::memcpy(data.data() + at, &v, sizeof v);  // little-endian host (is_bigendian false)
}

}  // namespace

PointCloud2Message labelledPointCloud(const ScanResult& scan, const BeamDecisions& d,
                                      const std::string& frame_id) {
  PointCloud2Message m;
  m.stamp_ns = scan.stamp_ns;
  m.frame_id = frame_id;
  m.height = 1;
  m.is_bigendian = false;
  m.is_dense = true;
  m.point_step = kPointStep;
  m.fields = {{"x", 0, kFloat32, 1},      {"y", 4, kFloat32, 1},    {"z", 8, kFloat32, 1},
              {"score", 12, kFloat32, 1}, {"label", 16, kUint8, 1}, {"level", 17, kUint8, 1}};
  const size_t n = std::min(scan.point_odom.size(), d.label.size());
  m.data.reserve(n * kPointStep);  // one allocation per scan: this runs for every scan the node publishes
  for (size_t b = 0; b < n; ++b) {
    const Eigen::Vector3f& p = scan.point_odom[b];
    if (!p.allFinite()) continue;
    const size_t at = m.data.size();
    m.data.resize(at + kPointStep);
    put(m.data, at, p.x());
    put(m.data, at + 4, p.y());
    put(m.data, at + 8, p.z());
    put(m.data, at + 12, d.score[b]);
    m.data[at + 16] = d.label[b];
    m.data[at + 17] = b < d.level.size() ? d.level[b] : labelCode(TraversabilityLevel::Unknown);
    m.is_dense = m.is_dense && std::isfinite(d.score[b]);
  }
  m.width = static_cast<uint32_t>(m.data.size() / kPointStep);
  m.row_step = m.width * kPointStep;
  return m;
}

OccupancyGridMessage occupancyGridMessage(const OccupancyRaster& raster, int64_t stamp_ns,
                                          const std::string& frame_id) {
  OccupancyGridMessage m;
  m.stamp_ns = stamp_ns;
  m.frame_id = frame_id;
  m.map_load_time_ns = stamp_ns;
  m.resolution = static_cast<float>(raster.resolution);
  m.width = static_cast<uint32_t>(raster.width);
  m.height = static_cast<uint32_t>(raster.height);
  m.origin_position = {raster.origin_x, raster.origin_y, 0.0};
  m.data = raster.values;
  return m;
}

Status writeGridMapFiles(const Classifier& classifier, const std::vector<Eigen::Vector2d>& trajectory,
                         const std::string& dir) {
  // The map is a dense raster over the drive's bounding box: a drive of kilometres would take gigabytes.
  const ObstacleGrid& grid = classifier.grid();
  if (const int64_t cells = grid.globalMapCells(); cells > kMaxSavedMapCells)
    return Status::badInput("the drive's map would be " + std::to_string(cells) + " cells of " +
                            std::to_string(std::lround(grid.params().resolution * 1000.0)) +
                            " mm, over the " + std::to_string(kMaxSavedMapCells) +
                            "-cell bound of a saved map (core/Limits.hpp): use a coarser grid resolution");
  const OccupancyRaster map = grid.globalMap();
  if (map.values.empty()) {
    const ClassifierStats& st = classifier.stats();
    if (!grid.params().global_map)
      return Status::badInput("the runtime configuration has grid.global_map: false, so there is no map");
    if (st.scans == 0)
      return Status::badInput("no scan was classified (" + std::to_string(st.rejected_scans) +
                              " rejected: see the warning), so there is no map");
    if (classifier.pipeline().stats().scans_without_pose >= st.scans)
      return Status::badInput("none of the " + std::to_string(st.scans) +
                              " classified scans had an odometry pose, so there is no map");
    return Status::badInput(
        "no beam of the " + std::to_string(st.scans) +
        " classified scans hit a cell of the grid (is the mount right?), so there is no map");
  }
  if (Status s = writeNav2Map(dir + "/map", map); !s) return s;
  return writeMapOverview(dir + "/overview.png", map, trajectory, classifier.params().grid.risky_value);
}

ClassifierSession::ClassifierSession(Classifier& classifier, const ClassifierSessionOptions& options)
    : classifier_(classifier),
      options_(options),
      period_ns_(static_cast<int64_t>(std::llround(1e9 / options.grid_rate_hz))),
      event_period_ns_(static_cast<int64_t>(std::llround(1e9 / options.grid_event_rate_hz))) {}

Expected<std::unique_ptr<ClassifierSession>> ClassifierSession::create(
    Classifier& classifier, const ClassifierSessionOptions& options) {
  if (!(options.grid_rate_hz > 0.0 && options.grid_rate_hz <= kMaxGridRateHz))
    return Status::badInput("grid rate: must lie in (0, 100] Hz");
  if (!(options.grid_event_rate_hz > 0.0 && options.grid_event_rate_hz <= kMaxGridRateHz))
    return Status::badInput("grid event rate: must lie in (0, 100] Hz");
  if (options.frame_id.empty()) return Status::badInput("frame id: must not be empty");
  return std::unique_ptr<ClassifierSession>(new ClassifierSession(classifier, options));
}

void ClassifierSession::onImu(const ImuMessage& imu, int64_t receive_time_ns) {
  classifier_.onImu(toImuSample(imu, receive_time_ns));
  ++stats_.imu;
}

void ClassifierSession::enableHealth(const FootprintHealthParams& params,
                                     std::shared_ptr<const MaterialSource> material, HealthCallback alarm) {
  health_.emplace(params, std::move(material));
  on_alarm_ = std::move(alarm);
}

void ClassifierSession::onOdometry(const OdometryMessage& odometry, int64_t receive_time_ns) {
  const OdometrySample sample = toOdometrySample(odometry, receive_time_ns);
  classifier_.onOdometry(sample);
  ++stats_.odometry;
  if (!health_) return;
  // As `tread classify` does: after the pipeline has the pose, with the path length it holds there.
  const PlanarPose& p = sample.pose;
  health_->onPose(p.stamp_ns, {p.x, p.y, p.yaw}, classifier_.pipeline().odometry().distanceAt(p.stamp_ns));
  for (const HealthAlarm& a : health_->takeAlarms())
    if (on_alarm_) on_alarm_(a);
}

Status ClassifierSession::onScan(const LaserScan& scan, int64_t receive_time_ns) {
  ++stats_.scans;
  if (Status s = classifier_.onScan(scan, receive_time_ns); !s) return s;
  if (!classifier_.lastScanClassified()) return Status::ok();  // skipped (repeated stamp) or rejected
  return emitScan(classifier_.lastScan(), classifier_.lastDecisions());
}

void ClassifierSession::onPointCloud(const PointCloud2Message& cloud, int64_t receive_time_ns) {
  ++stats_.point_clouds;
  if (terrain_) terrain_->onCloud(cloud, receive_time_ns, classifier_);
}

Status ClassifierSession::emitGrid(int64_t stamp_ns) {
  const OccupancyGridMessage grid =
      occupancyGridMessage(classifier_.grid().window(stamp_ns), stamp_ns, options_.frame_id);
  if (on_grid_)
    if (Status s = on_grid_(grid); !s) return s;
  last_grid_ns_ = stamp_ns;
  onsets_published_ = classifier_.grid().obstacleOnsets();
  ++stats_.grids;
  return Status::ok();
}

Status ClassifierSession::saveMap(const std::string& folder) const {
  auto staged = StagedFolder::create(folder);
  if (!staged) return staged.status();
  // Nothing written (no map yet, a failed write): the staged folder goes with it.
  if (Status s = writeGridMapFiles(classifier_, trajectory_, (*staged)->dir()); !s)
    return Status(s.code(), folder + ": " + s.message());
  return (*staged)->commit();
}

Status ClassifierSession::emitScan(const ScanResult& scan, const BeamDecisions& decisions) {
  if (health_) health_->addScan(scan, decisions);
  if (scan.has_pose) trajectory_.emplace_back(scan.pose.x, scan.pose.y);
  if (on_cloud_)
    if (Status s = on_cloud_(labelledPointCloud(scan, decisions, options_.frame_id)); !s) return s;
  ++stats_.clouds;
  // Scan time went back (the pipeline started over: a looped log, a restarted driver): the grid timer too.
  if (scan.stamp_ns < last_scan_ns_) last_grid_ns_ = scan.stamp_ns - period_ns_;
  last_scan_ns_ = scan.stamp_ns;
  // Scan time, not wall time: a replay at any speed and the live robot give the same grids.
  // A new obstacle cell not yet published goes out with the first scan the event rate allows.
  const bool new_obstacle = options_.grid_on_new_obstacle &&
                            classifier_.grid().obstacleOnsets() != onsets_published_ &&
                            scan.stamp_ns - last_grid_ns_ >= event_period_ns_;
  if (stats_.grids == 0 || scan.stamp_ns - last_grid_ns_ >= period_ns_ || new_obstacle)
    return emitGrid(scan.stamp_ns);
  return Status::ok();
}

Status ClassifierSession::finish() {
  if (stats_.clouds > 0 && last_grid_ns_ != last_scan_ns_) return emitGrid(last_scan_ns_);
  return Status::ok();
}

}  // namespace tread
