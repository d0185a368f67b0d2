#pragma once
// Vehicles for the optim tests, loaded from the shipped presets (data/airframes).
#include <string>

#include "ftmr/core/airframe_io.hpp"
#include "ftmr/planner/quad_fault_model.hpp"

namespace ftmr::optim_test {

inline std::string preset_path(const std::string& name) {
  return std::string(FTMR_DATA_DIR) + "/airframes/" + name + ".toml";
}

/// Nam et al. Table 1 preset with rotor `failed` (0-based; 3 = the paper's R4) lost.
inline QuadFaultModel table1(int failed = 3) {
  const QuadFaultModelResult r = quad_fault_model(load_airframe(preset_path("quadrotor_paper")), failed);
  if (!r) throw std::runtime_error("table1 preset: " + r.message);
  return r.model;
}

/// Table 1 in X layout (quadrotor_paper_x preset: arms rotated 45 deg), rotor `failed` lost.
inline QuadFaultModel table1_x(int failed = 3) {
  const QuadFaultModelResult r = quad_fault_model(load_airframe(preset_path("quadrotor_paper_x")), failed);
  if (!r) throw std::runtime_error("table1_x preset: " + r.message);
  return r.model;
}

/// Crazyflie 2.x preset (X layout). The preset has no yaw drag (drag_yaw = 0: no PE exists);
/// k_r = 2e-4 N m s/rad is ASSUMED here so that the PE exists (r_PE(0) = b m g / k_r
/// = 0.0251 * 0.027 * 9.8 / 2e-4 = 33 rad/s, a plausible spin rate for a 27 g vehicle).
inline QuadFaultModel crazyflie(int failed = 3) {
  Airframe a = load_airframe(preset_path("crazyflie2x"));
  a.body.drag_yaw = 2e-4;
  const QuadFaultModelResult r = quad_fault_model(a, failed);
  if (!r) throw std::runtime_error("crazyflie preset: " + r.message);
  return r.model;
}

}  // namespace ftmr::optim_test
