#include "tread/runtime/FixedMaterialSource.hpp"

namespace tread {

FixedMaterialSource::FixedMaterialSource(std::string name, int index) : index_(index) {
  // names()[index] is the one material; lower indices are placeholders so that indices stay valid.
  for (int i = 0; i < index; ++i) names_.push_back("material" + std::to_string(i));
  names_.push_back(std::move(name));
}

std::shared_ptr<const MaterialSource> fixedMaterial(int index) {
  return std::make_shared<FixedMaterialSource>("material" + std::to_string(index), index);
}

}  // namespace tread
