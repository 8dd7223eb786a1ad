#include "tread/runtime/BoundaryPicker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "tread/core/NumberText.hpp"
#include "tread/runtime/FixedMaterialSource.hpp"
#include "tread/runtime/MaterialSource.hpp"
#include "tread/svdd/BoundaryTightness.hpp"

namespace tread {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
// A robot that moved less than this drove over nothing it saw (as `tread collect`).
constexpr double kMinDistance = 0.05;  // [m]

bool sameFeatures(const BoundaryModelEntry& a, const BoundaryModelEntry& b) {
  if (a.scales.size() != b.scales.size()) return false;
  for (size_t k = 0; k < a.scales.size(); ++k)
    if (a.scales[k].name != b.scales[k].name || a.scales[k].transform != b.scales[k].transform) return false;
  return true;
}

/// Whether the accepted volumes of `kind` can be compared over `which` (tightestBoundary's rule: every one
/// has that model, with the same features, and a finite volume).
bool comparable(const std::vector<Boundary>& boundaries, const std::vector<size_t>& which,
                BoundaryKind kind) {
  const BoundaryModelEntry& first = boundaries[which.front()].manifest().entry(kind);
  for (size_t i : which) {
    const BoundaryModelEntry& e = boundaries[i].manifest().entry(kind);
    if (!e.present || !sameFeatures(e, first) || !std::isfinite(acceptedVolume(e))) return false;
  }
  return true;
}

}  // namespace

double AcceptanceCount::acceptance() const {
  return beams > 0 ? static_cast<double>(accepted) / static_cast<double>(beams) : kNan;
}

double AcceptanceCount::standardError() const {
  if (beams <= 0) return kNan;
  const double p = acceptance();
  return std::sqrt(p * (1.0 - p) / static_cast<double>(beams));
}

BoundaryPicker::BoundaryPicker(std::vector<Boundary> boundaries, BoundaryPickParams params)
    : boundaries_(std::move(boundaries)), params_(params) {
  if (boundaries_.empty()) throw std::invalid_argument("BoundaryPicker: no boundary to pick from");
  if (params_.min_beams < 1 || !(params_.noise_se >= 0.0) || !std::isfinite(params_.noise_se))
    throw std::invalid_argument("BoundaryPicker: min_beams must be >= 1 and noise_se finite and >= 0");
  fits_.resize(boundaries_.size());
  for (size_t i = 0; i < boundaries_.size(); ++i) fits_[i].terrain = boundaries_[i].manifest().key.terrain;
}

void BoundaryPicker::addBeam(const BeamFeatureRow& features, bool d_valid) {
  ++beams_;
  for (size_t i = 0; i < boundaries_.size(); ++i) {
    const Boundary& b = boundaries_[i];
    // The runtime's rule (SvddBeamClassifier, SvddModelChoice::Auto).
    const bool moving = d_valid && b.has(BoundaryKind::Moving);
    if (!moving && !b.has(BoundaryKind::SingleScan)) continue;
    const BoundaryKind kind = moving ? BoundaryKind::Moving : BoundaryKind::SingleScan;
    const bool accepted = b.score(kind, features) >= 0.0;
    AcceptanceCount& model = moving ? fits_[i].moving : fits_[i].single_scan;
    ++model.beams;
    model.accepted += accepted;
    ++fits_[i].total.beams;
    fits_[i].total.accepted += accepted;
  }
}

void BoundaryPicker::addSamples(const std::vector<Sample>& samples) {
  for (const Sample& s : samples) addBeam(s.features, s.d_valid != 0);
}

BoundaryPick BoundaryPicker::result() const {
  BoundaryPick out;
  out.fits = fits_;
  out.footprint_beams = beams_;
  for (TerrainFit& f : out.fits) f.volume = kNan;
  out.too_short = beams_ < params_.min_beams;
  // The highest acceptance, then every boundary within noise of it.
  std::optional<size_t> best;
  for (size_t i = 0; i < fits_.size(); ++i)
    if (fits_[i].total.beams > 0 && (!best || fits_[i].total.acceptance() > fits_[*best].total.acceptance()))
      best = i;
  if (!best) return out;
  const AcceptanceCount& top = fits_[*best].total;
  for (size_t i = 0; i < fits_.size(); ++i) {
    const AcceptanceCount& c = fits_[i].total;
    if (c.beams == 0) continue;
    const double se = std::hypot(top.standardError(), c.standardError());
    if (top.acceptance() - c.acceptance() <= params_.noise_se * se) out.within_noise.push_back(i);
  }
  // Tightness is compared in one model kind over the whole tied set, as tightestBoundary does.
  for (BoundaryKind kind : kBoundaryKinds) {
    if (!comparable(boundaries_, out.within_noise, kind)) continue;
    out.volume_kind = boundaryKindName(kind);
    for (size_t i = 0; i < boundaries_.size(); ++i)
      out.fits[i].volume = acceptedVolume(boundaries_[i].manifest().entry(kind));
    break;
  }
  size_t pick = *best;
  if (!out.volume_kind.empty())
    for (size_t i : out.within_noise)
      if (out.fits[i].volume < out.fits[pick].volume) pick = i;
  if (!out.too_short) out.pick = pick;
  return out;
}

Expected<FootprintDrive> collectFootprintBeams(BagReplay& replay, ScanPipeline& pipeline,
                                               const FootprintCollectorConfig& config) {
  if (replay.reader().odomTopic().empty())
    return Status::badInput(replay.path() + ": has no odometry topic (nav_msgs/Odometry): the footprint " +
                            "beams need the robot's motion to know which beams it drove over");
  // One material everywhere: the pick asks which stored terrain this drive is.
  FootprintCollector collector(config, std::make_shared<FixedMaterialSource>("drive"));
  replay.onOdometry([&](const OdometrySample& o) {
    collector.onPose(o.pose.stamp_ns, {o.pose.x, o.pose.y, o.pose.yaw},
                     pipeline.odometry().distanceAt(o.pose.stamp_ns));
  });
  Status s = replay.run(pipeline, [&](const ScanResult& r, const SensorLogEvent&) {
    collector.addScan(r, 0);
    return Status::ok();
  });
  replay.onOdometry(nullptr);
  if (!s) return s;
  collector.finish();
  if (replay.odometryMessages() == 0)
    return Status::badInput(replay.path() + ": has no odometry messages: the footprint beams need the " +
                            "robot's motion");
  FootprintDrive drive;
  drive.stats = collector.stats();
  if (drive.stats.distance < kMinDistance)
    return Status::badInput(replay.path() + ": the robot never moves (drove " +
                            messageText(drive.stats.distance) + " m, less than " + messageText(kMinDistance) +
                            " m): it drove over nothing it saw");
  drive.samples = collector.takeSamples();
  return drive;
}

}  // namespace tread
