#pragma once
/// @file FixedMaterialSource.hpp
/// The material source of a run on one terrain (`--terrain NAME`): the same material everywhere.

#include <memory>
#include <string>
#include <vector>

#include "tread/runtime/MaterialSource.hpp"

namespace tread {

/// One material everywhere, with certainty (`--terrain NAME`).
class FixedMaterialSource final : public MaterialSource {
 public:
  /// @param name the material. @param index its index in names() (lower indices are placeholders, so that
  ///   a caller's material indices stay valid).
  explicit FixedMaterialSource(std::string name, int index = 0);
  MaterialEstimate materialAt(double, double) const override { return {index_, 1.0f}; }
  const std::vector<std::string>& names() const override { return names_; }

 private:
  std::vector<std::string> names_;
  int index_;
};

/// A shared FixedMaterialSource giving `index` everywhere; its names are `index` + 1 placeholders
/// ("material0", ...).
std::shared_ptr<const MaterialSource> fixedMaterial(int index);

}  // namespace tread
