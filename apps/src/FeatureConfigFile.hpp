#pragma once
/// @file FeatureConfigFile.hpp
/// features.yaml: the parameters of the per-beam features (features/config/features.yaml documents the keys).

#include <string>

#include "tread/core/Status.hpp"
#include "tread/features/FeatureConfig.hpp"

namespace tread::app {

/// Reads features.yaml; absent keys keep their defaults.
/// @return BadInput naming the file, line and key for an unknown key or a bad value; NotFound if absent.
Expected<FeatureConfig> loadFeatureConfig(const std::string& path);
/// Writes features.yaml atomically (every key, with comments).
Status saveFeatureConfig(const std::string& path, const FeatureConfig& config);

}  // namespace tread::app
