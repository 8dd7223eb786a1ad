#include "tread/runtime/SvddBeamClassifier.hpp"

#include <cmath>
#include <limits>

namespace tread {

Expected<SvddModelChoice> parseSvddModelChoice(const std::string& name) {
  if (name == "auto") return SvddModelChoice::Auto;
  if (name == "moving") return SvddModelChoice::MovingOnly;
  if (name == "single_scan") return SvddModelChoice::SingleScanOnly;
  return Status::badInput("--model: unknown model '" + name + "' (known: auto, moving, single_scan)");
}

SvddBeamClassifier::SvddBeamClassifier(std::vector<Boundary> boundaries, MaterialSource material,
                                       SvddModelChoice choice)
    : boundaries_(std::move(boundaries)), material_(std::move(material)), choice_(choice) {}

void SvddBeamClassifier::classify(const ScanResult& scan, BeamDecisions& out) {
  const BeamFeatures& f = scan.features;
  const int n = f.size();
  out.label.assign(static_cast<size_t>(n), labelCode(PredictedLabel::Unknown));
  out.score.assign(static_cast<size_t>(n), std::numeric_limits<float>::quiet_NaN());
  for (int b = 0; b < n; ++b) {
    if (!f.valid[b]) continue;
    int material = 0;
    if (material_) {
      const Eigen::Vector3f& p = scan.point_odom[static_cast<size_t>(b)];
      material = std::isfinite(p.x()) ? material_(p.x(), p.y()) : -1;
    }
    if (material < 0 || material >= static_cast<int>(boundaries_.size())) {
      ++unknown_material_;
      continue;
    }
    const Boundary& boundary = boundaries_[static_cast<size_t>(material)];
    const bool moving =
        choice_ != SvddModelChoice::SingleScanOnly && f.d_valid[b] && boundary.has(BoundaryKind::Moving);
    if (!moving && (choice_ == SvddModelChoice::MovingOnly || !boundary.has(BoundaryKind::SingleScan)))
      continue;  // no model for this beam: unknown
    const double s = boundary.score(moving ? BoundaryKind::Moving : BoundaryKind::SingleScan,
                                    sampleFeatures(f, static_cast<size_t>(b)));
    ++(moving ? moving_ : single_scan_);
    out.score[static_cast<size_t>(b)] = static_cast<float>(s);
    out.label[static_cast<size_t>(b)] =
        labelCode(s >= 0.0 ? PredictedLabel::Traversable : PredictedLabel::Obstacle);
  }
}

}  // namespace tread
