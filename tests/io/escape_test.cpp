// Escaping rules, each checked against the format's own definition (RFC 4180 for CSV, XML 1.0
// predefined entities, gnuplot's doubled quote inside single-quoted strings).
#include <catch2/catch.hpp>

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
