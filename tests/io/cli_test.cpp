// The CLI edge: rotor numbers (1-based outside, 0-based inside) and exit-code mapping.
#include <catch2/catch.hpp>
#include <algorithm>
#include <stdexcept>

#include "ftmr/io/cli.hpp"
#include "ftmr/io/output.hpp"
#include "fuzz_inputs.hpp"

using namespace ftmr::io;

TEST_CASE("rotors_from_cli converts 1-based lists", "[io][cli]") {
  CHECK(rotors_from_cli("2,5", 6, "--failed") == std::vector<int>{1, 4});
  CHECK(rotors_from_cli("5,2", 6, "--failed") == std::vector<int>{1, 4});
  CHECK(rotor_from_cli(4, 4, "--failed-rotor") == 3);
  CHECK(rotor_to_cli(3) == 4);
  for (const char* bad : {"0", "7", "a", "2,2", "", "1,,2", "-1", "99999999999", "1.5", " 1"}) {
    INFO(bad);
    CHECK_THROWS_AS(rotors_from_cli(bad, 6, "--failed"), BadInput);
  }
  CHECK_THROWS_WITH(rotors_from_cli("7", 6, "--failed"), Catch::Contains("--failed") && Catch::Contains("1..6"));
}

TEST_CASE("run_cli maps exceptions to exit codes 2 and 1", "[io][cli]") {
  CHECK(run_cli("t", [] { return 0; }) == kExitOk);
  CHECK(run_cli("t", []() -> int { throw BadInput("--x: bad"); }) == kExitBadInput);
  CHECK(run_cli("t", []() -> int { throw std::invalid_argument("airframe.toml:3: mass: must be > 0"); }) == kExitBadInput);
  CHECK(run_cli("t", []() -> int { throw IoError("out.json: write failed"); }) == kExitRuntimeError);
  CHECK(run_cli("t", []() -> int { throw std::runtime_error("solver"); }) == kExitRuntimeError);
  CHECK(run_cli("t", []() -> int { throw std::bad_alloc(); }) == kExitRuntimeError);
}

TEST_CASE("parse_command_line: parse errors exit 2, --help exits 0", "[io][cli]") {
  {
    CLI::App app{"t"};
    int v = 0;
    app.add_option("--n", v);
    const char* argv[] = {"t", "--n", "notanumber"};
    CHECK(parse_command_line(app, 3, const_cast<char**>(argv), "t") == kExitBadInput);
  }
  {
    CLI::App app{"t"};
    const char* argv[] = {"t", "--help"};
    CHECK(parse_command_line(app, 2, const_cast<char**>(argv), "t") == kExitOk);
  }
  {
    CLI::App app{"t"};
    int v = 0;
    app.add_option("--n", v);
    const char* argv[] = {"t", "--n", "3"};
    CHECK_FALSE(parse_command_line(app, 3, const_cast<char**>(argv), "t").has_value());
    CHECK(v == 3);
  }
}

TEST_CASE("fuzz corpus and regressions: rotor lists give sorted indices or BadInput", "[io][cli][fuzz]") {
  const auto inputs = ftmr::test::fuzz_inputs({"corpus/rotor_list", "regressions/rotor_list"});
  for (const ftmr::test::FuzzInput& in : inputs) {
    INFO(in.path);
    try {
      const auto v = rotors_from_cli(in.text, 6, "--failed");
      CHECK(std::is_sorted(v.begin(), v.end()));
    } catch (const BadInput&) {
    }
  }
  CHECK(inputs.size() >= 3);
}

TEST_CASE("number_from_text: a whole finite number or nothing", "[io][cli]") {
  // Expected values: the decimal texts themselves (hand).
  CHECK(ftmr::io::number_from_text("40") == 40.0);
  CHECK(ftmr::io::number_from_text("-1.5e-3") == -1.5e-3);
  CHECK(ftmr::io::number_from_text("0") == 0.0);
  for (const char* bad : {"", "forty", "40deg", "40 ", " 4 0", "inf", "nan", "1e999", "--1"}) {
    INFO("'" << bad << "'");
    CHECK_FALSE(ftmr::io::number_from_text(bad).has_value());
  }
}
