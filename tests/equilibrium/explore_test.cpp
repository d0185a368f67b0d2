#include <catch2/catch.hpp>
#include <chrono>
#include <iostream>
#include "ftmr/core/airframe_io.hpp"
#include "ftmr/equilibrium/hover_after_failure.hpp"
using namespace ftmr;
using namespace ftmr::equilibrium;
TEST_CASE("explore", "[.explore]") {
  for (const char* name : {"quadrotor_paper", "hexacopter_paper", "rotors_firefly", "px4_iris", "crazyflie2x", "mrs_f450", "rotors_hummingbird", "quadrotor_paper_x"}) {
    const Airframe a = load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/" + name + ".toml");
    const int K = a.num_rotors() == 6 ? 2 : 1;
    for (const auto& set : failure_sets(a.num_rotors(), K)) {
      const auto t0 = std::chrono::steady_clock::now();
      const FailureCase c = classify_failure(a, set);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      std::cout << name << " failed";
      for (int j : c.failed) std::cout << " " << j + 1;
      std::cout << ": " << to_string(c.verdict) << " (" << ms << " ms)\n  kernel " << c.controllable.fault_tolerant
                << " t*=" << (c.controllable.kernel_margin ? *c.controllable.kernel_margin : -1)
                << "\n  still exists " << c.still.exists << " margin " << (c.still.margin ? *c.still.margin : -99)
                << " tilt " << (c.still.tilt ? *c.still.tilt * 57.3 : -1) << " maxF0 " << c.still.max_zero_torque_force
                << " ipopt " << (c.still.ipopt.margin ? *c.still.ipopt.margin : -99) << " nlopt " << (c.still.nlopt.margin ? *c.still.nlopt.margin : -99)
                << " | " << c.still.reason
                << "\n  spin exists " << c.spinning.exists << " margin " << (c.spinning.margin ? *c.spinning.margin : -99)
                << " Omega " << c.spinning.yaw_rate << " tilt " << c.spinning.tilt * 57.3 << " R " << c.spinning.orbit_radius
                << " ipopt " << (c.spinning.ipopt.margin ? *c.spinning.ipopt.margin : -99) << " (" << c.spinning.ipopt.converged << "/" << c.spinning.ipopt.starts << ", " << c.spinning.ipopt.time_ms << " ms, " << c.spinning.ipopt.iterations << " it, " << c.spinning.ipopt.message << ")"
                << " nlopt " << (c.spinning.nlopt.margin ? *c.spinning.nlopt.margin : -99) << " (" << c.spinning.nlopt.converged << "/" << c.spinning.nlopt.starts << ", " << c.spinning.nlopt.time_ms << " ms, " << c.spinning.nlopt.iterations << " ev, " << c.spinning.nlopt.message << ")"
                << " ccw " << (c.spinning.margin_ccw ? *c.spinning.margin_ccw : -99) << " cw " << (c.spinning.margin_cw ? *c.spinning.margin_cw : -99)
                << " theta0 " << (c.spinning.theta_pe_zero.margin ? *c.spinning.theta_pe_zero.margin : -99)
                << " | " << c.spinning.reason << "\n  thrusts " << c.spinning.thrusts.transpose() << "\n";
    }
  }
}
TEST_CASE("explore1", "[.explore1]") {
  const char* name = std::getenv("AF");
  const Airframe a = load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/" + name + ".toml");
  std::vector<int> set{std::atoi(std::getenv("FAILED"))};
  HoverAfterFailureOptions o;
  o.starts = std::getenv("STARTS") ? std::atoi(std::getenv("STARTS")) : 4;
  const FailureCase c = classify_failure(a, set, o);
  std::cout << "spin margin " << (c.spinning.margin ? *c.spinning.margin : -99) << " ipopt " << (c.spinning.ipopt.margin ? *c.spinning.ipopt.margin : -99) << " " << c.spinning.ipopt.iterations << " it " << c.spinning.ipopt.time_ms << " ms; nlopt " << (c.spinning.nlopt.margin ? *c.spinning.nlopt.margin : -99) << " " << c.spinning.nlopt.iterations << "\n";
}
