#include "acausim/engine/io/JsonWriter.h"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace acausim {

void JsonWriter::newLine(std::size_t depth) {
  out_.push_back('\n');
  out_.append(depth, ' ');
}

void JsonWriter::beforeValue() {
  if (levels_.empty()) {
    if (wroteRoot_) throw std::logic_error("JsonWriter: a second value at the top level");
    wroteRoot_ = true;
    return;
  }
  Level& level = levels_.back();
  if (level.object) {
    if (level.keyDue) throw std::logic_error("JsonWriter: a value where an object's key is due");
    level.keyDue = true;
    return;  // key() wrote the separator and the line
  }
  if (!level.empty) out_.push_back(',');
  level.empty = false;
  newLine(levels_.size());
}

JsonWriter& JsonWriter::key(std::string_view name) {
  if (levels_.empty() || !levels_.back().object || !levels_.back().keyDue)
    throw std::logic_error("JsonWriter: a key outside an object, or two keys in a row");
  Level& level = levels_.back();
  if (!level.empty) out_.push_back(',');
  level.empty = false;
  level.keyDue = false;
  newLine(levels_.size());
  appendEscaped(name);
  out_.append(": ");
  return *this;
}

JsonWriter& JsonWriter::beginObject() {
  beforeValue();
  out_.push_back('{');
  levels_.push_back({true, true, true});
  return *this;
}

JsonWriter& JsonWriter::beginArray() {
  beforeValue();
  out_.push_back('[');
  levels_.push_back({false, true, true});
  return *this;
}

JsonWriter& JsonWriter::endObject() {
  if (levels_.empty() || !levels_.back().object || !levels_.back().keyDue)
    throw std::logic_error("JsonWriter: endObject without its object, or after a key without its value");
  const bool empty = levels_.back().empty;
  levels_.pop_back();
  if (!empty) newLine(levels_.size());
  out_.push_back('}');
  return *this;
}

JsonWriter& JsonWriter::endArray() {
  if (levels_.empty() || levels_.back().object) throw std::logic_error("JsonWriter: endArray without its array");
  const bool empty = levels_.back().empty;
  levels_.pop_back();
  if (!empty) newLine(levels_.size());
  out_.push_back(']');
  return *this;
}

JsonWriter& JsonWriter::value(std::string_view text) {
  beforeValue();
  appendEscaped(text);
  return *this;
}

JsonWriter& JsonWriter::value(double number) {
  if (!std::isfinite(number)) return null();
  beforeValue();
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, number);
  const std::string_view digits(buffer, static_cast<std::size_t>(result.ptr - buffer));
  out_.append(digits);
  if (digits.find_first_of(".e") == std::string_view::npos) out_.append(".0");
  return *this;
}

JsonWriter& JsonWriter::integer(long number) {
  beforeValue();
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, number);
  out_.append(buffer, result.ptr);
  return *this;
}

JsonWriter& JsonWriter::value(bool flag) {
  beforeValue();
  out_.append(flag ? "true" : "false");
  return *this;
}

JsonWriter& JsonWriter::null() {
  beforeValue();
  out_.append("null");
  return *this;
}

namespace {

// The length of the valid UTF-8 sequence at text[i] (RFC 3629: no overlong forms, no
// surrogates, nothing above U+10FFFF), or 0 if the bytes there are not one.
std::size_t utf8SequenceLength(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  std::size_t length = 0;
  unsigned int low = 0x80, high = 0xBF;  // the allowed range of the second byte
  if (lead >= 0xC2 && lead <= 0xDF) length = 2;
  else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    if (lead == 0xE0) low = 0xA0;
    if (lead == 0xED) high = 0x9F;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    if (lead == 0xF0) low = 0x90;
    if (lead == 0xF4) high = 0x8F;
  } else return 0;
  if (i + length > text.size()) return 0;
  if (byte(i + 1) < low || byte(i + 1) > high) return 0;
  for (std::size_t k = 2; k < length; ++k)
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  return length;
}

}  // namespace

void JsonWriter::appendEscaped(std::string_view text) {
  static const char hex[] = "0123456789abcdef";
  out_.push_back('"');
  for (std::size_t i = 0; i < text.size();) {
    // A run of characters that stand for themselves (nearly all of a name) in one append.
    std::size_t plain = i;
    while (plain < text.size()) {
      const unsigned char p = static_cast<unsigned char>(text[plain]);
      if (p < 0x20 || p >= 0x80 || p == '"' || p == '\\') break;
      ++plain;
    }
    if (plain > i) {
      out_.append(text.data() + i, plain - i);
      i = plain;
      continue;
    }
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x80) {
      const std::size_t length = utf8SequenceLength(text, i);
      if (length == 0) {
        out_.append("\xEF\xBF\xBD");  // U+FFFD, the replacement character
        ++i;
      } else {
        out_.append(text.substr(i, length));
        i += length;
      }
      continue;
    }
    switch (c) {
      case '"': out_.append("\\\""); break;
      case '\\': out_.append("\\\\"); break;
      case '\n': out_.append("\\n"); break;
      case '\t': out_.append("\\t"); break;
      case '\r': out_.append("\\r"); break;
      case '\b': out_.append("\\b"); break;
      case '\f': out_.append("\\f"); break;
      default:
        if (c < 0x20) {
          out_.append("\\u00");
          out_.push_back(hex[c >> 4]);
          out_.push_back(hex[c & 15]);
        } else out_.push_back(static_cast<char>(c));
    }
    ++i;
  }
  out_.push_back('"');
}

}  // namespace acausim
