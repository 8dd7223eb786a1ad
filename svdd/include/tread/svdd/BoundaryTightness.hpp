#pragma once
/// @file BoundaryTightness.hpp
/// How much of feature space a boundary accepts, so that unknown terrain can be scored with the tightest
/// stored boundary (runtime issue: "use the tightest stored boundary for that robot and sensor").

#include <cstddef>
#include <optional>
#include <vector>

#include "tread/svdd/BoundaryManifest.hpp"

namespace tread {

/// The accepted volume of one model in transformed feature units (before scaling): the chosen CV cell's
/// accepted fraction of the volume box B times B's volume, unscaled by each feature's scale. NaN when the
/// model is absent or its CV table lacks the chosen cell.
double acceptedVolume(const BoundaryModelEntry& entry);

/// The tightest of several boundaries of one robot and sensor: the smallest acceptedVolume() of the
/// `moving` models when every candidate has one with the same feature list, else of the `single_scan`
/// models likewise. Volumes are only compared between models of the same features (different features
/// span different spaces). @return its index, or nullopt when no model kind is comparable across all.
std::optional<size_t> tightestBoundary(const std::vector<BoundaryManifest>& manifests);

}  // namespace tread
