#pragma once
/// @file JsonWriter.hpp
/// The one JSON writer of tread: every command's `--json` summary goes through it, so strings (paths with
/// quotes, control characters) are always escaped and non-finite numbers become null (RFC 8259).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace tread {

/// Builds one JSON text: objects and arrays nest, commas and escaping are handled.
/// Usage: `JsonWriter j; j.beginObject().key("out").value(path).key("scans").value(n).endObject(); j.str()`.
/// Misuse (a key outside an object, unbalanced ends) throws std::logic_error: it is a programming error.
class JsonWriter {
 public:
  JsonWriter& beginObject();
  JsonWriter& endObject();
  JsonWriter& beginArray();
  JsonWriter& endArray();
  /// The key of the next value (inside an object only).
  JsonWriter& key(std::string_view k);
  JsonWriter& value(std::string_view s);
  JsonWriter& value(const char* s) { return value(std::string_view(s)); }
  JsonWriter& value(const std::string& s) { return value(std::string_view(s)); }
  JsonWriter& value(double v);  ///< NaN and inf are written as null
  JsonWriter& value(int64_t v);
  JsonWriter& value(int v) { return value(static_cast<int64_t>(v)); }
  JsonWriter& value(size_t v);  ///< unsigned: all 64 bits (a seed above 2^63 stays positive)
  JsonWriter& value(bool v);
  JsonWriter& null();
  /// key(k).value(v) in one call.
  template <typename T>
  JsonWriter& field(std::string_view k, const T& v) {
    return key(k).value(v);
  }

  /// The text so far. @throw std::logic_error while an object or array is still open.
  const std::string& str() const;

  /// A JSON string literal with quotes: backslash, quote and control characters escaped.
  static std::string quote(std::string_view s);

 private:
  void beforeValue();
  std::string out_;
  struct Level {
    bool object;
    bool first = true;
    bool key_pending = false;
  };
  std::vector<Level> stack_;
};

}  // namespace tread
