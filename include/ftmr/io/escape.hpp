#pragma once
// Escaping of untrusted text (airframe names, file paths, flag values) for each output format.
// Every string that comes from a file or a flag and reaches a gnuplot script, SVG/HTML or CSV
// goes through one of these.
#include <string>
#include <string_view>

namespace ftmr::io {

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
