#pragma once
// Small hand-made predictions and truth shared by the eval tests.
#include <cmath>

#include "tread/eval/TruthSet.hpp"
#include "tread/io/PredictionsFile.hpp"

namespace tread::test {

/// Truth of `scans` scans x 4 beams: beam 0 traversable, 1 obstacle (type 1, 4 cm), 2 obstacle (type 2, -15
/// cm), 3 no return.
inline TruthSet smallTruth(int scans) {
  TruthSet t;
  t.source = "truth-dir";
  t.beam_count = 4;
  t.type_names = {{1, "box"}, {2, "stairs_down"}};
  for (int k = 0; k < scans; ++k) {
    TruthScan s;
    s.stamp_ns = 1000 + 100 * k;
    s.cls = {0, 1, 1, 2};
    s.type = {0, 1, 2, 0};
    s.height = {0.0f, 0.04f, -0.15f, std::nanf("")};
    t.scans.push_back(s);
  }
  t.index();
  return t;
}

/// Predictions for smallTruth: every beam predicted `labels`, scores as given.
inline Predictions smallPredictions(int scans, std::vector<uint8_t> labels, std::vector<float> scores,
                                    const std::string& method) {
  Predictions p;
  p.beam_count = static_cast<int>(labels.size());
  p.meta["method"] = method;
  for (int k = 0; k < scans; ++k) {
    PredictionScan s;
    s.stamp_ns = 1000 + 100 * k;
    s.label = labels;
    s.score = scores;
    p.by_stamp[s.stamp_ns] = k;
    p.scans.push_back(s);
  }
  return p;
}

}  // namespace tread::test
