// Tests of sim/recorder.hpp: capacity, CSV header and round trip, error reporting.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "alloc_counter.hpp"
#include "ftmr/sim/recorder.hpp"
#include "ftmr/sim/simulator.hpp"
#include "sim_test_airframes.hpp"

using namespace ftmr;

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

}  // namespace

TEST_CASE("Recorder: CSV header names and units", "[sim][recorder]") {
  const auto h = split(Recorder::csv_header(4));
  REQUIRE(h.size() == 1 + 12 + 4 + 4 + 1);
  CHECK(h.front() == "t_s");
  CHECK(h[1 + kZ] == "z_m");
  CHECK(h[1 + kVx] == "vx_mps");
  CHECK(h[1 + kPhi] == "phi_rad");
  CHECK(h[1 + kR] == "r_radps");
  CHECK(h[13] == "cmd_0");
  CHECK(h[17] == "applied_0");
  CHECK(h.back() == "excess");
  // With a command unit (recorder.hpp): every command column carries it, the state columns do not.
  const auto hn = split(Recorder::csv_header(4, "N"));
  REQUIRE(hn.size() == h.size());
  for (std::size_t k = 0; k < 13; ++k) CHECK(hn[k] == h[k]);
  CHECK(hn[13] == "cmd_0_N");
  CHECK(hn[16] == "cmd_3_N");
  CHECK(hn[17] == "applied_0_N");
  CHECK(hn[20] == "applied_3_N");
  CHECK(hn.back() == "excess_N");
}

TEST_CASE("Recorder: records without allocating within capacity, CSV round trip", "[sim][recorder]") {
  const Airframe a = test::paper_quadrotor();
  Simulator sim(a);
  State x0 = State::Zero();
  x0(kZ) = 3;
  sim.reset(x0);
  sim.inject_failure(rotor_bit(3), 0.05);
  const int n_steps = 100;
  Recorder rec(4, n_steps, "N");  // commands are thrusts in N (factory: thrust_coefficient 1)
  RotorVec u(4);
  u << 4.0, 2.0, 4.0, 13.0;  // rotor 3 over F-bar = m g before the failure -> excess > 0
  const long allocs = test::allocation_count();
  for (int k = 0; k < n_steps; ++k) {
    REQUIRE(sim.step(u));
    rec.record(sim);
  }
  CHECK(test::allocation_count() == allocs);
  REQUIRE(rec.size() == static_cast<std::size_t>(n_steps));
  // Steps 0..49 start before t_fail = 0.05 s: rotor 3 healthy and saturated (13 > m g = 12.576).
  CHECK(rec.samples()[49].excess == Approx(13.0 - a.weight()).epsilon(1e-12));
  CHECK(rec.samples()[50].excess == 0.0);
  CHECK(rec.saturation_time(1e-3) == Approx(50e-3).epsilon(1e-12));
  CHECK(rec.saturation_time(1e-3) == Approx(sim.saturation_time()).epsilon(1e-12));
  CHECK(rec.max_excess() == Approx(sim.max_excess()).epsilon(1e-15));

  const auto dir = std::filesystem::temp_directory_path() / ("ftmr_sim_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "run.csv").string();
  rec.write_csv(path);
  CHECK_FALSE(std::filesystem::exists(path + ".tmp"));
  std::ifstream in(path);
  std::string line;
  REQUIRE(std::getline(in, line));
  CHECK(line == Recorder::csv_header(4, "N"));
  CHECK(line.find(",cmd_0_N,") != std::string::npos);
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    const auto cells = split(line);
    REQUIRE(cells.size() == 22u);
    const Sample& s = rec.samples()[rows];
    // 17 significant digits: exact round trip of every double.
    CHECK(std::stod(cells[0]) == s.t);
    for (int k = 0; k < 12; ++k) CHECK(std::stod(cells[1 + k]) == s.x(k));
    for (int i = 0; i < 4; ++i) CHECK(std::stod(cells[13 + i]) == s.commanded(i));
    for (int i = 0; i < 4; ++i) CHECK(std::stod(cells[17 + i]) == s.applied(i));
    CHECK(std::stod(cells[21]) == s.excess);
    ++rows;
  }
  CHECK(rows == rec.size());
  std::filesystem::remove_all(dir);
}

TEST_CASE("Recorder: errors", "[sim][recorder]") {
  CHECK_THROWS_AS(Recorder(0), std::invalid_argument);
  CHECK_THROWS_AS(Recorder(kMaxRotors + 1), std::invalid_argument);
  CHECK_THROWS_WITH(Recorder(4, 0, "N,m"), Catch::Contains("command_unit"));  // would split a CSV cell
  CHECK_THROWS_WITH(Recorder(4, 0, "N m"), Catch::Contains("command_unit"));
  CHECK(Recorder(4, 0, "%").command_unit() == "%");
  Recorder rec(4);
  CHECK_THROWS_AS(rec.record(0.0, State::Zero(), RotorVec::Zero(3), RotorVec::Zero(4), 0.0), std::invalid_argument);
  Simulator hexa(test::paper_hexacopter());
  CHECK_THROWS_AS(rec.record(hexa), std::invalid_argument);
  rec.record(0.0, State::Zero(), RotorVec::Zero(4), RotorVec::Zero(4), 0.0);
  const std::string bad = "/nonexistent_ftmr_dir/sub/run.csv";
  CHECK_THROWS_WITH(rec.write_csv(bad), Catch::Contains(bad));
  CHECK_THROWS_AS(rec.write_csv(bad), std::runtime_error);
}
