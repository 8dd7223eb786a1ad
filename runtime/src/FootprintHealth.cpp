#include "tread/runtime/FootprintHealth.hpp"

#include <algorithm>
#include <stdexcept>

namespace tread {

FootprintHealth::FootprintHealth(FootprintHealthParams params, std::shared_ptr<const MaterialSource> material)
    : params_(std::move(params)), collector_(params_.footprint, material) {
  if (!(params_.window_beams >= 1.0) || params_.max_scans == 0)
    throw std::invalid_argument("FootprintHealth: window_beams must be >= 1 and max_scans > 0");
  health_.resize(material ? material->names().size() : 1);
}

void FootprintHealth::onPose(int64_t stamp_ns, const Eigen::Vector3d& pose_xy_yaw, double travelled) {
  collector_.onPose(stamp_ns, pose_xy_yaw, travelled);
  account();
}

void FootprintHealth::addScan(const ScanResult& scan, const BeamDecisions& decisions) {
  collector_.addScan(scan, 0);
  if (!scan.has_pose || !scan.has_features) return;
  // The labels wait for the footprint; the collector forgets uncovered beams after its horizon, and here
  // the oldest scans go once the cap is reached (a robot standing still keeps scanning).
  scans_.push_back({scan.stamp_ns, decisions.label});
  while (scans_.size() > params_.max_scans) scans_.pop_front();
}

void FootprintHealth::account() {
  std::vector<Sample> covered = collector_.takeSamples();
  for (const Sample& s : covered) {
    const auto it = std::lower_bound(scans_.begin(), scans_.end(), s.stamp_ns,
                                     [](const ScanLabels& l, int64_t t) { return l.stamp_ns < t; });
    if (it == scans_.end() || it->stamp_ns != s.stamp_ns || s.bin >= it->label.size()) continue;
    const uint8_t label = it->label[s.bin];
    if (label == labelCode(PredictedLabel::Unknown) || s.material >= health_.size()) continue;
    MaterialHealth& h = health_[s.material];
    const double alarm = label == labelCode(PredictedLabel::Obstacle) ? 1.0 : 0.0;
    ++h.footprint_beams;
    h.false_alarms += alarm > 0.0;
    // The first beams set the average directly, so that it does not start from a flattering zero.
    const double weight = std::max(1.0 / params_.window_beams, 1.0 / static_cast<double>(h.footprint_beams));
    h.recent_rate += weight * (alarm - h.recent_rate);
    if (!h.alarmed && h.footprint_beams >= params_.min_beams && h.recent_rate > params_.alarm_rate) {
      h.alarmed = true;
      alarms_.push_back({static_cast<int>(s.material), s.stamp_ns, h.recent_rate});
    } else if (h.alarmed && h.recent_rate < 0.5 * params_.alarm_rate) {
      h.alarmed = false;
    }
  }
}

std::vector<HealthAlarm> FootprintHealth::takeAlarms() {
  std::vector<HealthAlarm> out;
  out.swap(alarms_);
  return out;
}

}  // namespace tread
