#pragma once
/// @file BeamSamples.hpp
/// What collection and classification share about a beam: its feature row in the samples file's column
/// order (io/SamplesFile.hpp: d, r, residual, step, score), and where its material comes from. Collection
/// writes the row, the SVDD classifier scores the same row, so both read the features one way.

#include <array>
#include <cstddef>
#include <functional>

#include "tread/features/BeamFeatures.hpp"

namespace tread {

/// Material index at an odometry-frame point, or -1 when the point has no material.
using MaterialSource = std::function<int(double x, double y)>;
/// A MaterialSource that gives `index` everywhere (one terrain per drive: `--terrain`).
MaterialSource fixedMaterial(int index);

/// Beam b's features in kSampleFeatureNames order; d is 0 where it is not available.
inline std::array<float, 5> sampleFeatures(const BeamFeatures& f, size_t b) {
  return {f.d_valid[b] ? f.d[b] : 0.0f, f.r[b], f.residual[b], f.step[b], f.score[b]};
}

}  // namespace tread
