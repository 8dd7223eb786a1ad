#pragma once
/// @file CalibrationFile.hpp
/// CALIB.yaml reading and writing (keys documented in doc/calibration.md).

#include <string>

#include "tread/core/SensorCalibration.hpp"
#include "tread/core/SensorModel.hpp"
#include "tread/core/Status.hpp"

namespace tread {

/// Writes CALIB.yaml atomically.
Status saveCalibration(const std::string& path, const SensorCalibration& calib);
/// Reads CALIB.yaml. @return BadInput naming the file, line and key.
Expected<SensorCalibration> loadCalibration(const std::string& path);
/// A hash of what the calibration changes in the data (sensor, mount, range bias): samples and boundaries
/// record it, and loading a boundary made under another calibration warns (doc/svdd.md).
std::string calibrationHash(const SensorCalibration& calib);
/// Checks that a calibration belongs to this beam table.
/// @return BadInput naming both beam counts / angle tables when they differ.
Status checkCalibrationMatches(const SensorCalibration& calib, const SensorModel& sensor,
                               const std::string& file);

}  // namespace tread
