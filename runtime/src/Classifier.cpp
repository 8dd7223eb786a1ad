#include "tread/runtime/Classifier.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace tread {
namespace {

ScanPipelineConfig withFeatures(ScanPipelineConfig config, const BeamClassifier* classifier) {
  if (!classifier) throw std::invalid_argument("Classifier: no beam classifier");
  config.compute_features = classifier->needsFeatures();
  return config;
}

}  // namespace

Classifier::Classifier(SensorModel sensor, ScanPipelineConfig config,
                       std::unique_ptr<BeamClassifier> classifier, ClassifierParams params)
    : params_(params),
      classifier_(std::move(classifier)),
      pipeline_(std::make_unique<ScanPipeline>(sensor, withFeatures(std::move(config), classifier_.get()))),
      drops_(sensor, sensor.mount(), params.drops),
      grid_(params.grid),
      floor_offsets_(MaterialFloorOffsetsParams{params.grid.floor_offset_time_constant}) {
  if (Status s = validateLevelParams(params_.levels); !s) throw std::invalid_argument(s.message());
}

Status Classifier::setCalibration(const MountPose& mount, std::vector<double> range_bias) {
  if (Status s = pipeline_->setCalibration(mount, std::move(range_bias)); !s) return s;
  drops_ = DropDetector(pipeline_->sensor(), mount, params_.drops);
  return Status::ok();
}

void Classifier::setProblemCallback(ProblemCallback callback) {
  on_problem_ = callback;
  pipeline_->setProblemCallback(std::move(callback));
}

Status Classifier::onScan(const LaserScan& scan, int64_t log_time_ns) {
  last_classified_ = false;
  const Status s = pipeline_->onScan(scan, result_, log_time_ns);
  if (!s) {
    // A repeated stamp under RepeatedStamp::Error is the user's chosen policy: stop. A scan the pipeline
    // cannot bin (another beam count or angle grid) is a faulty scan in good data: unknown, counted.
    if (!result_.unbinnable) return s;
    rejectScan(scan, s, log_time_ns);
    return Status::ok();
  }
  if (!result_.skipped) classifyResult();
  return Status::ok();
}

Status Classifier::onSensorPoints(int64_t stamp_ns, std::span<const Eigen::Vector3f> points,
                                  std::span<const uint8_t> valid) {
  last_classified_ = false;
  if (Status s = pipeline_->onSensorPoints(stamp_ns, points, valid, result_); !s) return s;
  classifyResult();
  return Status::ok();
}

void Classifier::rejectScan(const LaserScan& scan, const Status& why, int64_t log_time_ns) {
  ++stats_.rejected_scans;
  stats_.beams += static_cast<int64_t>(scan.ranges.size());
  stats_.unknown += static_cast<int64_t>(scan.ranges.size());
  // Said once, then counted (ClassifierStats::rejected_scans): a bag whose every scan is off the grid would
  // otherwise print a line per scan.
  if (on_problem_ && stats_.rejected_scans == 1)
    on_problem_({PipelineProblem::Kind::AngleGridOffset, scan.stamp_ns != 0 ? scan.stamp_ns : log_time_ns,
                 "scan rejected, its beams are unknown: " + why.message() +
                     " (said once; the run counts every rejected scan)"});
}

void Classifier::addHeightsToGrid() {
  // Each beam's height above the scan line's robust floor line, with the range noise along the beam's
  // vertical direction (sigma_h,i = sigma |d_z,i|, doc/svdd.md) and the attitude error times its reach as
  // its standard deviation: a far, grazing beam has a small sigma_h but not a small error.
  // The line leaves out what each beam's floor material is learned to read above the support plane, so a
  // box on a floor that reads high is measured from where the floor is (MaterialFloorOffsets.hpp).
  floor_offsets_.offsetsOf(decisions_.material, beam_offsets_);
  if (!scan_line_.heightsAboveLine(result_.points, heights_, beam_offsets_)) return;
  floor_offsets_.update(result_.stamp_ns, result_.points, heights_, decisions_.material, beam_offsets_,
                        scan_line_.slope());
  const size_t n = std::min(heights_.size(), result_.vertical_component.size());
  sigmas_.assign(heights_.size(), std::numeric_limits<float>::quiet_NaN());
  const double range_sigma = pipeline_->sensor().rangeNoiseSigma();
  // A sensor description without range noise gives no weights: its beams stay out of the test, as before
  // the attitude term (which alone would make near beams look sub-millimetre precise).
  if (!(range_sigma > 0.0)) return;
  const MountPose& mount = pipeline_->mount();
  for (size_t b = 0; b < n; ++b) {
    const Eigen::Vector3f& q = result_.points.point[b];
    const double reach = std::hypot(q.x() - mount.x, q.y() - mount.y);
    sigmas_[b] = static_cast<float>(
        heightSigma(range_sigma, result_.vertical_component[b], reach, params_.grid.height_attitude_sigma));
  }
  grid_.addHeights(result_.stamp_ns, result_.point_odom, heights_, sigmas_);
}

void Classifier::classifyResult() {
  classifier_->classify(result_, decisions_);
  assignLevels(decisions_, params_.levels);
  ++stats_.scans;
  for (size_t b = 0; b < decisions_.label.size(); ++b) {
    ++stats_.beams;
    const auto label = static_cast<PredictedLabel>(decisions_.label[b]);
    stats_.traversable += label == PredictedLabel::Traversable;
    stats_.obstacle += label == PredictedLabel::Obstacle;
    stats_.unknown += label == PredictedLabel::Unknown;
    const auto level = static_cast<TraversabilityLevel>(decisions_.level[b]);
    stats_.safe += level == TraversabilityLevel::Safe;
    stats_.risky += level == TraversabilityLevel::Risky;
    stats_.obstacle_level += level == TraversabilityLevel::Obstacle;
  }
  // Time started over (a looped log, a restarted driver): the window's evidence and its decay belong to the
  // stretch before.
  if (pipeline_->stats().restarts != pipeline_restarts_) {
    grid_.clearWindow();
    floor_offsets_.clear();
    pipeline_restarts_ = pipeline_->stats().restarts;
  }
  if (result_.has_pose) {
    const Eigen::Vector2d robot(result_.pose.x, result_.pose.y);
    grid_.addScan(result_.stamp_ns, robot, result_.point_odom, decisions_);
    if (grid_.hasHeightTest()) addHeightsToGrid();
    drops_.detect(result_, drop_points_);
    for (const Eigen::Vector2d& p : drop_points_) grid_.addDrop(result_.stamp_ns, p.x(), p.y());
    stats_.drops += static_cast<int64_t>(drop_points_.size());
  }
  last_classified_ = true;
  if (on_result_) on_result_(result_, decisions_);
}

}  // namespace tread
