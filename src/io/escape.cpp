#include "ftmr/io/escape.hpp"

namespace ftmr::io {

namespace {
bool is_control(char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }
}  // namespace

std::string terminal_safe(std::string_view text) {
  static const char* const hex = "0123456789abcdef";
  std::string s;
  s.reserve(text.size());
  auto escaped = [&](unsigned v) {
    s += "\\u00";
    s += hex[(v >> 4) & 0xf];
    s += hex[v & 0xf];
  };
  for (size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n' || c == '\t') s += static_cast<char>(c);
    else if (c < 0x20 || c == 0x7f) escaped(c);
    else if (c == 0xc2 && i + 1 < text.size() && static_cast<unsigned char>(text[i + 1]) >= 0x80 &&
             static_cast<unsigned char>(text[i + 1]) <= 0x9f) {
      escaped(static_cast<unsigned char>(text[i + 1]));  // UTF-8 of U+0080..U+009F (C1 controls)
      ++i;
    } else s += static_cast<char>(c);
  }
  return s;
}

namespace {

/// Length of the well-formed UTF-8 sequence at text[i], 0 if there is none.
size_t utf8_sequence(std::string_view t, size_t i) {
  const auto b = [&](size_t k) { return k < t.size() ? static_cast<unsigned char>(t[k]) : 0u; };
  const unsigned c = b(i);
  auto cont = [&](size_t k) { return (b(k) & 0xc0u) == 0x80u; };
  if (c < 0x80) return 1;
  if (c >= 0xc2 && c <= 0xdf) return cont(i + 1) ? 2 : 0;
  if (c >= 0xe0 && c <= 0xef) {
    const unsigned lo = c == 0xe0 ? 0xa0 : 0x80, hi = c == 0xed ? 0x9f : 0xbf;  // no overlong, no surrogates
    return b(i + 1) >= lo && b(i + 1) <= hi && cont(i + 2) ? 3 : 0;
  }
  if (c >= 0xf0 && c <= 0xf4) {
    const unsigned lo = c == 0xf0 ? 0x90 : 0x80, hi = c == 0xf4 ? 0x8f : 0xbf;  // no overlong, <= U+10FFFF
    return b(i + 1) >= lo && b(i + 1) <= hi && cont(i + 2) && cont(i + 3) ? 4 : 0;
  }
  return 0;
}

}  // namespace

bool valid_utf8(std::string_view text) {
  for (size_t i = 0; i < text.size();) {
    const size_t n = utf8_sequence(text, i);
    if (n == 0) return false;
    i += n;
  }
  return true;
}

std::string utf8_display(std::string_view text) {
  static const char* const hex = "0123456789abcdef";
  std::string s;
  for (size_t i = 0; i < text.size();) {
    const size_t n = utf8_sequence(text, i);
    if (n == 0) {
      const auto c = static_cast<unsigned char>(text[i]);
      s += "\\x";
      s += hex[c >> 4];
      s += hex[c & 0xf];
      ++i;
    } else {
      s.append(text.substr(i, n));
      i += n;
    }
  }
  return s;
}

std::string single_line(std::string_view text) {
  std::string s(text);
  for (char& c : s)
    if (is_control(c)) c = ' ';
  return s;
}

std::string gnuplot_quote(std::string_view text) {
  std::string s = "'";
  for (char c : text) {
    if (c == '\'') s += "''";
    else s += is_control(c) ? ' ' : c;
  }
  return s + "'";
}

std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string s = "\"";
  for (char c : text) s += c == '"' ? std::string("\"\"") : std::string(1, c);
  return s + "\"";
}

std::string xml_escape(std::string_view text) {
  std::string s;
  s.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': s += "&amp;"; break;
      case '<': s += "&lt;"; break;
      case '>': s += "&gt;"; break;
      case '"': s += "&quot;"; break;
      case '\'': s += "&#39;"; break;
      case '\t':
      case '\n': s += c; break;
      default: s += is_control(c) ? ' ' : c;
    }
  }
  return s;
}

}  // namespace ftmr::io
