// ftmr-html-report end to end, checked in a real headless browser (Debian's chromium, installed
// by scripts/test.sh): a results folder written by the CLIs themselves becomes one HTML file that
// needs no network, renders, runs its one script without error (it parses every embedded JSON
// block and writes the count into the page), and shows the key numbers of the JSON in the DOM.
// The expected numbers are read from the CLIs' JSON here, independently of the renderer.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <unistd.h>

#include "run_process.hpp"

namespace fs = std::filesystem;
using ftmr::test::run_process;
using ftmr::test::slurp;

namespace {

const std::string kAf = std::string(FTMR_DATA_DIR) + "/airframes/";

std::string g4(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

/// The browser: $FTMR_CHROMIUM or /usr/bin/chromium. A missing browser FAILS the test.
std::string chromium() {
  const char* env = std::getenv("FTMR_CHROMIUM");
  return env && *env ? env : "/usr/bin/chromium";
}

ftmr::test::RunResult browser(const std::vector<std::string>& args) {
  std::vector<std::string> a = {"120", chromium(), "--headless", "--no-sandbox", "--disable-gpu",
                                "--disable-dev-shm-usage", "--no-first-run", "--user-data-dir=" +
                                    (fs::temp_directory_path() / ("ftmr_chromium_" + std::to_string(::getpid()))).string()};
  a.insert(a.end(), args.begin(), args.end());
  return run_process("/usr/bin/timeout", a);
}

}  // namespace

TEST_CASE("ftmr-html-report: a report of real CLI output renders in headless chromium with its key numbers",
          "[apps][html]") {
  REQUIRE(fs::exists(chromium()));  // scripts/test.sh installs chromium; without it this test fails
  const fs::path dir = ftmr::test::scratch_dir("html_report", "out");

  // Inputs written by the CLIs.
  auto phipe = run_process(FTMR_OPTIMISE_PHIPE_EXE, {"--airframe", kAf + "quadrotor_paper.toml", "--failed-rotor", "4",
                                                     "--solver", "nlopt", "--json"});
  REQUIRE(phipe.code == 0);
  { std::ofstream(dir / "phipe.json") << phipe.out; }
  auto rep = run_process(FTMR_REPORT_EXE, {"--out", (dir / "report.json").string()});
  REQUIRE(rep.code == 0);

  auto html = run_process(FTMR_HTML_REPORT_EXE, {"--in", dir.string()});
  INFO("ftmr-html-report stderr: " << html.err);
  REQUIRE(html.code == 0);
  const fs::path page = dir / "report.html";
  REQUIRE(fs::is_regular_file(page));
  const std::string text = slurp(page);
  CHECK(text.find("http://") == std::string::npos);  // self-contained: no URL to fetch
  CHECK(text.find("https://") == std::string::npos);

  // Expected figures, from the CLIs' JSON.
  const auto pj = nlohmann::json::parse(phipe.out);
  const std::string phi_opt = g4(pj.at("phi_pe_opt_deg").get<double>());
  const auto rj = nlohmann::json::parse(slurp(dir / "report.json"));
  // The headline counts ftmr-report's survival classes (docs/verdict-robustness.md §7).
  int survived = 0, boundary = 0, fragile = 0, n = 0;
  for (const auto& a : rj.at("airframes"))
    if (a.at("name") == "quadrotor_paper")
      for (const auto& f : a.at("single_failures")) {
        ++n;
        const std::string cls = f.at("survival");
        survived += cls == "survived";
        boundary += cls == "boundary";
        fragile += cls == "fragile";
      }
  REQUIRE(n == 4);

  const auto dom = browser({"--dump-dom", "file://" + page.string()});
  INFO("chromium stderr (tail): " << dom.err.substr(dom.err.size() > 2000 ? dom.err.size() - 2000 : 0));
  REQUIRE(dom.code == 0);
  // The script ran and every embedded block is valid JSON after the escaping.
  CHECK(dom.out.find("embedded JSON blocks parsed: 2, failed: 0") != std::string::npos);
  CHECK(dom.out.find("id=\"phi-pe-opt\">" + phi_opt + "<") != std::string::npos);
  CHECK(dom.out.find("<td>quadrotor_paper</td>") != std::string::npos);
  CHECK(dom.out.find(std::to_string(survived) + " survived, " + std::to_string(boundary) + " boundary, " +
                     std::to_string(fragile) + " fragile of " + std::to_string(n)) != std::string::npos);
  CHECK(dom.out.find("id=\"survival-rule\"") != std::string::npos);  // the threshold is stated

  // A screenshot is a PNG of real size (the page was laid out and painted).
  const fs::path png = dir / "report.png";
  const auto shot = browser({"--window-size=1280,2400", "--screenshot=" + png.string(), "file://" + page.string()});
  REQUIRE(shot.code == 0);
  const std::string bytes = slurp(png);
  REQUIRE(bytes.size() > 20000);
  CHECK(bytes.compare(1, 3, "PNG") == 0);
}

TEST_CASE("ftmr-html-report: an envelope is drawn once with phi_0 across, and phi renders as the glyph", "[apps][html]") {
  // A results folder as scripts/run.sh lays it out: envelope.json and envelope/ with the gnuplot
  // heat maps, phipe/ with the phi_PE sweep plot.
  REQUIRE(fs::exists(chromium()));
  const fs::path dir = ftmr::test::scratch_dir("html_report", "once");
  auto env = run_process(FTMR_VERIFY_ENVELOPE_EXE,
                         {"--airframe", kAf + "quadrotor_paper.toml", "--failed-rotor", "4", "--phi0-range", "-10",
                          "10", "--theta0-range", "0", "10", "--step", "10", "--duration", "2", "--out",
                          (dir / "envelope").string(), "--json"});
  REQUIRE(env.code == 0);
  { std::ofstream(dir / "envelope.json") << env.out; }
  auto phipe = run_process(FTMR_OPTIMISE_PHIPE_EXE, {"--airframe", kAf + "quadrotor_paper.toml", "--failed-rotor", "4",
                                                     "--solver", "nlopt", "--plot", "--out", (dir / "phipe").string()});
  REQUIRE(phipe.code == 0);
  REQUIRE(fs::exists(dir / "envelope" / "envelope_PD.svg"));
  REQUIRE(fs::exists(dir / "phipe" / "phi_pe_sweep.svg"));
  // The gnuplot map: phi_0 on x (xlabel), theta_0 on y, and the phi_PE plot writes the glyph
  // U+03C6 (UTF-8 CF 86), not the Symbol-font letter f.
  const std::string map = slurp(dir / "envelope" / "envelope_PD.svg");
  CHECK(map.find("phi_0 [deg]") != std::string::npos);
  const std::string sweep = slurp(dir / "phipe" / "phi_pe_sweep.svg");
  CHECK(sweep.find("\xcf\x86") != std::string::npos);
  CHECK(sweep.find("Symbol") == std::string::npos);

  auto html = run_process(FTMR_HTML_REPORT_EXE, {"--in", dir.string()});
  INFO("ftmr-html-report stderr: " << html.err);
  REQUIRE(html.code == 0);
  const auto dom = browser({"--dump-dom", "file://" + (dir / "report.html").string()});
  REQUIRE(dom.code == 0);
  // One map per controller (three: PD, SMC, BSC) from the JSON; the gnuplot envelope_*.svg of the
  // same sweep is not drawn a second time, the phi_PE plot is.
  size_t maps = 0;
  for (size_t at = dom.out.find("alt=\"envelope "); at != std::string::npos; at = dom.out.find("alt=\"envelope ", at + 1))
    ++maps;
  CHECK(maps == 3);
  CHECK(dom.out.find("envelope_PD.svg") == std::string::npos);
  CHECK(dom.out.find("phi_pe_sweep.svg") != std::string::npos);
}

TEST_CASE("ftmr-html-report: bad input exits 2 naming the folder or file, and writes nothing", "[apps][html]") {
  const fs::path dir = ftmr::test::scratch_dir("html_report", "bad");
  auto none = run_process(FTMR_HTML_REPORT_EXE, {"--in", (dir / "missing").string()});
  CHECK(none.code == 2);
  CHECK(none.err.find("missing: not a directory of results") != std::string::npos);
  { std::ofstream(dir / "phipe.json") << "{\"phi_pe_opt_deg\": 56.7"; }  // truncated JSON
  auto bad = run_process(FTMR_HTML_REPORT_EXE, {"--in", dir.string()});
  CHECK(bad.code == 2);
  CHECK(bad.err.find("phipe.json: not a JSON document the report can read") != std::string::npos);
  CHECK(!fs::exists(dir / "report.html"));
  auto flag = run_process(FTMR_HTML_REPORT_EXE, {"--no-such-flag"});
  CHECK(flag.code == 2);
}
