#pragma once
// The paper's quadrotor (data/airframes/quadrotor_paper.toml, Nam et al. Table 1) and its fault
// model with rotor R4 lost (0-based index 3), for the tests that fly or plan on it. Header-only;
// needs FTMR_DATA_DIR (every ftmr_add_test target has it) and Catch2 (REQUIRE).
#include <catch2/catch.hpp>
#include <string>

#include "ftmr/core/airframe_io.hpp"
#include "ftmr/planner/quad_fault_model.hpp"

namespace ftmr::test {

inline const Airframe& paper_airframe() {
  static const Airframe a = load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/quadrotor_paper.toml");
  return a;
}

inline QuadFaultModel paper_model() {
  const QuadFaultModelResult r = quad_fault_model(paper_airframe(), 3);
  REQUIRE(r);
  return r.model;
}

}  // namespace ftmr::test
