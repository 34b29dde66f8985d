// Internal to sim/: a small JSON reader that keeps where every value was written, so that the
// readers of JSON formats (DeepMimic's character and motion files, sim/deepmimic.cpp) can name
// the file, line and column of a value that is wrong, not only of a syntax error. Never
// included outside sim/*.cpp and its tests.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace evo::sim::detail {

struct JsonMember;

/// One JSON value and where it starts.
struct Json {
  enum class Type : unsigned char { Null, Bool, Number, String, Array, Object };
  Type type = Type::Null;   ///< which kind of value
  bool boolean = false;     ///< Bool
  double number = 0.0;      ///< Number (finite: the reader refuses overflow)
  std::string string;       ///< String (UTF-8, escapes decoded)
  std::vector<Json> items;  ///< Array elements in order
  std::vector<JsonMember> members;  ///< Object members in file order (keys unique)
  int line = 0, column = 0; ///< 1-based position of the value's first character

  /// The member named `key` of an object, or nullptr (also for a value that is not an object).
  const Json* find(std::string_view key) const;
  /// The name of a type, for messages: "null", "a boolean", "a number", "a string", "an array", "an object".
  static const char* type_name(Type t);
};

/// One member of a JSON object: its key and value (a struct, not a std::pair, since a pair
/// needs Json complete where Json declares its members).
struct JsonMember {
  std::string first;   ///< the key
  Json second;         ///< the value
};

/// Parses a whole JSON text (RFC 8259: one value, whitespace around it). Throws evo::ParseError
/// naming `file`, line and column for a syntax error, a number out of double's range, a
/// duplicate object key, nesting deeper than 1000, or text after the value.
Json parse_json(std::string_view text, const std::string& file);

}  // namespace evo::sim::detail
