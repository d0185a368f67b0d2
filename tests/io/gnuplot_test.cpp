// SVG plots through gnuplot with hostile titles: nothing is executed, the SVG stays valid XML
// (parsed with tinyxml2), and the title text survives literally. gnuplot is installed by
// scripts/setup.sh: its absence is a failure here, not a skip.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tinyxml2.h>
#include <unistd.h>

#include "ftmr/io/escape.hpp"
#include "ftmr/io/gnuplot.hpp"

namespace fs = std::filesystem;
using namespace ftmr::io;

namespace {
std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}
}  // namespace

TEST_CASE("write_svg_plot: hostile titles run nothing and give valid SVG", "[io][gnuplot]") {
  REQUIRE(gnuplot_available());
  const fs::path d = fs::temp_directory_path() / ("ftmr_gnuplot_test_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  const fs::path marker = d / "pwned";
  const std::vector<std::string> names = {
      "quad\"rotor", "x'; system('touch " + marker.string() + "'); '", "`touch " + marker.string() + "`",
      "<script>&amp;</script>", "a\nset output '" + marker.string() + "'\nplot x", "under_score^{sup}@"};
  int k = 0;
  for (const std::string& name : names) {
    const fs::path svg = d / ("plot" + std::to_string(k++) + ".svg");
    const std::string script = gnuplot_datablock("d", "# header\nx,y\n0,1\n1,2\n2,4\n") +
                               "set datafile separator ','\nset title " + gnuplot_quote(name) +
                               " noenhanced\nplot $d skip 1 using 1:2 with lines title " + gnuplot_quote(name) +
                               " noenhanced\n";
    const PlotReport r = write_svg_plot(svg, script);
    INFO(name << " -> " << r.message);
    REQUIRE(r);
    tinyxml2::XMLDocument doc;
    const std::string text = slurp(svg);
    REQUIRE(doc.Parse(text.c_str(), text.size()) == tinyxml2::XML_SUCCESS);
    CHECK(std::string(doc.RootElement()->Name()) == "svg");
  }
  CHECK_FALSE(fs::exists(marker));
  // The literal quote of the first name is in the SVG text (escaped as XML by gnuplot or not at all).
  const std::string first = slurp(d / "plot0.svg");
  CHECK((first.find("quad\"rotor") != std::string::npos || first.find("quad&quot;rotor") != std::string::npos));
  fs::remove_all(d);
}

TEST_CASE("write_svg_plot: a failing script is a status, not a file", "[io][gnuplot]") {
  REQUIRE(gnuplot_available());
  const fs::path d = fs::temp_directory_path() / ("ftmr_gnuplot_fail_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  const PlotReport r = write_svg_plot(d / "bad.svg", "plot $undefined_block using 1:2\n");
  CHECK(r.status == PlotStatus::kGnuplotFailed);
  CHECK_FALSE(r.message.empty());
  CHECK_FALSE(fs::exists(d / "bad.svg"));
  fs::remove_all(d);
}

TEST_CASE("gnuplot_datablock drops comments and blank lines", "[io][gnuplot]") {
  CHECK(gnuplot_datablock("d", "# c\n1,2\n\n3,4") == "$d << FTMR_END_OF_DATA\n1,2\n3,4\nFTMR_END_OF_DATA\n");
}
