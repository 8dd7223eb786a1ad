#pragma once
/// @file YamlMutation.hpp
/// Mutation test of a strict YAML loader: every scalar of a valid file in turn replaced by a string, a list,
/// a map, null, a bool, NaN, a negative and a huge number (and every list or map by a scalar). Each mutated
/// file must either load or give BadInput naming the file, the line and the key; never another code, an
/// exception or a crash. A replacement that can never be right for what it replaces (a list for a number,
/// 1e300 for a bounded number) must be refused.

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <variant>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "TestData.hpp"
#include "tread/core/Status.hpp"

namespace tread::test {

/// What the replaced node held in the valid file.
enum class MutatedKind {
  Number,  ///< a number: only the negative replacement may load (every value has a finite documented range)
  Bool,    ///< true / false: only `true` may load
  String,  ///< a name or path: lists, maps and null must be refused
  Node     ///< a list or a map, replaced by a scalar: always refused
};

/// One mutated document.
struct YamlMutation {
  std::string where;        ///< the replaced node, e.g. "sensors[0].mount.x" or "footprint[2][1]"
  std::string key;          ///< the key the loader must name: the path up to the last map key
  std::string replacement;  ///< YAML text of the replacement
  MutatedKind kind = MutatedKind::String;
  std::string text;  ///< the whole mutated document
};

/// Replacements of a scalar (YAML text).
inline const std::vector<std::string>& scalarReplacements() {
  static const std::vector<std::string> r = {"abc",    "''", "~",    "true", "[1, 2]", "[]",
                                             "{a: 1}", "{}", ".nan", "-1",   "1e300"};
  return r;
}

namespace detail {

using PathElement = std::variant<std::string, size_t>;

inline std::string render(const std::vector<PathElement>& path, size_t count) {
  std::string out;
  for (size_t i = 0; i < count; ++i) {
    // Appended piece by piece: g++ 12 warns falsely on operator+ from a literal (-Wstringop-overflow).
    if (const auto* k = std::get_if<std::string>(&path[i])) {
      if (!out.empty()) out += '.';
      out += *k;
    } else {
      out.append("[").append(std::to_string(std::get<size_t>(path[i]))).append("]");
    }
  }
  return out;
}

inline std::string keyOf(const std::vector<PathElement>& path) {
  size_t last = 0;
  for (size_t i = 0; i < path.size(); ++i)
    if (std::holds_alternative<std::string>(path[i])) last = i + 1;
  return render(path, last);
}

inline MutatedKind kindOf(const YAML::Node& n) {
  if (!n.IsScalar()) return MutatedKind::Node;
  const std::string& s = n.Scalar();
  if (s == "true" || s == "false") return MutatedKind::Bool;
  try {
    (void)n.as<double>();
    return MutatedKind::Number;
  } catch (const YAML::Exception&) {
    return MutatedKind::String;
  }
}

inline std::string withReplaced(const YAML::Node& root, const std::vector<PathElement>& path,
                                const YAML::Node& replacement) {
  YAML::Node copy = YAML::Clone(root);
  YAML::Node parent = copy;
  // reset() rebinds the handle; operator= would overwrite the node it refers to.
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    if (const auto* k = std::get_if<std::string>(&path[i]))
      parent.reset(parent[*k]);
    else
      parent.reset(parent[std::get<size_t>(path[i])]);
  }
  if (const auto* k = std::get_if<std::string>(&path.back()))
    parent[*k] = replacement;
  else
    parent[std::get<size_t>(path.back())] = replacement;
  YAML::Emitter out;
  out << copy;
  return std::string(out.c_str()) + "\n";
}

inline void collect(const YAML::Node& root, const YAML::Node& node, std::vector<PathElement>& path,
                    std::vector<YamlMutation>& out) {
  if (!path.empty()) {
    const MutatedKind kind = kindOf(node);
    const std::vector<std::string> node_replacements = {"abc", "-1"};
    for (const auto& text : kind == MutatedKind::Node ? node_replacements : scalarReplacements())
      out.push_back(
          {render(path, path.size()), keyOf(path), text, kind, withReplaced(root, path, YAML::Load(text))});
  }
  if (node.IsMap()) {
    for (const auto& kv : node) {
      path.emplace_back(kv.first.Scalar());
      collect(root, kv.second, path, out);
      path.pop_back();
    }
  } else if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i) {
      path.emplace_back(i);
      collect(root, node[i], path, out);
      path.pop_back();
    }
  }
}

}  // namespace detail

/// Every mutation of a valid document (see the file comment).
inline std::vector<YamlMutation> yamlMutations(const std::string& valid_text) {
  const YAML::Node root = YAML::Load(valid_text);
  std::vector<YamlMutation> out;
  std::vector<detail::PathElement> path;
  detail::collect(root, root, path, out);
  return out;
}

/// True if a replacement can never be a valid value for what it replaces.
inline bool mustBeRefused(const YamlMutation& m) {
  switch (m.kind) {
    case MutatedKind::Number:
      return m.replacement != "-1";
    case MutatedKind::Bool:
      return m.replacement != "true";
    case MutatedKind::String:
      return m.replacement == "~" || m.replacement.front() == '[' || m.replacement.front() == '{';
    case MutatedKind::Node:
      return true;
  }
  return true;
}

/// True if `message` names `key` as the reader does: 'key' or 'key[i]...' (the key of a list of maps).
inline bool namesKey(const std::string& message, const std::string& key) {
  for (size_t at = message.find("'" + key); at != std::string::npos; at = message.find("'" + key, at + 1)) {
    const size_t end = at + 1 + key.size();
    if (end < message.size() && (message[end] == '\'' || message[end] == '[')) return true;
  }
  return false;
}

/// Writes the valid document and every mutation of it to `dir / file_name` in turn and checks what `load`
/// (path -> Expected<T>) makes of each (see the file comment). @return the number of mutations run.
template <typename Load>
int checkYamlMutations(const std::string& valid_text, const std::filesystem::path& dir,
                       const std::string& file_name, Load load) {
  const std::string path = (dir / file_name).string();
  std::ofstream(path) << valid_text;
  {
    const Status s = load(path).status();
    EXPECT_TRUE(s.isOk()) << "the valid " << file_name << " must load: " << s.message();
  }
  int count = 0;
  for (const YamlMutation& m : yamlMutations(valid_text)) {
    std::ofstream(path, std::ios::trunc) << m.text;
    ++count;
    const std::string what = file_name + ": " + m.where + " := " + m.replacement;
    Status s;
    try {
      s = load(path).status();
    } catch (const std::exception& e) {
      ADD_FAILURE() << what << ": threw " << e.what();
      continue;
    } catch (...) {
      ADD_FAILURE() << what << ": threw a non-standard exception";
      continue;
    }
    if (s.isOk()) {
      EXPECT_FALSE(mustBeRefused(m)) << what << ": loaded, must be refused";
      continue;
    }
    EXPECT_EQ(s.code(), StatusCode::BadInput) << what << ": " << s.message();
    EXPECT_NE(s.message().find(path), std::string::npos) << what << ": names no file: " << s.message();
    EXPECT_NE(s.message().find("line "), std::string::npos) << what << ": names no line: " << s.message();
    EXPECT_TRUE(namesKey(s.message(), m.key)) << what << ": does not name '" << m.key << "': " << s.message();
    EXPECT_EQ(s.message().find('\n'), std::string::npos) << what << ": more than one line: " << s.message();
  }
  return count;
}

/// Writes each text to `path` in turn and checks that `load` refuses it with BadInput naming its key and the
/// file's line (the documented-range cases of a loader's test).
template <typename Load>
void expectRefusedNamingKey(const std::string& path,
                            std::initializer_list<std::pair<const char*, const char*>> cases, Load load) {
  for (const auto& [text, key] : cases) {
    std::ofstream(path, std::ios::trunc) << text;
    const Status s = load(path).status();
    ASSERT_FALSE(s.isOk()) << text;
    EXPECT_EQ(s.code(), StatusCode::BadInput) << text;
    EXPECT_TRUE(namesKey(s.message(), key)) << s.message();
    EXPECT_NE(s.message().find(path + ": line "), std::string::npos) << s.message();
  }
}

}  // namespace tread::test
