// simulator_step_cost (include/ftmr/sim/step_cost.hpp): the contract of the measurement, not its
// value (a wall-clock figure): positive, finite, the requested loop sizes, bad arguments named.
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ftmr/core/airframe_io.hpp"
#include "ftmr/sim/step_cost.hpp"

using namespace ftmr;

TEST_CASE("simulator_step_cost: a positive per-step time of the requested loops, bad arguments named", "[sim]") {
  // data/airframes/quadrotor_paper.toml (Nam et al. Table 1), rotor R4 (index 3) failed.
  const Airframe a = load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/quadrotor_paper.toml");
  const SimulatorStepCost c = simulator_step_cost(a, 3, 0.01, 2000, 2);
  CHECK(c.steps == 2000);
  CHECK(c.repeats == 2);
  CHECK(std::isfinite(c.seconds_per_step));
  CHECK(c.seconds_per_step > 0);
  CHECK(c.seconds_per_step < 1e-2);  // 2000 RK4 steps of a 12-state model take far less than 20 s
  CHECK_THROWS_WITH(simulator_step_cost(a, 4, 0.01), Catch::Contains("failed_rotor"));
  CHECK_THROWS_WITH(simulator_step_cost(a, 3, 0.01, 0), Catch::Contains("steps and repeats"));
  CHECK_THROWS_AS(simulator_step_cost(a, 3, -1.0), std::invalid_argument);  // SimOptions dt
}
