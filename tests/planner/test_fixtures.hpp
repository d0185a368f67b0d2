#pragma once
// Airframes built in code for the planner tests (the TOML loader is written concurrently).
#include "ftmr/core/airframe.hpp"
#include "ftmr/planner/quad_fault_model.hpp"

namespace ftmr::test {

/// Nam et al. Table 1, "+" layout R1 (+l,0) R2 (0,+l) R3 (-l,0) R4 (0,-l); R1, R3 CW.
/// Commands = thrust in N, F_max = m g (docs/authors-code.md A2: F̄ = m g exactly).
Airframe paper_quadrotor(double g = 9.81);

/// Same body, X layout: rotors at 45, 135, 225, 315 deg (arm l), spins CW, CCW, CW, CCW.
Airframe x_quadrotor(double g = 9.81);

/// The paper's model written out by hand from Table 1 (R4 lost, no frame change).
QuadFaultModel table1_model(double g = 9.81);

}  // namespace ftmr::test
