#pragma once
/// @file ClassifierConfigFile.hpp
/// Reads the runtime YAML (runtime/config/runtime.yaml documents every key and default): the level rule, the
/// obstacle grid and negative-obstacle detection.

#include <string>

#include "tread/core/Status.hpp"
#include "tread/runtime/Classifier.hpp"

namespace tread {

/// Loads `levels`, `grid` and `drops` into `base`: every key optional, unknown keys are errors, and the
/// result is validated as a whole (validateLevelParams, validateObstacleGridParams).
/// @return BadInput naming the file, line and key for a wrong type, shape or out-of-range value.
Expected<ClassifierParams> loadClassifierConfig(const std::string& path, ClassifierParams base = {});

}  // namespace tread
