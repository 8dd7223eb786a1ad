#pragma once
/// @file BeamSamples.hpp
/// What collection and classification share about a beam: its feature row in the samples file's column
/// order (io/SamplesFile.hpp: d, r, residual, step, score). Collection
/// writes the row, the SVDD classifier scores the same row, so both read the features one way.

#include <array>
#include <cstddef>

#include "tread/features/BeamFeatures.hpp"

namespace tread {

/// Beam b's features in kSampleFeatureNames order; d is 0 where it is not available.
inline std::array<float, 5> sampleFeatures(const BeamFeatures& f, size_t b) {
  return {f.d_valid[b] ? f.d[b] : 0.0f, f.r[b], f.residual[b], f.step[b], f.score[b]};
}

}  // namespace tread
