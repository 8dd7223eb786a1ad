#pragma once
/// @file TerrainTraining.hpp
/// Labelled cell features for the terrain forest, and its sector-wise spatial cross-validation
/// (doc/terrain3d.md, "Training" and "Forest scores"): train on some azimuth sectors of a labelled scene,
/// test on the others, per feature and integrated per cell by the map's Bayes fusion, as in the paper's Table
/// II.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "tread/core/Status.hpp"
#include "tread/terrain/ClassConfusion.hpp"
#include "tread/terrain/TerrainFeatureGrid.hpp"
#include "tread/terrain/TerrainForest.hpp"

namespace tread {

/// A feature of one terrain update with the label of its cell.
struct LabelledCellFeature {
  CellFeature feature;
  TerrainClass label = TerrainClass::Other;
  size_t update = 0;  ///< index of the update that computed it (fusion order)
};

/// Labels the features of a registered sequence by area: a cell's label comes from the labelled points of
/// all its features summed (cellLabel), and every feature of that cell (also those computed from
/// unlabelled frames' points) takes it. Features of cells without a label are dropped.
/// @param updates the features of each update, in order.
std::vector<LabelledCellFeature> labelCellFeatures(std::span<const std::vector<CellFeature>> updates,
                                                   double purity = 0.8);

/// Counts per terrain class: counts[truth][predicted].
struct TerrainConfusion : ClassConfusion<kTerrainClassCount> {
  /// The table in the form of the paper's Table II (rows truth, columns predicted), with the row totals.
  std::string text() const;
};

/// The azimuth sector of a grid-frame point around `origin`: sectors are equal slices of 2 pi, sector 0
/// starting at -pi. A non-finite point, or fewer than one sector, is sector 0.
int azimuthSector(const Eigen::Vector2d& xy, const Eigen::Vector2d& origin, int sectors);

struct CrossValidationResult {
  TerrainConfusion per_feature;  ///< the most likely class of every single feature
  TerrainConfusion integrated;   ///< per cell, after fusing its features (eq. 1, with the lock rule)
  int sectors = 0;
  size_t train_features_min = 0;  ///< smallest training set over the folds
};

/// Sector-wise spatial cross-validation: each feature's sector is the azimuth of its cell centre around
/// `origin` (sectors equal slices of 2 pi, sector 0 starting at -pi); fold k trains the forest on the other
/// sectors' features and scores sector k's.
/// @return BadInput when a fold has no training data of two classes.
Expected<CrossValidationResult> sectorCrossValidation(std::span<const LabelledCellFeature> features,
                                                      const Eigen::Vector2d& origin, int sectors,
                                                      const ForestParams& forest, const ClassMapParams& map);

}  // namespace tread
