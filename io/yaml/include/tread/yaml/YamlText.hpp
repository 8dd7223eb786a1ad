#pragma once
/// @file YamlText.hpp
/// Writing a string with yaml-cpp's emitter so that yaml-cpp's reader gives the same bytes back (internal
/// library tread::yaml).

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace tread {

/// Writes `s` as the next scalar. yaml-cpp writes a plain scalar holding a carriage return as it is, and its
/// reader then takes that byte for part of a line break ("cdr\r" reads back as "cdr"); text with a control
/// character is therefore written double-quoted, where it is escaped. Other text stays plain, as other tools
/// write it. Text that is not UTF-8 cannot be carried by YAML at all (the emitter writes U+FFFD): readers whose
/// values are written back refuse it (core/Utf8.hpp).
YAML::Emitter& emitText(YAML::Emitter& out, const std::string& s);
/// A block sequence of strings, each through emitText.
YAML::Emitter& emitTexts(YAML::Emitter& out, const std::vector<std::string>& v);

}  // namespace tread
