#pragma once
// Escaping of untrusted text (airframe names, file paths, flag values) for each output format.
// Every string that comes from a file or a flag and reaches a gnuplot script, SVG/HTML or CSV
// goes through one of these.
#include <string>
#include <string_view>

namespace ftmr::io {

/// `text` safe to print on a terminal: every control character other than newline and tab
/// (C0 < 0x20 including CR, DEL 0x7f, and the C1 range U+0080..U+009F in UTF-8) is written as the
/// six characters \u00XX. Inside a JSON string that is the escape of the same character, so the
/// filter leaves a JSON document's meaning unchanged; in text it shows an ESC as "\u001b" instead
/// of obeying it.
std::string terminal_safe(std::string_view text);

/// True when `text` is well-formed UTF-8 (RFC 3629: no overlong forms, no surrogates, <= U+10FFFF).
bool valid_utf8(std::string_view text);

/// `text` with every byte that is not part of well-formed UTF-8 written as \xNN (for messages
/// about such text).
std::string utf8_display(std::string_view text);

/// `text` with every control character (< 0x20, 0x7f) replaced by a space: safe on one line of a
/// text report or a CSV comment.
std::string single_line(std::string_view text);

/// A gnuplot single-quoted string literal, quotes included: control characters become spaces,
/// a ' is doubled (gnuplot's escape inside single quotes; backslashes are literal there). Use it
/// with `noenhanced` so no character is read as enhanced-text markup.
std::string gnuplot_quote(std::string_view text);

/// A CSV field (RFC 4180): quoted when it holds a comma, quote, CR or LF; quotes doubled.
std::string csv_field(std::string_view text);

/// Text for HTML/SVG/XML content or attribute values: & < > " ' escaped, control characters
/// other than tab/newline replaced by spaces.
std::string xml_escape(std::string_view text);

}  // namespace ftmr::io
