#pragma once
/// @file YamlText.hpp
/// Writing strings with yaml-cpp's emitter so that yaml-cpp's reader gives the same bytes back (internal
/// library tread::yaml): `out << YAML::Key << "name" << YAML::Value << YamlText{name}`.
///
/// yaml-cpp writes a plain scalar holding a carriage return as it is, and its reader then takes that byte for
/// part of a line break ("cdr\r" reads back as "cdr"); text with a control character is therefore written
/// double-quoted, where it is escaped. Other text stays plain, as other tools write it. Text that is not
/// UTF-8 cannot be carried by YAML at all (the emitter writes U+FFFD): readers whose values are written back
/// refuse it (core/Utf8.hpp).

#include <map>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace tread {

/// One string scalar.
struct YamlText {
  const std::string& value;
};
/// A block sequence of string scalars.
struct YamlTexts {
  const std::vector<std::string>& values;
};
/// A block map of string keys to string values.
struct YamlTextMap {
  const std::map<std::string, std::string>& entries;
};

YAML::Emitter& operator<<(YAML::Emitter& out, const YamlText& text);
YAML::Emitter& operator<<(YAML::Emitter& out, const YamlTexts& texts);
YAML::Emitter& operator<<(YAML::Emitter& out, const YamlTextMap& map);

}  // namespace tread
