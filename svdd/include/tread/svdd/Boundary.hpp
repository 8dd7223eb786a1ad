#pragma once
/// @file Boundary.hpp
/// A stored boundary loaded for use: for each of its models (moving, single_scan) the feature columns, the
/// scaler, the libsvm model and its decision table. Loading validates everything the manifest promises
/// (doc/svdd.md, "Loading").

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "tread/core/Status.hpp"
#include "tread/svdd/BoundaryManifest.hpp"
#include "tread/svdd/DecisionTable.hpp"
#include "tread/svdd/FeatureScaler.hpp"
#include "tread/svdd/SvddModel.hpp"

namespace tread {

/// One beam's features in the samples file's column order: d, r, residual, step, score (io/SamplesFile.hpp).
using BeamFeatureRow = std::array<float, 5>;

/// What the user's run expects of a boundary.
struct BoundaryExpectations {
  int beam_count = 0;  ///< 0: do not check the beam table
  double angle_min = 0.0, angle_increment = 0.0;
  std::string feature_config_hash;  ///< "" : do not check
  std::string calibration_hash;     ///< compared with the boundary's; a difference is only a warning
  std::function<void(const std::string&)> warn;  ///< receives the calibration warning
};

/// A boundary ready to score beams. Cheap to copy (models are shared, immutable).
class Boundary {
 public:
  /// Loads a version folder (boundary.yaml and the model files it lists).
  /// @return BadInput naming the file for: a newer format, another combination's keys, a beam table or
  ///   feature configuration that differs from `expect`, a model file whose size or CRC differs from the
  ///   manifest (truncated or corrupt), a model libsvm cannot read or whose dimension differs from its
  ///   feature list. NotFound when the manifest is absent.
  static Expected<Boundary> load(const std::string& version_dir, const BoundaryKey& key,
                                 const BoundaryExpectations& expect);

  const BoundaryManifest& manifest() const { return manifest_; }
  const std::string& dir() const { return dir_; }
  bool has(BoundaryKind kind) const { return part(kind).model != nullptr; }
  /// R^2 - F(z) of one beam (Eq. 8; positive = traversable), through the decision table.
  /// @pre has(kind).
  double score(BoundaryKind kind, const BeamFeatureRow& beam) const;
  /// The model's scaled feature vector of a beam (for plots).
  void scaled(BoundaryKind kind, const BeamFeatureRow& beam, double* out) const;
  const FeatureScaler& scaler(BoundaryKind kind) const { return part(kind).scaler; }
  const SvddModel& model(BoundaryKind kind) const { return *part(kind).model; }
  /// Indices into BeamFeatureRow of the model's features, in order.
  const std::vector<int>& columns(BoundaryKind kind) const { return part(kind).columns; }

 private:
  struct Part {
    std::vector<int> columns;
    FeatureScaler scaler;
    std::shared_ptr<const SvddModel> model;
    std::shared_ptr<const DecisionTable> table;
  };
  const Part& part(BoundaryKind kind) const { return kind == BoundaryKind::Moving ? moving_ : single_scan_; }
  static Expected<Part> loadPart(const std::string& dir, const BoundaryModelEntry& entry);

  BoundaryManifest manifest_;
  std::string dir_;
  Part moving_, single_scan_;
};

/// The index of a feature name in BeamFeatureRow, or -1.
int beamFeatureColumn(const std::string& name);

}  // namespace tread
