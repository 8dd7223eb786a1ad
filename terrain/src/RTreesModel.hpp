#pragma once
/// @file RTreesModel.hpp
/// Internal to terrain/: the OpenCV cv::ml::RTrees classification forest behind TerrainForest and
/// TraversabilityForest (deterministic training, votes, and the validated model file of doc/terrain3d.md, "Forest
/// model file"). OpenCV stays out of every public header.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "tread/core/Status.hpp"
#include "tread/terrain/TerrainForest.hpp"

namespace tread::detail {

/// What a model file says about itself, besides the OpenCV payload.
struct RTreesHeader {
  std::string magic;                       ///< first line, names the kind of forest and its format
  int trees = 0;
  std::vector<int> classes;                ///< class ids the forest was trained on, ascending
  std::vector<std::string> feature_names;  ///< one per input column, in order
};

/// A trained classification forest over `features()` float columns with integer class ids.
class RTreesModel {
 public:
  RTreesModel();
  ~RTreesModel();
  RTreesModel(RTreesModel&&) noexcept;
  RTreesModel& operator=(RTreesModel&&) noexcept;

  /// Trains on a row-major matrix x (rows x cols) with class ids y (0 .. 254). Deterministic: OpenCV's
  /// thread generator is seeded for the training and restored afterwards. A first attempt at
  /// `first_depth_limit` is kept unless a tree reaches it (doc/terrain3d.md, "Forest").
  /// @return BadInput (prefixed by `kind`, e.g. "terrain forest") for no rows, a non-finite value (naming the row and column name),
  ///   fewer than two classes or parameters out of range; Internal when OpenCV fails.
  static Expected<RTreesModel> train(std::span<const float> x, std::span<const int> y,
                                     std::span<const std::string> feature_names, const ForestParams& params,
                                     const std::string& kind);

  /// Votes per class id for rows of x: out[row * (max_class + 1) + class] (0 for a class not trained on).
  void votes(std::span<const float> x, int max_class, std::vector<int>& out) const;

  int features() const { return static_cast<int>(header_.feature_names.size()); }
  int trees() const { return header_.trees; }
  const std::vector<int>& classes() const { return header_.classes; }
  const std::vector<std::string>& featureNames() const { return header_.feature_names; }
  /// The depth of the deepest tree (a root alone: 0).
  int depth() const;

  /// Writes the model file atomically: header (magic, format version, trees, classes by name, features),
  /// the payload's length and FNV-1a hash, then the OpenCV model. @param class_name names a class id.
  Status save(const std::string& path, const std::string& magic,
              const std::function<std::string(int)>& class_name) const;
  /// Reads and validates a model file of this magic. @param class_id resolves a class name (nullopt:
  ///   unknown). @return BadInput naming the file for another magic or version, a truncated or altered
  ///   payload, an unknown class or header key, a payload that is not a trained classifier over the
  ///   header's features, or trees voting for a class the header does not name; NotFound when absent.
  /// @param kind names the forest in messages ("not a <kind> model"). @param expected_features when not
  ///   empty, the header's features must be exactly these.
  static Expected<RTreesModel> load(const std::string& path, const std::string& magic, const std::string& kind,
                                    const std::function<std::optional<int>(const std::string&)>& class_id,
                                    std::span<const std::string> expected_features);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  RTreesHeader header_;
};

}  // namespace tread::detail
