#include "tread/yaml/YamlText.hpp"

#include <algorithm>

namespace tread {

namespace {

bool hasControlCharacter(const std::string& s) {
  return std::any_of(s.begin(), s.end(), [](char c) {
    const auto b = static_cast<unsigned char>(c);
    return b < 0x20 || b == 0x7F;
  });
}

}  // namespace

YAML::Emitter& emitText(YAML::Emitter& out, const std::string& s) {
  if (hasControlCharacter(s)) out << YAML::DoubleQuoted;
  return out << s;
}

YAML::Emitter& emitTexts(YAML::Emitter& out, const std::vector<std::string>& v) {
  out << YAML::BeginSeq;
  for (const auto& s : v) emitText(out, s);
  return out << YAML::EndSeq;
}

}  // namespace tread
