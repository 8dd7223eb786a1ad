#pragma once
/// @file TerrainForest.hpp
/// The random forest of the terrain-class map (the terrain-adaptive obstacle detection paper, Sec. IV-B): an
/// OpenCV cv::ml::RTrees classifier of the five cell features into street, grass, dirt and other, its votes,
/// and its model file (validated on load). OpenCV stays private to terrain/.

#include <array>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "tread/core/Status.hpp"
#include "tread/terrain/TerrainClass.hpp"
#include "tread/terrain/TerrainFeatureGrid.hpp"

namespace tread {
namespace detail {
class RTreesModel;
}  // namespace detail

/// Training parameters. Defaults: the paper's forest (Sec. VI): 6 trees, no depth limit, 2 variables tried
/// per split, at least 100 samples to split a node, Gini (OpenCV's only split criterion for classification).
struct ForestParams {
  int trees = 6;               ///< the TermCriteria is COUNT trees, no EPS
  int max_depth = 1 << 30;     ///< "no limit": OpenCV caps the depth at 25 (DTrees)
  int active_vars = 2;         ///< variables tried at each split
  int min_sample_count = 100;  ///< a node with fewer samples is not split
  /// Depth limit of the first training attempt. OpenCV reserves room for 2^limit nodes per tree
  /// (DTreesImpl::addTree): 2.6 GB of address space at its cap of 25. A limit that no tree reaches has not
  /// bound, so that forest is the one an unlimited depth grows; only when a tree reaches it is the forest
  /// trained again at max_depth (doc/terrain3d.md, "Forest").
  int first_depth_limit = 16;
};

/// One labelled training sample.
struct ForestSample {
  TerrainFeatureVector f{};
  TerrainClass label = TerrainClass::Other;
};

/// Votes of the trees per class (indexed by TerrainClass; 0 for a class the forest was not trained on).
using ForestVotes = std::array<int, kTerrainClassCount>;

class TerrainForest {
 public:
  TerrainForest();
  ~TerrainForest();
  TerrainForest(TerrainForest&&) noexcept;
  TerrainForest& operator=(TerrainForest&&) noexcept;

  /// Trains a forest. Deterministic: the thread's OpenCV generator (cv::theRNG(), which RTrees draws from) is
  /// seeded with a fixed seed for the training and restored afterwards.
  /// @return BadInput when there are no samples, fewer than two classes, a non-finite feature, or parameters
  ///   out of range (trees 1..1000, active_vars 1..5, min_sample_count >= 1, max_depth >= 1,
  ///   first_depth_limit >= 1).
  static Expected<TerrainForest> train(std::span<const ForestSample> samples,
                                       const ForestParams& params = {});

  /// Votes of every tree for one feature (sums to trees()).
  ForestVotes votes(const TerrainFeatureVector& f) const;
  /// Votes for many features in one call (faster). @param out receives one entry per feature.
  void votes(std::span<const TerrainFeatureVector> f, std::vector<ForestVotes>& out) const;

  int trees() const;
  /// The depth of the deepest tree (a root alone: 0), from the trained or loaded trees.
  int depth() const;
  /// Which classes the forest was trained on (the "classes in use" of the vote smoothing).
  const std::array<bool, kTerrainClassCount>& classesInUse() const { return in_use_; }
  int classCount() const;

  /// Writes the model file atomically (doc/terrain3d.md, "Forest model file"). @return BadInput / IoError
  ///   naming the path.
  Status save(const std::string& path) const;
  /// Reads and validates a model file. @return BadInput naming the file for a file that is not a forest
  ///   model, another format version, a truncated or altered payload (length and FNV-1a hash), a model
  ///   OpenCV cannot read, or one that is not a trained 5-feature classifier of these classes; NotFound when
  ///   absent.
  static Expected<TerrainForest> load(const std::string& path);

 private:
  /// The forest of a trained or loaded model.
  static TerrainForest fromModel(detail::RTreesModel&& model);

  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::array<bool, kTerrainClassCount> in_use_{};  ///< the model's classes, as classesInUse() returns them
};

}  // namespace tread
