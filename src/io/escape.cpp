#include "ftmr/io/escape.hpp"

namespace ftmr::io {

namespace {
bool is_control(char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }
}  // namespace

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
