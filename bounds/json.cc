#include "bounds/json.h"

#include <charconv>
#include <set>
#include <stdexcept>

namespace m3po::bounds {
namespace {

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

class Parser {
 public:
  Parser(const std::string& text, const std::string& where, const JsonLimits& limits)
      : s_(text), where_(where), limits_(limits) {}

  JsonValue Document() {
    if (s_.size() > limits_.max_bytes) {
      throw std::invalid_argument(where_ + ": JSON text of " + std::to_string(s_.size()) + " bytes exceeds the " +
                                  std::to_string(limits_.max_bytes) + "-byte limit");
    }
    JsonValue root;
    // Containers being filled, innermost last, each with its keys so far. A
    // value's address stays valid while it is on the stack: only the
    // innermost container's vector grows.
    std::vector<JsonValue*> open;
    std::vector<std::set<std::string>> keys;
    JsonValue* slot = &root;
    for (;;) {
      // A value goes into *slot.
      SkipSpace();
      const char c = Peek();
      if (c == '{' || c == '[') {
        ++i_;
        slot->type = c == '{' ? JsonValue::Type::kObject : JsonValue::Type::kArray;
        if (static_cast<int>(open.size()) >= limits_.max_depth) {
          Fail("nested deeper than " + std::to_string(limits_.max_depth) + " levels");
        }
        open.push_back(slot);
        keys.emplace_back();
        SkipSpace();
        if (Peek() != (c == '{' ? '}' : ']')) {
          slot = NextSlot(open.back(), keys.back());
          continue;
        }
        ++i_;
        open.pop_back();
        keys.pop_back();
      } else {
        Scalar(slot);
      }
      // A value is complete: close every container that ends here, or move to the next element.
      bool next = false;
      while (!open.empty() && !next) {
        SkipSpace();
        const bool object = open.back()->type == JsonValue::Type::kObject;
        const char d = Peek();
        if (d == ',') {
          ++i_;
          slot = NextSlot(open.back(), keys.back());
          next = true;
        } else if (d == (object ? '}' : ']')) {
          ++i_;
          open.pop_back();
          keys.pop_back();
        } else {
          Fail(std::string("expected ',' or '") + (object ? '}' : ']') + "', got " + Shown(d));
        }
      }
      if (!next) break;
    }
    SkipSpace();
    if (i_ != s_.size()) Fail("unexpected " + Shown(Peek()) + " after the document");
    return root;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    long line = 1, column = 1;
    for (std::size_t j = 0; j < i_ && j < s_.size(); ++j) {
      if (s_[j] == '\n' || (s_[j] == '\r' && (j + 1 >= s_.size() || s_[j + 1] != '\n'))) {
        ++line;
        column = 1;
      } else if (s_[j] != '\r') {
        ++column;
      }
    }
    throw std::invalid_argument(where_ + ":" + std::to_string(line) + ":" + std::to_string(column) + ": JSON " +
                                what);
  }

  char Peek() const { return i_ < s_.size() ? s_[i_] : '\0'; }
  bool AtEnd() const { return i_ >= s_.size(); }
  std::string Shown(char c) const {
    if (AtEnd()) return "end of input";
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) {
      return "byte " + std::to_string(static_cast<unsigned char>(c));
    }
    return std::string("'") + c + "'";
  }

  void SkipSpace() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r')) ++i_;
  }

  void Expect(char c) {
    if (Peek() != c) Fail(std::string("expected '") + c + "', got " + Shown(Peek()));
    ++i_;
  }

  // The slot of a container's next element; for an object, after reading its key and ':'.
  JsonValue* NextSlot(JsonValue* container, std::set<std::string>& seen) {
    if (container->type == JsonValue::Type::kArray) return &container->items.emplace_back();
    SkipSpace();
    if (Peek() != '"') Fail("expected a string key, got " + Shown(Peek()));
    const std::size_t key_at = i_;
    std::string key = String();
    if (!seen.insert(key).second) {
      i_ = key_at;
      Fail("duplicate key \"" + key + "\"");
    }
    SkipSpace();
    Expect(':');
    return &container->members.emplace_back(std::move(key), JsonValue()).second;
  }

  void Scalar(JsonValue* v) {
    const char c = Peek();
    if (c == '"') {
      v->type = JsonValue::Type::kString;
      v->text = String();
    } else if (c == '-' || IsDigit(c)) {
      Number(v);
    } else if (Literal("true")) {
      v->type = JsonValue::Type::kBool;
      v->boolean = true;
    } else if (Literal("false")) {
      v->type = JsonValue::Type::kBool;
    } else if (Literal("null")) {
      v->type = JsonValue::Type::kNull;
    } else {
      Fail("expected a value, got " + Shown(c));
    }
  }

  bool Literal(const char* word) {
    const std::string w(word);
    if (s_.compare(i_, w.size(), w) != 0) return false;
    i_ += w.size();
    return true;
  }

  // RFC 8259 section 6: -? (0 | [1-9][0-9]*) (. [0-9]+)? ([eE] [+-]? [0-9]+)?
  void Number(JsonValue* v) {
    const std::size_t start = i_;
    if (Peek() == '-') ++i_;
    if (Peek() == '0') {
      ++i_;
    } else if (IsDigit(Peek())) {
      while (IsDigit(Peek())) ++i_;
    } else {
      Fail("a number needs a digit after '-'");
    }
    if (Peek() == '.') {
      ++i_;
      if (!IsDigit(Peek())) Fail("a number needs a digit after '.'");
      while (IsDigit(Peek())) ++i_;
    }
    if (Peek() == 'e' || Peek() == 'E') {
      ++i_;
      if (Peek() == '+' || Peek() == '-') ++i_;
      if (!IsDigit(Peek())) Fail("a number needs a digit in its exponent");
      while (IsDigit(Peek())) ++i_;
    }
    v->type = JsonValue::Type::kNumber;
    v->text = s_.substr(start, i_ - start);
    const auto [end, ec] = std::from_chars(s_.data() + start, s_.data() + i_, v->number);
    if (ec == std::errc::result_out_of_range) {
      i_ = start;
      Fail("number " + v->text + " is outside the range of a double (it would be rounded to 0 or infinity)");
    }
    if (ec != std::errc() || end != s_.data() + i_) {
      i_ = start;
      Fail("number " + v->text + " does not parse");
    }
  }

  // At '"': the decoded string, as UTF-8.
  std::string String() {
    Expect('"');
    std::string out;
    for (;;) {
      if (AtEnd()) Fail("unterminated string");
      const char c = s_[i_];
      if (c == '"') {
        ++i_;
        return out;
      }
      if (static_cast<unsigned char>(c) < 0x20) {
        Fail("control character (byte " + std::to_string(static_cast<int>(c)) + ") in a string");
      }
      if (c != '\\') {
        out += c;
        ++i_;
        continue;
      }
      ++i_;
      const char e = Peek();
      ++i_;
      switch (e) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': AppendUtf8(CodePoint(), &out); break;
        default:
          --i_;
          Fail("unknown escape \\" + std::string(1, e));
      }
    }
  }

  unsigned Hex4() {
    unsigned v = 0;
    for (int k = 0; k < 4; ++k) {
      const char c = Peek();
      unsigned d = 0;
      if (IsDigit(c)) {
        d = c - '0';
      } else if (c >= 'a' && c <= 'f') {
        d = c - 'a' + 10;
      } else if (c >= 'A' && c <= 'F') {
        d = c - 'A' + 10;
      } else {
        Fail("\\u needs 4 hex digits");
      }
      v = v * 16 + d;
      ++i_;
    }
    return v;
  }

  // After "\u": one code point, joining a surrogate pair.
  unsigned CodePoint() {
    const unsigned hi = Hex4();
    if (hi >= 0xDC00 && hi <= 0xDFFF) Fail("lone low surrogate in \\u escape");
    if (hi < 0xD800 || hi > 0xDBFF) return hi;
    if (Peek() != '\\' || i_ + 1 >= s_.size() || s_[i_ + 1] != 'u') Fail("high surrogate without its low half");
    i_ += 2;
    const unsigned lo = Hex4();
    if (lo < 0xDC00 || lo > 0xDFFF) Fail("high surrogate without its low half");
    return 0x10000 + ((hi - 0xD800) << 10) + (lo - 0xDC00);
  }

  static void AppendUtf8(unsigned cp, std::string* out) {
    if (cp < 0x80) {
      *out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      *out += static_cast<char>(0xC0 | (cp >> 6));
      *out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      *out += static_cast<char>(0xE0 | (cp >> 12));
      *out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      *out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      *out += static_cast<char>(0xF0 | (cp >> 18));
      *out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      *out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      *out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  const std::string& s_;
  const std::string& where_;
  const JsonLimits& limits_;
  std::size_t i_ = 0;
};

}  // namespace

const JsonValue* JsonValue::Find(const std::string& key) const {
  if (type != Type::kObject) return nullptr;
  for (const auto& [k, v] : members) {
    if (k == key) return &v;
  }
  return nullptr;
}

const char* JsonValue::Describe(Type type) {
  switch (type) {
    case Type::kNull: return "null";
    case Type::kBool: return "true or false";
    case Type::kNumber: return "a number";
    case Type::kString: return "a string";
    case Type::kArray: return "an array";
    case Type::kObject: return "an object";
  }
  return "?";
}

JsonValue ParseJson(const std::string& text, const std::string& where, const JsonLimits& limits) {
  return Parser(text, where, limits).Document();
}

}  // namespace m3po::bounds
