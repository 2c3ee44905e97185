#include "core/text_lines.h"

#include <cstdint>
#include <cstdio>

namespace lg {

line_cursor::line_cursor(std::string_view text) : text_(text) {
  if (text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;
}

bool line_cursor::next(std::string_view& line) {
  if (pos_ >= text_.size()) return false;
  size_t end = pos_;
  while (end < text_.size() && text_[end] != '\n' && text_[end] != '\r') ++end;
  line = text_.substr(pos_, end - pos_);
  if (end < text_.size() && text_[end] == '\r' && end + 1 < text_.size() && text_[end + 1] == '\n') ++end;
  pos_ = end + 1;
  ++line_;
  return true;
}

namespace {

// Length of the valid UTF-8 sequence at s[i] that encodes a character safe to show (not a C1
// control, nor a bidirectional override that reorders what a terminal shows), else 0.
size_t safe_utf8_length(std::string_view s, size_t i) {
  const auto b = [&](size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(i);
  size_t n = 0;
  uint32_t cp = 0;
  if (c >= 0xC2 && c <= 0xDF) n = 2, cp = c & 0x1Fu;
  else if (c >= 0xE0 && c <= 0xEF) n = 3, cp = c & 0x0Fu;
  else if (c >= 0xF0 && c <= 0xF4) n = 4, cp = c & 0x07u;
  else return 0;
  if (i + n > s.size()) return 0;
  for (size_t k = 1; k < n; ++k) {
    if ((b(i + k) & 0xC0u) != 0x80u) return 0;
    cp = cp << 6 | (b(i + k) & 0x3Fu);
  }
  const uint32_t smallest[5] = {0, 0, 0x80, 0x800, 0x10000};
  if (cp < smallest[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;  // overlong, surrogate
  if (cp <= 0x9F) return 0;                                                           // C1 controls
  if ((cp >= 0x202A && cp <= 0x202E) || (cp >= 0x2066 && cp <= 0x2069)) return 0;      // bidi overrides
  return n;
}

void append_escaped(std::string& out, std::string_view s, size_t i, bool keep_lines, size_t& used) {
  const unsigned char c = static_cast<unsigned char>(s[i]);
  if ((c >= 0x20 && c < 0x7F) || (keep_lines && (c == '\n' || c == '\t'))) {
    out += char(c);
    used = 1;
    return;
  }
  const size_t n = c >= 0x80 ? safe_utf8_length(s, i) : 0;
  if (n > 0) {
    out.append(s.substr(i, n));
    used = n;
    return;
  }
  char b[8];
  std::snprintf(b, sizeof b, "\\x%02X", unsigned(c));
  out += b;
  used = 1;
}

}  // namespace

std::string printable_excerpt(std::string_view bytes, size_t max_bytes) {
  std::string out;
  size_t i = 0;
  while (i < bytes.size() && i < max_bytes) {
    size_t used = 1;
    append_escaped(out, bytes, i, false, used);
    i += used;
  }
  if (i < bytes.size()) out += "...";
  return out;
}

std::string terminal_safe(std::string_view message) {
  std::string out;
  out.reserve(message.size());
  for (size_t i = 0; i < message.size();) {
    size_t used = 1;
    append_escaped(out, message, i, true, used);
    i += used;
  }
  return out;
}

}  // namespace lg
