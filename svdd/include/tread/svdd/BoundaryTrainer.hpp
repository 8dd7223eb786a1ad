#pragma once
/// @file BoundaryTrainer.hpp
/// Trains the two models of one robot / sensor / terrain boundary from footprint samples (SVDD paper, 3.3):
/// picks the terrain's samples, subsamples them (seeded), keeps them in time order for the contiguous CV
/// folds, scales the features, chooses (gamma, nu) by selectSvdd and fills the manifest (doc/svdd.md,
/// "Training").

#include <memory>
#include <string>
#include <vector>

#include "tread/core/Status.hpp"
#include "tread/io/SamplesFile.hpp"
#include "tread/svdd/BoundaryManifest.hpp"
#include "tread/svdd/SvddModel.hpp"
#include "tread/svdd/SvddSelection.hpp"

namespace tread {

/// Parameters of a training run (svdd/config/training.yaml documents the defaults and why).
struct BoundaryTrainingConfig {
  std::vector<std::string> moving_features = {"d", "score", "residual"};
  std::vector<std::string> single_scan_features = {"residual", "step"};
  int64_t subsample = 5000;   ///< samples per model after seeded subsampling
  int64_t min_samples = 500;  ///< fewer samples: that model is not trained (and the manifest says why)
  /// Train on the mirror images of the folded deviations as well (FeatureScaler::isFoldedDeviation; yaml
  /// selection.mirror_deviations): doc/svdd.md, "Mirrored deviations".
  bool mirror_deviations = true;
  SvddSelectionConfig selection;
};

/// A trained boundary before it is written.
struct TrainedBoundary {
  BoundaryManifest manifest;
  std::shared_ptr<const SvddModel> moving, single_scan;
  std::string cv_report;  ///< the CV tables as printed

  const std::shared_ptr<const SvddModel>& model(BoundaryKind kind) const {
    return kind == BoundaryKind::Moving ? moving : single_scan;
  }
};

/// A boundary is trained from at least min_samples samples, so a subsample below it would undercut the
/// minimum. @return BadInput "subsample N: below min_samples (M)" then, for the caller to prefix with where
///   the subsample came from.
[[nodiscard]] Status checkSubsampleReachesMinimum(const BoundaryTrainingConfig& config);

/// The single_scan model decides the beams without d. @return BadInput when its feature list names d.
[[nodiscard]] Status checkSingleScanFeatures(const BoundaryTrainingConfig& config);

/// Trains both models that have at least config.min_samples samples.
/// @param sample_files the files the samples came from (for the manifest).
/// @return BadInput when the terrain has no samples, when neither model reaches the minimum (with the counts
///   and the minimum), for NaN features, all-identical samples, an unknown feature name, or a subsample
///   below min_samples (checkSubsampleReachesMinimum).
Expected<TrainedBoundary> trainBoundary(const SampleSet& samples,
                                        const std::vector<std::string>& sample_files, const BoundaryKey& key,
                                        const BoundaryTrainingConfig& config);

/// Writes the model files and boundary.yaml (with the files' sizes and CRCs) into `dir`: the store's staging
/// folder. @return IoError naming the file.
[[nodiscard]] Status writeTrainedBoundary(const TrainedBoundary& boundary, const std::string& dir);

/// Loads svdd/config/training.yaml-style parameters over `base`. @return BadInput naming file, line and key.
Expected<BoundaryTrainingConfig> loadBoundaryTrainingConfig(const std::string& path,
                                                            BoundaryTrainingConfig base = {});

}  // namespace tread
