#pragma once
/// @file FeatureConfigFile.hpp
/// features.yaml: the parameters of the per-beam features (features/config/features.yaml documents the keys,
/// doc/descriptions.md their accepted ranges).

#include <string>

#include "tread/core/Status.hpp"
#include "tread/features/FeatureConfig.hpp"

namespace tread {

/// Reads features.yaml; absent keys keep their defaults.
/// @return BadInput naming the file, line and key for an unknown key, a wrong type or shape, or a value out
/// of
///   its documented range; NotFound if the file is absent.
Expected<FeatureConfig> loadFeatureConfig(const std::string& path);
/// Resolves what depends on the robot: with `step.wheel_radius`, the step window becomes `wheel_radius` [m]
/// and the flag is cleared, so formatFeatureConfig (and the hash) show the number the features use.
void applyRobotToFeatureConfig(FeatureConfig& config, double wheel_radius);
/// Writes features.yaml atomically (every key). @return IoError naming the path on failure.
Status saveFeatureConfig(const std::string& path, const FeatureConfig& config);
/// The features.yaml text of a configuration, every key (what saveFeatureConfig writes).
std::string formatFeatureConfig(const FeatureConfig& config);
/// contentHash of formatFeatureConfig: samples and boundaries record it, so that features computed with
/// different parameters are never mixed (doc/svdd.md). `gp.beam_noise: false` hashes as the key's absence
/// (the behaviour before the key existed), so boundaries trained before it load under a config that sets it
/// false.
std::string featureConfigHash(const FeatureConfig& config);

}  // namespace tread
