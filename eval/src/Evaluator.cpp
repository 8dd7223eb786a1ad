#include "tread/eval/Evaluator.hpp"

#include <cmath>
#include <filesystem>
#include <limits>

namespace tread {

bool HeightBin::contains(double h) const {
  constexpr double kSlack = 1e-6;
  if (sign > 0 && h <= 0.0) return false;
  if (sign < 0 && h >= 0.0) return false;
  const double a = std::abs(h);
  return a > lo + kSlack && a <= hi + kSlack;
}

const std::vector<HeightBin>& Evaluator::heightBins() {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Edges at the robots' step limits (1 and 4 cm) and the scene obstacle sizes (1, 2, 4, 10 cm). Beams beside
  // a step but on the floor carry the step's nominal height in simulator truth; without it they fall near
  // zero.
  static const std::vector<HeightBin> bins = {
      {0.30, kInf, -1, "depth > 30 cm"}, {0.10, 0.30, -1, "depth 10-30 cm"},
      {0.04, 0.10, -1, "depth 4-10 cm"}, {0.02, 0.04, -1, "depth 2-4 cm"},
      {0.01, 0.02, -1, "depth 1-2 cm"},  {-1.0, 0.01, 0, "within 1 cm"},
      {0.01, 0.02, 1, "height 1-2 cm"},  {0.02, 0.04, 1, "height 2-4 cm"},
      {0.04, 0.10, 1, "height 4-10 cm"}, {0.10, 0.30, 1, "height 10-30 cm"},
      {0.30, kInf, 1, "height > 30 cm"},
  };
  return bins;
}

const std::vector<SigmaBin>& Evaluator::sigmaBins() {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  static const std::vector<SigmaBin> bins = {
      {0.0, 1.0, "below 1 sigma_h (floor beside a step)"},
      {1.0, 3.0, "1-3 sigma_h"},
      {3.0, 5.0, "3-5 sigma_h"},
      {5.0, kInf, "at least 5 sigma_h"},
  };
  return bins;
}

namespace {

/// Index of the sigma bin of |h| / sigma, or -1 when either is not finite or sigma is not positive.
int sigmaBinOf(float h, float sigma) {
  if (!std::isfinite(h) || !(sigma > 0.0f) || !std::isfinite(sigma)) return -1;
  const double z = std::abs(static_cast<double>(h)) / static_cast<double>(sigma);
  const auto& bins = Evaluator::sigmaBins();
  for (size_t j = 0; j < bins.size(); ++j)
    if (z >= bins[j].lo && z < bins[j].hi) return static_cast<int>(j);
  return -1;
}

}  // namespace

Expected<EvalResult> Evaluator::evaluate(const Predictions& pred, const std::string& pred_file,
                                         const TruthSet& truth) {
  const std::string both = pred_file + " vs " + truth.source;
  if (pred.beam_count != truth.beam_count)
    return Status::badInput(both + ": beam count " + std::to_string(pred.beam_count) + " vs " +
                            std::to_string(truth.beam_count));
  if (!truth.dataset && pred.scans.size() != truth.scans.size())
    return Status::badInput(both + ": scan count " + std::to_string(pred.scans.size()) + " vs " +
                            std::to_string(truth.scans.size()));
  EvalResult r;
  r.pred_file = pred_file;
  auto m = pred.meta.find("method");
  r.name = m != pred.meta.end() ? m->second : std::filesystem::path(pred_file).stem().string();
  const auto& bins = heightBins();
  r.by_height.resize(bins.size() + 1);
  // Own heights exist in simulator truth only; datasets label classes, not heights.
  const bool own_heights = !truth.scans.empty() && !truth.scans.front().own_height.empty();
  if (pred.has_sigma_h && own_heights) r.by_sigma.resize(sigmaBins().size());
  std::vector<std::pair<float, bool>> samples;
  // Every truth scan must be predicted (by stamp); for simulator truth the converse too (counts are equal).
  for (size_t k = 0; k < truth.scans.size(); ++k) {
    const TruthScan& ts = truth.scans[k];
    const int pi = pred.find(ts.stamp_ns);
    if (pi < 0)
      return Status::badInput(both + ": " + truth.scanName(k) + " has no prediction" +
                              (truth.dataset ? " (were the predictions made from this folder?)" : ""));
    const PredictionScan& ps = pred.scans[static_cast<size_t>(pi)];
    ++r.scans;
    if (ts.frame >= 0 && (k == 0 || truth.scans[k - 1].frame != ts.frame)) ++r.frames;
    for (int i = 0; i < truth.beam_count; ++i) {
      const auto b = static_cast<size_t>(i);
      const auto tc = static_cast<TruthLabel>(ts.cls[b]);
      if (tc == TruthLabel::Ignored) {
        ++r.ignored_beams;
        continue;
      }
      const auto pl = static_cast<PredictedLabel>(ps.label[b]);
      r.pooled.add(tc, pl);
      if (!ts.material.empty()) r.by_material[ts.material[b]].add(tc, pl);
      if (tc == TruthLabel::Traversable && b < ts.type.size()) r.by_surface[ts.type[b]].add(tc, pl);
      if (tc == TruthLabel::Obstacle) {
        r.by_type[ts.type[b]].add(tc, pl);
        const float h = ts.height[b];
        size_t hb = bins.size();
        if (std::isfinite(h))
          for (size_t j = 0; j < bins.size(); ++j)
            if (bins[j].contains(h)) hb = j;
        r.by_height[hb].add(tc, pl);
        if (!r.by_sigma.empty() && !ts.own_height.empty())
          if (const int sb = sigmaBinOf(ts.own_height[b], ps.sigma_h[b]); sb >= 0)
            r.by_sigma[static_cast<size_t>(sb)].add(tc, pl);
      }
      // An infinite score is a rank like any other (a cascade with no filter to apply is as sure as it
      // gets); only NaN, which has no order, stays out of the ROC.
      if (!std::isnan(ps.score[b])) samples.emplace_back(ps.score[b], tc == TruthLabel::Traversable);
    }
    // Labelled points no beam carries: errors, with no score for the ROC.
    for (const TruthScan::LostPoint& lost : ts.lost) {
      const auto tc = static_cast<TruthLabel>(lost.cls);
      r.pooled.addLost(tc);
      if (!ts.material.empty()) r.by_material[0].addLost(tc);  // a dataset's bins carry no material: 0
      if (tc == TruthLabel::Traversable) r.by_surface[lost.type].addLost(tc);
      if (tc == TruthLabel::Obstacle) {
        r.by_type[lost.type].addLost(tc);
        r.by_height[bins.size()].addLost(tc);  // a dataset's obstacle height is unknown
      }
    }
  }
  if (!truth.dataset) {
    for (size_t k = 0; k < pred.scans.size(); ++k)
      if (truth.find(pred.scans[k].stamp_ns) < 0)
        return Status::badInput(both + ": predicted scan " + std::to_string(k) + " (stamp " +
                                std::to_string(pred.scans[k].stamp_ns) + ") is not in the truth");
  } else {
    r.unlabelled_scans = static_cast<int64_t>(pred.scans.size()) - r.scans;
  }
  r.scored_with_score = static_cast<int64_t>(samples.size());
  if (!samples.empty()) r.roc = RocCurve::compute(std::move(samples));
  return r;
}

}  // namespace tread
