#pragma once
/// @file BoundaryPlot.hpp
/// The SVDD paper's Fig. 9 as a PNG: training samples and decision boundaries in the feature plane.

#include <string>
#include <vector>

#include "tread/core/Status.hpp"
#include "tread/svdd/Boundary.hpp"

namespace tread {

/// One boundary to draw.
struct BoundaryPlotLayer {
  std::string label;  ///< legend text, e.g. the terrain
  const Boundary* boundary = nullptr;
};

/// Draws every layer's `kind` model. Axes are the model's transformed features t(x) in their units (sqrt(d)
/// in window sigmas, sqrt(r) in scan sigmas, residual and score in cm, sqrt(step in cm)), so the heavy tails stay
/// readable. With more than two features, one panel per feature pair, the other features held at the
/// samples' median (stated in each panel's title). A 1-D model is drawn as a strip: samples along x, the
/// accepted interval as a bar.
/// @param samples points to draw (features rows, e.g. the training samples); may be empty.
/// @return BadInput when the layers' models have different feature lists or a layer lacks the model;
///   IoError naming the PNG when it cannot be written (the file is written atomically).
[[nodiscard]] Status plotBoundaries(const std::string& png, const std::vector<BoundaryPlotLayer>& layers,
                                    BoundaryKind kind, const std::vector<BeamFeatureRow>& samples);

}  // namespace tread
