#pragma once
/// @file BoundaryManifest.hpp
/// boundary.yaml: everything a stored boundary version says about itself (doc/svdd.md, "Boundary store"):
/// keys, format version, sensor beam table, feature list and scaling per model, gamma / nu / R^2, the CV
/// table, sample counts with their sources, the feature-config and calibration hashes, creation time, tool
/// version, and the size and CRC-32 of each model file (so a truncated or corrupt model is caught before
/// libsvm reads it).

#include <cstdint>
#include <string>
#include <vector>

#include "tread/core/Status.hpp"
#include "tread/svdd/BoundaryStore.hpp"
#include "tread/svdd/FeatureScaler.hpp"
#include "tread/svdd/SvddSelection.hpp"

namespace tread {

/// The boundary.yaml format this build writes; a newer one is refused on load.
inline constexpr int kBoundaryFormatVersion = 1;

/// The two models of a combination: `moving` uses d, `single_scan` does not (cold start, a robot standing
/// still); the runtime picks one per beam by d_valid.
enum class BoundaryKind { Moving, SingleScan };
inline constexpr BoundaryKind kBoundaryKinds[] = {BoundaryKind::Moving, BoundaryKind::SingleScan};
/// "moving" or "single_scan" (also the model file's stem).
const char* boundaryKindName(BoundaryKind kind);

/// One model of a boundary, or why it is absent.
struct BoundaryModelEntry {
  bool present = false;
  std::string absent_reason;         ///< e.g. "12 samples with d, the minimum is 500"
  std::string file;                  ///< "moving.svm"
  uint64_t bytes = 0;                ///< size of the model file
  uint32_t crc32 = 0;                ///< zlib CRC-32 of the model file
  std::vector<FeatureScale> scales;  ///< the feature list (in order) and its scaling
  double gamma = 0.0, nu = 0.0;      ///< RBF width and libsvm nu of the chosen cell
  double radius_squared = 0.0;       ///< R^2 of Eq. 8
  double rho = 0.0, sum_coefficients = 0.0;
  int support_vectors = 0;
  bool criterion_met = false;  ///< some cell reached the held-out acceptance (doc/svdd.md)
  /// Trained with the mirror images of its folded deviations (BoundaryTrainingConfig::mirror_deviations, and
  /// the model has one); false for boundaries written before the key existed. Provenance only: scoring is
  /// the same either way.
  bool mirror_deviations = false;
  std::vector<std::string> warnings;
  std::vector<double> box_lower, box_upper;  ///< the volume box B, scaled units
  std::vector<SvddCvCell> cv;                ///< the whole CV table
  int64_t samples_available = 0;             ///< samples of this terrain usable by this model
  int64_t samples_used = 0;                  ///< after subsampling
};

/// The whole boundary.yaml.
struct BoundaryManifest {
  int format_version = kBoundaryFormatVersion;
  BoundaryKey key;
  int beam_count = 0;
  double angle_min = 0.0, angle_increment = 0.0;
  std::string feature_config_hash;
  std::string calibration_hash;  ///< "" for an uncalibrated sensor
  std::vector<std::string> sample_files;
  std::vector<std::string> sources;  ///< bags or dataset folders the samples came from
  int64_t samples_total = 0;         ///< samples of this terrain in the files
  int64_t samples_with_d = 0;
  uint64_t seed = 1;
  int64_t subsample = 0;
  std::string created;  ///< UTC, ISO 8601
  std::string tool_version;
  BoundaryModelEntry moving, single_scan;

  BoundaryModelEntry& entry(BoundaryKind kind) { return kind == BoundaryKind::Moving ? moving : single_scan; }
  const BoundaryModelEntry& entry(BoundaryKind kind) const {
    return kind == BoundaryKind::Moving ? moving : single_scan;
  }
};

/// Writes boundary.yaml (the caller writes into a staging folder; see BoundaryStore).
[[nodiscard]] Status writeBoundaryManifest(const std::string& path, const BoundaryManifest& manifest);
/// Reads boundary.yaml. @return BadInput naming the file, line and key: a newer format version, a missing
///   key, an unknown feature, a model entry without its file; NotFound when absent.
Expected<BoundaryManifest> readBoundaryManifest(const std::string& path);
/// zlib CRC-32 and size of a file. @return IoError / NotFound naming it.
Expected<std::pair<uint64_t, uint32_t>> fileSizeAndCrc(const std::string& path);

}  // namespace tread
