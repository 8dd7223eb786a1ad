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

YAML::Emitter& operator<<(YAML::Emitter& out, const YamlText& text) {
  if (hasControlCharacter(text.value)) out << YAML::DoubleQuoted;
  return out << text.value;
}

YAML::Emitter& operator<<(YAML::Emitter& out, const YamlTexts& texts) {
  out << YAML::BeginSeq;
  for (const auto& s : texts.values) out << YamlText{s};
  return out << YAML::EndSeq;
}

YAML::Emitter& operator<<(YAML::Emitter& out, const YamlTextMap& map) {
  out << YAML::BeginMap;
  for (const auto& [k, v] : map.entries) out << YAML::Key << YamlText{k} << YAML::Value << YamlText{v};
  return out << YAML::EndMap;
}

}  // namespace tread
