#pragma once
/// @file CasiaEvaluation.hpp
/// Features of the labelled CASIA VLP-16 points (rings 0-6 read as scan lines, one cone each, beams binned by
/// azimuth) and the separation metrics (ROC AUC, specificity at a road recall) used by the tests and doc.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "tread/core/BeamPoints.hpp"
#include "tread/core/SensorModel.hpp"
#include "tread/features/FeatureConfigFile.hpp"
#include "tread/features/FeatureExtractor.hpp"
#include "tread/io/PointDatasets.hpp"
#include "TestData.hpp"

namespace tread::test {

/// One labelled point's scores (higher = more obstacle-like).
struct CasiaSample {
  bool curb = false;  ///< false: road (traversable, positive)
  double r = 0.0;
  double abs_residual = 0.0;
  double d = 0.0;
  bool d_valid = false;
  bool r_valid = false;
  double slope = 0.0;
  double step = 0.0;            ///< h_i (LocalHeightStep)
  double score = 0.0;           ///< c_i = sqrt(|e_i - m_t| h_i), the single-scan score
  double neighbour_step = 0.0;  ///< plain feature: largest |dz| to ring neighbours within 0.5 m
};

struct CasiaResult {
  std::vector<CasiaSample> samples;
  int label_total = 0;     ///< road + curb labels on rings 0-6, counted straight from the label files
  int road = 0, curb = 0;  ///< scored points by class (road + curb: all that were scored)
  int lost_binning =
      0;  ///< labelled points not scored: bin taken by a nearer point, or no bin / no finite xyz
  int frames = 0;
};

/// P(score_curb > score_road) + 0.5 P(tie): the ROC AUC with road as the positive (traversable) class.
template <typename Score>
double rocAuc(const std::vector<CasiaSample>& s, Score score) {
  std::vector<std::pair<double, int>> v;
  for (const auto& x : s) v.emplace_back(score(x), x.curb ? 1 : 0);
  std::sort(v.begin(), v.end());
  double rank_sum = 0.0;
  long n_pos = 0, n_neg = 0;
  for (size_t i = 0; i < v.size();) {
    size_t j = i;
    while (j < v.size() && v[j].first == v[i].first) ++j;
    const double mid = 0.5 * static_cast<double>(i + j + 1);  // average 1-based rank of the tie group
    for (size_t k = i; k < j; ++k)
      if (v[k].second) rank_sum += mid;
    i = j;
  }
  for (const auto& x : v) (x.second ? n_neg : n_pos) += 1;
  if (n_pos == 0 || n_neg == 0) return 0.5;
  return (rank_sum - 0.5 * static_cast<double>(n_neg) * static_cast<double>(n_neg + 1)) /
         (static_cast<double>(n_neg) * static_cast<double>(n_pos));
}

/// Fraction of curb points above the threshold that keeps `recall` of the road points at or below it.
template <typename Score>
double specificityAtRecall(const std::vector<CasiaSample>& s, Score score, double recall) {
  std::vector<double> road, curb;
  for (const auto& x : s) (x.curb ? curb : road).push_back(score(x));
  if (road.empty() || curb.empty()) return 0.0;
  std::sort(road.begin(), road.end());
  const size_t k = std::min(road.size() - 1, static_cast<size_t>(std::ceil(recall * road.size())) - 1);
  const double thr = road[k];
  return static_cast<double>(std::count_if(curb.begin(), curb.end(), [&](double c) { return c > thr; })) /
         static_cast<double>(curb.size());
}

/// The feature configuration used on CASIA: the one the CASIA car ships for its VLP-16
/// (data/casia/features.yaml, named by data/robots/casia_vehicle.yaml), so these figures are the product's.
inline FeatureConfig casiaFeatureConfig() {
  auto loaded = loadFeatureConfig((test::sourceDir() / "data" / "casia" / "features.yaml").string());
  if (!loaded) throw std::runtime_error(loaded.status().message());
  FeatureConfig cfg = *loaded;
  // The vehicle stands still: let d see the frames as if it moved, to show what d carries here.
  cfg.window.advance_distance = 0.0;
  cfg.window.min_entries = 2;
  return cfg;
}

/// Sensor height above the road [m] (README: road z is about -0.68 m).
inline constexpr double kCasiaSensorHeight = 0.68;

/// Computes the features of every labelled point of the first `max_frames` labelled frames (default: all;
/// frames after the last labelled one are not read).
inline CasiaResult evaluateCasia(const std::filesystem::path& dir, const FeatureConfig& cfg,
                                 int max_frames = std::numeric_limits<int>::max()) {
  namespace fs = std::filesystem;
  CasiaResult res;
  std::vector<fs::path> frames;
  for (const auto& e : fs::directory_iterator(dir / "frames")) frames.push_back(e.path());
  std::sort(frames.begin(), frames.end());
  while (!frames.empty() && !fs::exists(dir / "labels" / (frames.back().stem().string() + ".label")))
    frames.pop_back();
  constexpr int kRings = 7;
  constexpr int kBins = 3600;  // 0.1 deg: finer than the ~0.2 deg firing step, so few points share a bin
  std::vector<SensorModel> rings;
  std::vector<FeatureExtractor> fx;
  for (int r = 0; r < kRings; ++r) {
    rings.push_back(
        SensorModel::ring("casia", (-15.0 + 2.0 * r) * M_PI / 180.0, -M_PI, 2.0 * M_PI / kBins, kBins));
    fx.emplace_back(kBins, cfg);
    fx.back().setFullTurn(true);
    fx.back().setCone(true);
  }
  BeamPoints bp;
  BeamFeatures out;
  for (const auto& f : frames) {
    if (res.frames >= max_frames) break;
    const fs::path label = dir / "labels" / (f.stem().string() + ".label");
    auto frame = readCasiaFrame(f.string());
    if (!frame) continue;
    const bool labelled = fs::exists(label) && readCasiaLabels(label.string(), *frame).isOk();
    // Road (0) and curb (1) are scored; not labelled (-1) and noise (2) are not.
    auto scored = [&](size_t i) { return labelled && (frame->labels[i] == 0 || frame->labels[i] == 1); };
    for (size_t i = 0; i < frame->points.size(); ++i)
      if (frame->points[i].ring >= 0 && frame->points[i].ring < kRings && scored(i)) ++res.label_total;
    for (int r = 0; r < kRings; ++r) {
      bp.reset(kBins);
      std::vector<int> owner(kBins, -1);
      std::vector<double> off(kBins, 1e9);
      for (size_t i = 0; i < frame->points.size(); ++i) {
        const auto& p = frame->points[i];
        if (p.ring != r) continue;
        const double az = std::atan2(p.xyz.y(), p.xyz.x());
        const int b = p.xyz.allFinite() ? rings[static_cast<size_t>(r)].binOf(az) : -1;
        if (b < 0) {
          if (scored(i)) ++res.lost_binning;
          continue;
        }
        const double o = std::abs(az - rings[static_cast<size_t>(r)].angles()[static_cast<size_t>(b)]);
        if (owner[static_cast<size_t>(b)] >= 0 && o >= off[static_cast<size_t>(b)]) {
          if (scored(i)) ++res.lost_binning;
          continue;
        }
        if (owner[static_cast<size_t>(b)] >= 0 && scored(static_cast<size_t>(owner[static_cast<size_t>(b)])))
          ++res.lost_binning;
        owner[static_cast<size_t>(b)] = static_cast<int>(i);
        off[static_cast<size_t>(b)] = o;
        Eigen::Vector3f q = p.xyz;
        q.z() += static_cast<float>(kCasiaSensorHeight);
        bp.point[static_cast<size_t>(b)] = q;
        bp.height[static_cast<size_t>(b)] = q.z();
        bp.range[static_cast<size_t>(b)] = p.xyz.norm();
        bp.valid[static_cast<size_t>(b)] = 1;
      }
      FeatureExtractor& ex = fx[static_cast<size_t>(r)];
      ex.compute(bp, out);
      ex.commit(bp, 0.0);
      if (!labelled) continue;
      // Plain feature: largest height difference to the ring neighbours within 0.5 m (3D distance).
      std::vector<int> order;
      for (int b = 0; b < kBins; ++b)
        if (bp.valid[static_cast<size_t>(b)]) order.push_back(b);
      const int n = static_cast<int>(order.size());
      for (int k = 0; k < n; ++k) {
        const int b = order[static_cast<size_t>(k)];
        const auto i = static_cast<size_t>(owner[static_cast<size_t>(b)]);
        if (!scored(i)) continue;
        CasiaSample s;
        s.curb = frame->labels[i] == 1;
        ++(s.curb ? res.curb : res.road);
        s.r_valid = out.valid[static_cast<size_t>(b)] != 0;
        s.r = out.r[static_cast<size_t>(b)];
        s.abs_residual = std::abs(out.residual[static_cast<size_t>(b)] - out.residual_median);
        s.d_valid = out.d_valid[static_cast<size_t>(b)] != 0;
        s.d = out.d[static_cast<size_t>(b)];
        s.slope = out.slope[static_cast<size_t>(b)];
        s.step = out.step[static_cast<size_t>(b)];
        s.score = out.score[static_cast<size_t>(b)];
        const Eigen::Vector3f& pb = bp.point[static_cast<size_t>(b)];
        double step = 0.0;
        for (int dir : {-1, 1}) {
          for (int t = 1; t < n; ++t) {
            const int kk = ((k + dir * t) % n + n) % n;
            const Eigen::Vector3f& pn = bp.point[static_cast<size_t>(order[static_cast<size_t>(kk)])];
            if ((pn - pb).norm() > 0.5f) break;
            step = std::max(step, static_cast<double>(std::abs(pn.z() - pb.z())));
          }
        }
        s.neighbour_step = step;
        res.samples.push_back(s);
      }
    }
    if (labelled) ++res.frames;
  }
  return res;
}

}  // namespace tread::test
