#pragma once
/// @file SamplesFile.hpp
/// The training samples file of `tread collect` (read by `tread train`; doc/collect.md): the beams a robot
/// later drove over (or, for a dataset, the beams inside a fixed corridor), each with its features, its hit
/// point and its terrain material.
///
/// Layout (little-endian): magic "TRDSMPL1"; uint32 header length; header as YAML text (SamplesHeader, plus
/// `samples`, the record count, and `features`, the feature names in record order); then `samples` fixed-size
/// records of kSampleRecordBytes: int64 stamp_ns, uint32 source, uint16 bin, uint8 material, uint8 d_valid,
/// 5 x f32 features, f32 x, f32 y.

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "tread/core/Status.hpp"

namespace tread {

/// Version of the layout; a reader refuses files of a newer version.
inline constexpr int kSamplesFormatVersion = 1;
/// Feature names in the order of Sample::features.
inline constexpr std::array<const char*, 5> kSampleFeatureNames = {"d", "r", "residual", "step", "score"};
/// Bytes of one record on disk (the in-memory Sample is padded, so records are packed field by field).
inline constexpr size_t kSampleRecordBytes = 8 + 4 + 2 + 1 + 1 + 5 * 4 + 2 * 4;

/// One beam that is known to be traversable.
struct Sample {
  int64_t stamp_ns = 0;             ///< the scan's stamp (ScanResult::stamp_ns)
  uint32_t source = 0;              ///< index into SamplesHeader::sources
  uint16_t bin = 0;                 ///< the beam's bin
  uint8_t material = 0;             ///< index into SamplesHeader::materials
  uint8_t d_valid = 0;              ///< 1 when the rolling-window distance d was available
  std::array<float, 5> features{};  ///< in kSampleFeatureNames order; d is 0 where d_valid == 0
  float x = 0,
        y = 0;  ///< hit point in the odometry frame (NaN for dataset corridor samples without odometry)
};

/// What the samples were collected from and how.
struct SamplesHeader {
  int format_version = kSamplesFormatVersion;
  std::string robot;  ///< RobotModel::name
  std::string sensor_id;
  int beam_count = 0;
  double angle_min = 0, angle_increment = 0;  ///< the sensor's bin table
  std::string feature_config_hash;            ///< featureConfigHash() of the features' configuration
  std::string calibration_hash;               ///< calibrationHash(), "" when uncalibrated
  std::string collection;                     ///< "footprint" or "corridor"
  double margin = 0, horizon = 0;             ///< footprint shrink and travel horizon [m] (0 for corridor)
  std::vector<std::string> sources;           ///< the bags / folders, indexed by Sample::source
  std::vector<std::string> materials;         ///< terrain material names, indexed by Sample::material
  std::map<std::string, std::string> meta;    ///< free-form provenance
};

struct SampleSet {
  SamplesHeader header;
  std::vector<Sample> samples;
};

/// Writes a samples file atomically (a temporary beside the target renamed into place; nothing appears at
/// `path` on failure). @return BadInput when a sample's source or material index is out of range of the
/// header, IoError when the file cannot be written.
[[nodiscard]] Status writeSamplesFile(const std::string& path, const SampleSet& set);

/// Reads a samples file in bulk. @return BadInput naming the file for a bad magic, a newer format version, a
/// header with missing or malformed keys, truncated records, or a record whose source or material index is
/// out of range; NotFound / IoError when it cannot be read.
[[nodiscard]] Expected<SampleSet> readSamplesFile(const std::string& path);

/// Merges files of several drives and materials; sources and materials are re-indexed (by name: equal names
/// merge). @param names the file paths, for messages (same size as `sets`).
/// @return BadInput naming both files when the sensor (id, beam_count, angle table), the robot or the
///   feature_config_hash differ, or when the merged materials exceed 256.
[[nodiscard]] Expected<SampleSet> mergeSampleSets(std::vector<SampleSet> sets,
                                                  const std::vector<std::string>& names);

}  // namespace tread
