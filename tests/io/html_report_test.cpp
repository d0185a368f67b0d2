// The HTML report renderer (io/html_report.hpp) on hand-written inputs: headline figures come
// from the JSON, hostile text cannot close the embedded-data blocks or inject markup, envelope
// shares are counted as derived by hand, bad JSON names its file, missing inputs are listed.
// The real-browser check of a report built from real CLI output is tests/apps/html_report_test.cpp.
#include <catch2/catch.hpp>

#include <string>

#include "ftmr/io/errors.hpp"
#include "ftmr/io/html_report.hpp"

using namespace ftmr::io;

namespace {

size_t count(const std::string& hay, const std::string& needle) {
  size_t n = 0;
  for (size_t p = hay.find(needle); p != std::string::npos; p = hay.find(needle, p + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("html report: headline figures are the JSON's and hostile names stay text", "[io][html]") {
  HtmlReportInputs in;
  // A vehicle name that tries to end the data block and run a script, and to break the table.
  // JSON allows a raw "</script>" inside a string (nlohmann writes "/" unescaped).
  in.airframes = ReportFile{"out/report.json", R"({"airframes":[{"name":"</script><script>alert(1)</script><b>&amp;\"'","num_rotors":4,"nominal_hover":{"status":"attainable"},
      "single_failures":[{"failed_rotor":1,"verdict":"spinning","spinning_hover_margin_N":2.2309},
                         {"failed_rotor":2,"verdict":"none"}]}]})"};
  in.phi_pe = ReportFile{"out/phipe.json", R"({"airframe":{"name":"quad"},"failed_rotor":4,"phi_pe_opt_deg":56.7213,
      "saturation_margin_N":2.23092,"phi_pe_range_deg":[0,64.46],"solvers_agree":true})"};
  const std::string html = render_html_report(in);

  // Figures: %.4g of the JSON values (56.7213 -> 56.72, 2.2309 -> 2.231).
  CHECK(html.find("id=\"phi-pe-opt\">56.72<") != std::string::npos);
  CHECK(html.find("2.231") != std::string::npos);
  CHECK(html.find("1 of 2") != std::string::npos);  // one of two single failures survived (spinning)
  // The only <script> elements are the two data blocks and the checker: the hostile name neither
  // closed a block nor opened a script, and appears escaped in the table.
  CHECK(count(html, "<script") == 3);
  CHECK(count(html, "</script>") == 3);
  CHECK(html.find("alert(1)</script>") == std::string::npos);
  CHECK(html.find("&lt;/script&gt;&lt;script&gt;alert(1)") != std::string::npos);
  CHECK(html.find("<b>&amp;") == std::string::npos);
  // Inputs not given are listed, not invented.
  CHECK(html.find("Tilt-angle design (tilt.json, design-tilt-angle --json): not in this folder") != std::string::npos);
  CHECK(html.find("Recovery envelopes (envelope*.json, verify-envelope --json): not in this folder") != std::string::npos);
  CHECK(html.find("http") == html.find("http://www.w3.org"));  // no network reference (only SVG's namespace, if any)
}

TEST_CASE("html report: the survival headline counts survived, boundary and fragile apart and states the rule",
          "[io][html]") {
  // Hand-written report.json in ftmr-report's form (docs/verdict-robustness.md §7): of four single
  // failures one survived, one is boundary (and fragile), one fragile, one lost -> "1 survived,
  // 1 boundary, 1 fragile of 4"; the rule names 1 % of the largest rotor thrust, 5 mm and 1 deg.
  HtmlReportInputs in;
  in.airframes = ReportFile{"out/report.json", R"({"airframes":[{"name":"hexa","num_rotors":6,"nominal_hover":{"status":"attainable"},
      "single_failure_survival":{"survived":1,"boundary":1,"fragile":1,"lost":1,"of":4,"threshold_N":0.0667,
        "threshold_fraction_of_max_rotor_thrust":0.01,"position_error_m":0.005,"axis_error_rad":0.017453292519943295},
      "single_failures":[
        {"failed_rotor":1,"verdict":"still","still_hover_margin_N":3.24,"survival":"survived",
         "robustness":{"analysed":true,"fragile":false,"worst_case_margin_N":3.1}},
        {"failed_rotor":2,"verdict":"still","still_hover_margin_N":0,"spinning_hover_margin_N":2.668,"survival":"boundary",
         "robustness":{"analysed":true,"fragile":true,"worst_case_margin_N":-0.05}},
        {"failed_rotor":3,"verdict":"controllable","still_hover_margin_N":0.5,"survival":"fragile",
         "robustness":{"analysed":true,"fragile":true,"worst_case_margin_N":-0.2}},
        {"failed_rotor":4,"verdict":"none","survival":"lost"}]}]})"};
  const std::string html = render_html_report(in);
  CHECK(html.find("1 survived, 1 boundary, 1 fragile of 4") != std::string::npos);
  CHECK(html.find("threshold 0.0667 N") != std::string::npos);
  CHECK(html.find("margin above 1 % of the vehicle's largest rotor thrust limit") != std::string::npos);
  CHECK(html.find("&plusmn;5 mm per coordinate") != std::string::npos);
  CHECK(html.find("&plusmn;1&deg;") != std::string::npos);
  // Per rotor: the boundary case is also flagged fragile; the worst case is shown.
  // The spinning fallback of a boundary still hover is shown beside it (2.668 -> %.4g "2.668").
  CHECK(html.find("R2: still 0 <b>boundary</b> <b>fragile</b> (spinning 2.668) (worst case &ge; -0.05)") !=
        std::string::npos);
  CHECK(html.find("R3: controllable 0.5 <b>fragile</b>") != std::string::npos);
}

TEST_CASE("html report: envelope shares counted per controller", "[io][html]") {
  // Hand count, PD: cells (certified, recovered) = (1,1), (0,1), (0,0), (1,0): 2 recovered, 1 of
  // them certified -> the certificate covers 50.0 % of the simulated-safe envelope; one cell is
  // certified but not recovered. SMC: (1,1), (1,1): 100.0 %, none.
  HtmlReportInputs in;
  in.envelopes.push_back(ReportFile{"out/envelope.json", R"({"cells":[
    {"phi0_deg":-10,"theta0_deg":0,"controller":"PD","certified":true,"simulated_recovered":true},
    {"phi0_deg":10,"theta0_deg":0,"controller":"PD","certified":false,"simulated_recovered":true},
    {"phi0_deg":-10,"theta0_deg":10,"controller":"PD","certified":false,"simulated_recovered":false},
    {"phi0_deg":10,"theta0_deg":10,"controller":"PD","certified":true,"simulated_recovered":false},
    {"phi0_deg":0,"theta0_deg":0,"controller":"SMC","certified":true,"simulated_recovered":true},
    {"phi0_deg":5,"theta0_deg":0,"controller":"SMC","certified":true,"simulated_recovered":true}]})"});
  const std::string html = render_html_report(in);
  CHECK(html.find("<b>PD</b>: 4 cells, 2 recovered in simulation, 2 certified; the certificate covers <b>50.0 %</b>"
                  " of the simulated-safe envelope; certified but not recovered: <b>1</b>") != std::string::npos);
  CHECK(html.find("<b>SMC</b>: 2 cells, 2 recovered in simulation, 2 certified; the certificate covers <b>100.0 %</b>"
                  " of the simulated-safe envelope; certified but not recovered: <b>0</b>") != std::string::npos);
  CHECK(count(html, "data:image/svg+xml;base64,") == 2);  // one heat map per controller
  CHECK(html.find("Set-up:") == std::string::npos);  // no settings in this file: no set-up line
}

TEST_CASE("html report: the envelope's set-up is stated from its settings", "[io][html]") {
  // The values as verify-envelope writes them (settings.*, io/envelope_io.cpp), printed as given.
  HtmlReportInputs in;
  in.envelopes.push_back(ReportFile{"out/envelope.json", R"({"cells":[
    {"phi0_deg":0,"theta0_deg":0,"controller":"PD","certified":true,"simulated_recovered":true}],
    "settings":{"phi_pe_deg":[56.724717704],"thrust_allocation":"limit_aware","gains":"code",
                "bsc_filter_rad_s":110.97,"vehicle_values":{"phi_pe_source":"derived"}}})"});
  const std::string html = render_html_report(in);
  CHECK(html.find("Set-up: &#966;<sub>PE</sub> 56.72&deg; (derived), allocation limit_aware, SMC gains code, "
                  "BSC filter 111.0 rad/s.") != std::string::npos);
}

TEST_CASE("html report: a JSON file that does not parse is bad input naming the file", "[io][html]") {
  HtmlReportInputs in;
  in.tilt = ReportFile{"results/tilt.json", "{\"theta_design_deg\": 87.7"};
  try {
    (void)render_html_report(in);
    FAIL("expected BadInput");
  } catch (const BadInput& e) {
    CHECK_THAT(e.what(), Catch::StartsWith("results/tilt.json: not a JSON document"));
  }
  CHECK_THROWS_AS(read_results_folder("/no/such/folder"), BadInput);
}

TEST_CASE("html report: margin vs yaw damping drawn per case, with the zero line and the least damping", "[io][html]") {
  // A hand-written hover.json with one swept case (two points, one below 0) and one without a
  // sweep. Plot geometry (yaw_damping_svg): plot box x in [55, 330], y in [10, 155]; margins span
  // [y0, y1] = [-1, 2] (0 included), so the zero line is at y = 10 + 145 * (2 - 0) / 3 = 106.7;
  // k_r spans the points with a margin, [0, 0.01], so the least damping 0.005 is at
  // x = 55 + 275 * 0.5 = 192.5.
  HtmlReportInputs in;
  in.hover = ReportFile{"out/hover.json", R"({"airframe":{"name":"quad"},"cases":[
    {"failed":[1],"verdict":"none","verdict_reason":"r","spinning_hover":{"decided_by":"rate_cap",
      "min_yaw_damping_N_m_s":0.005,
      "yaw_damping_sweep":[{"yaw_damping_N_m_s":0,"margin_N":-1},{"yaw_damping_N_m_s":0.01,"margin_N":2},
                           {"yaw_damping_N_m_s":0.02,"margin_N":null}]}},
    {"failed":[2],"verdict":"spinning","verdict_reason":"r","spinning_hover":{"decided_by":"vehicle",
      "min_yaw_damping_N_m_s":null,"yaw_damping_sweep":null}}]})"};
  const std::string html = render_html_report(in);
  CHECK(count(html, "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"yaw-damping\"") == 1);  // case 1 only
  CHECK(html.find("x1=\"55.0\" y1=\"106.7\" x2=\"330.0\" y2=\"106.7\" stroke=\"#b2182b\"") != std::string::npos);
  CHECK(html.find("x1=\"192.5\" y1=\"10.0\" x2=\"192.5\"") != std::string::npos);
  // Points: (0, -1) -> (55.0, 155.0); (0.01, 2) -> (330.0, 10.0); the null margin is left out.
  CHECK(html.find("points=\"55.0,155.0 330.0,10.0 \"") != std::string::npos);
  CHECK(html.find("least k_r with a spinning hover 0.005 N m s/rad") != std::string::npos);
  // What decides each spinning margin is a column of the table.
  CHECK(html.find("<td>rate_cap</td>") != std::string::npos);
  CHECK(html.find("<td>vehicle</td>") != std::string::npos);
}
