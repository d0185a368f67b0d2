// Escaping rules, each checked against the format's own definition (RFC 4180 for CSV, XML 1.0
// predefined entities, gnuplot's doubled quote inside single-quoted strings).
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "ftmr/io/escape.hpp"

using namespace ftmr::io;

TEST_CASE("gnuplot_quote doubles quotes and flattens control characters", "[io][escape]") {
  CHECK(gnuplot_quote("plain") == "'plain'");
  CHECK(gnuplot_quote("it's") == "'it''s'");
  CHECK(gnuplot_quote("a\nb\tc") == "'a b c'");
  CHECK(gnuplot_quote("'; system('id'); '") == "'''; system(''id''); '''");
  CHECK(gnuplot_quote("back\\slash \"q\"") == "'back\\slash \"q\"'");
}

TEST_CASE("csv_field quotes only when needed (RFC 4180)", "[io][escape]") {
  CHECK(csv_field("abc") == "abc");
  CHECK(csv_field("a,b") == "\"a,b\"");
  CHECK(csv_field("say \"hi\"") == "\"say \"\"hi\"\"\"");
  CHECK(csv_field("two\nlines") == "\"two\nlines\"");
}

TEST_CASE("xml_escape covers the five predefined entities", "[io][escape]") {
  CHECK(xml_escape("<a href=\"x\">&'</a>") == "&lt;a href=&quot;x&quot;&gt;&amp;&#39;&lt;/a&gt;");
  CHECK(xml_escape(std::string("bell\x07")) == "bell ");
  CHECK(single_line("a\r\nb") == "a  b");
}

TEST_CASE("terminal_safe writes control characters as u00XX escapes and keeps a JSON document's meaning", "[io][escape]") {
  // The retitling sequence of the hardening report: OSC "ESC ] 0 ; text BEL".
  CHECK(terminal_safe("q\x1b]0;PWNED\x07") == "q\\u001b]0;PWNED\\u0007");
  CHECK(terminal_safe("line 1\nline\t2") == "line 1\nline\t2");   // newline and tab stay
  CHECK(terminal_safe("over\rwrite") == "over\\u000dwrite");      // CR would overwrite the line
  CHECK(terminal_safe("del\x7f") == "del\\u007f");
  CHECK(terminal_safe("csi\xc2\x9b" "2J") == "csi\\u009b2J");      // C1 CSI (U+009B) in UTF-8
  CHECK(terminal_safe("caf\xc3\xa9 \xe2\x82\xac") == "caf\xc3\xa9 \xe2\x82\xac");  // other UTF-8 untouched
  // Inside a JSON string \u00XX is the escape of the same character (RFC 8259 sec. 7): the parser
  // gives back the original text.
  const std::string raw = "name\x7f\xc2\x85 end";
  CHECK(nlohmann::json::parse("\"" + terminal_safe(raw) + "\"").get<std::string>() == raw);
}

TEST_CASE("valid_utf8 follows RFC 3629 and utf8_display shows the bad bytes", "[io][escape]") {
  CHECK(valid_utf8("plain ascii"));
  CHECK(valid_utf8("\xc3\xa9\xe2\x82\xac\xf0\x9f\x9a\x81"));  // U+00E9, U+20AC, U+1F681
  CHECK_FALSE(valid_utf8("\xff"));                  // never in UTF-8
  CHECK_FALSE(valid_utf8("\xc0\xaf"));              // overlong "/"
  CHECK_FALSE(valid_utf8("\xed\xa0\x80"));          // surrogate U+D800
  CHECK_FALSE(valid_utf8("\xf4\x90\x80\x80"));      // U+110000, above the range
  CHECK_FALSE(valid_utf8("\xe2\x82"));              // truncated sequence
  CHECK(utf8_display("a\xff" "b\xc3\xa9") == "a\\xffb\xc3\xa9");
}
