#include "tread/runtime/SvddBeamClassifier.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace tread {

Expected<SvddModelChoice> parseSvddModelChoice(const std::string& name) {
  if (name == "auto") return SvddModelChoice::Auto;
  if (name == "moving") return SvddModelChoice::MovingOnly;
  if (name == "single_scan") return SvddModelChoice::SingleScanOnly;
  return Status::badInput("--model: unknown model '" + name + "' (known: auto, moving, single_scan)");
}

double svddFarFieldDepth(const SvddModel& model) {
  // score = R^2 - F(z) = 2 f(z) / sum(a) with f(z) = sum_i a_i K(z, x_i) - rho: far from every support
  // vector K -> 0, so the score tends to -2 rho / sum(a). A degenerate model (rho <= 0) falls back to R^2.
  const double depth = 2.0 * model.rho() / model.sumCoefficients();
  return std::isfinite(depth) && depth > 0.0 ? depth : std::max(model.radiusSquared(), 1e-12);
}

double svddNormalisedMargin(const SvddModel& model, double score) {
  // NaN takes this branch too and stays NaN: no margin, so no grid evidence and no level from it.
  if (!(score >= 0.0)) return score / svddFarFieldDepth(model);
  // A centre outside the boundary (two modes) has no inside scale of its own: the outside's is kept.
  const double inside = model.centreDepth() > 0.0 ? model.centreDepth() : svddFarFieldDepth(model);
  return std::min(1.0, score / inside);
}

SvddBeamClassifier::SvddBeamClassifier(SvddBoundarySet boundaries,
                                       std::shared_ptr<const MaterialSource> material, SvddModelChoice choice,
                                       LevelParams levels)
    : boundaries_(std::move(boundaries)), material_(std::move(material)), choice_(choice), levels_(levels) {
  if (!material_) throw std::invalid_argument("SvddBeamClassifier: no material source");
  if (material_->names().size() != boundaries_.by_material.size())
    throw std::invalid_argument("SvddBeamClassifier: one boundary entry per material name is needed");
  const bool all = std::all_of(boundaries_.by_material.begin(), boundaries_.by_material.end(),
                               [](const auto& b) { return b.has_value(); });
  if (!all && !boundaries_.fallback)
    throw std::invalid_argument("SvddBeamClassifier: a material without a boundary needs the fallback");
  borrowed_.assign(boundaries_.by_material.size(), 0);
  noticed_.assign(boundaries_.by_material.size() + 1, 0);
}

void SvddBeamClassifier::noteBorrowed(int material) {
  uint8_t& seen = noticed_[static_cast<size_t>(material + 1)];
  if (seen) return;
  seen = 1;
  if (notice_) notice_(material);
}

const Boundary* SvddBeamClassifier::boundaryFor(int material, bool& borrowed) {
  borrowed = false;
  if (material >= 0 && material < static_cast<int>(boundaries_.by_material.size())) {
    const auto& own = boundaries_.by_material[static_cast<size_t>(material)];
    if (own) return &*own;
    ++borrowed_[static_cast<size_t>(material)];
  } else {
    material = -1;
  }
  if (!boundaries_.fallback) return nullptr;  // not yet known (a terrain-class map's unobserved cell)
  if (material < 0) ++no_material_;
  borrowed = true;
  noteBorrowed(material);
  return &*boundaries_.fallback;
}

void SvddBeamClassifier::classify(const ScanResult& scan, BeamDecisions& out) {
  const BeamFeatures& f = scan.features;
  const int n = f.size();
  out.reset(static_cast<size_t>(n));
  const std::shared_ptr<const MaterialSource> view = material_->scanView();
  const MaterialSource& material = view ? *view : *material_;
  for (int b = 0; b < n; ++b) {
    if (!f.valid[b]) continue;
    const auto i = static_cast<size_t>(b);
    const Eigen::Vector3f& p = scan.point_odom[i];
    // Without odometry the hit point has no odometry position (NaN): a fixed terrain still answers, a map
    // gives its default or nothing.
    const MaterialEstimate m = material.materialAt(p.x(), p.y());
    bool borrowed = false;
    const Boundary* boundary = boundaryFor(m.material, borrowed);
    if (!boundary) continue;
    out.material[i] = static_cast<int16_t>(m.material);
    const bool uncertain = m.material >= 0 && m.probability < levels_.min_material_probability;
    uncertain_ += uncertain;
    out.at_least_risky[i] = borrowed || uncertain;
    const bool moving =
        choice_ != SvddModelChoice::SingleScanOnly && f.d_valid[b] && boundary->has(BoundaryKind::Moving);
    if (!moving && (choice_ == SvddModelChoice::MovingOnly || !boundary->has(BoundaryKind::SingleScan)))
      continue;  // no model for this beam: unknown
    const BoundaryKind kind = moving ? BoundaryKind::Moving : BoundaryKind::SingleScan;
    const double s = boundary->score(kind, sampleFeatures(f, i));
    ++(moving ? moving_ : single_scan_);
    out.score[i] = static_cast<float>(s);
    out.margin[i] = static_cast<float>(svddNormalisedMargin(boundary->model(kind), s));
    out.label[i] = labelCode(s >= 0.0 ? PredictedLabel::Traversable : PredictedLabel::Obstacle);
  }
}

}  // namespace tread
