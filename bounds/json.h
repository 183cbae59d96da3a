// A strict JSON reader for the verifier's instance files (RFC 8259), written
// so that no input can crash or hang it: iterative (an explicit stack, no
// recursion), with a nesting limit, numbers kept apart from strings, numbers
// that overflow or underflow a double refused rather than rounded to inf or 0,
// and duplicate object keys refused. Errors name the source, line and column.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace m3po::bounds {

struct JsonValue {
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };

  Type type = Type::kNull;
  bool boolean = false;
  double number = 0.0;
  std::string text;  // kString: the decoded string; kNumber: the number as written.
  std::vector<JsonValue> items;                             // kArray.
  std::vector<std::pair<std::string, JsonValue>> members;   // kObject, in file order, keys unique.

  // The member named key of an object, or null (also for a non-object).
  const JsonValue* Find(const std::string& key) const;
  // "null", "true or false", "a number", "a string", "an array", "an object".
  static const char* Describe(Type type);
};

struct JsonLimits {
  int max_depth = 64;  // Arrays and objects nested at most this deep (an instance needs 4).
  // 16 MB: far above any instance the verifier checks in reasonable time (S = 64,
  // A = 8 is about 1.5 MB at 17 digits per probability).
  std::size_t max_bytes = std::size_t{16} << 20;
};

// Parses one JSON document (surrounding whitespace allowed, nothing else).
// Throws std::invalid_argument "WHERE:LINE:COL: JSON ..." on any violation.
JsonValue ParseJson(const std::string& text, const std::string& where, const JsonLimits& limits = {});

}  // namespace m3po::bounds
