#pragma once
// Resolution of the vehicle-dependent planner values of a scenario (spec.vehicle, scenario/spec.hpp)
// for the airframe it flies, and the honest-progress estimate of a waypoint scenario
// (docs/vehicle-defaults.md):
//   phi_PE   given | paper (40 deg) | derived = the optimum of Remark 4 for this airframe and rotor;
//   T^A      given (spec.planner.asmp_horizon) | derived = minimal certified (eq. (29)) at every plan;
//   a        given cap | paper (amplitude_fraction x bound (35)) | derived = also <= the largest
//            amplitude keeping spec.vehicle.margin along the PSMP (optim/vehicle_defaults.hpp);
//   BSC      command filter: given | derived = kBscFilterSpinRatio x |psi_dot_PE| (scenario/spec.hpp);
//   progress (waypoint) the first-order (F.7) travel time of the route with the planner's leg rules,
//            compared with the run's duration before anything is flown.
// run_scenario (scenario/scenario.hpp) calls resolve_vehicle_values first and keeps the report.
#include <optional>
#include <string>
#include <vector>

#include "ftmr/core/airframe.hpp"
#include "ftmr/optim/vehicle_defaults.hpp"
#include "ftmr/scenario/envelope.hpp"
#include "ftmr/scenario/spec.hpp"

namespace ftmr {

/// Expected progress of a waypoint scenario (first order: (F.7) mean speeds; the closed loop is
/// usually slower, docs/papers.md Q11).
struct ProgressEstimate {
  double route_length_m = 0;       ///< start -> waypoints
  double first_leg_amplitude = 0;  ///< rad, the planner's first PSMP amplitude (design_psmp)
  double mean_speed_m_s = 0;       ///< (F.7) at that amplitude (before the final-leg slow-down)
  double start_delay_s = 0;        ///< ASMP horizon + hold time + one PE period (yaw alignment, worst case)
  std::optional<double> expected_arrival_s;  ///< start_delay + route time; unset if the speed is 0
  double duration_s = 0;           ///< the run's duration
  bool expected_to_arrive = false; ///< expected_arrival_s <= duration_s
  std::string note;                ///< one sentence: what is expected, and why not if not
};

struct [[nodiscard]] VehicleValuesReport {
  bool study_ran = false;          ///< `defaults` computed (phi_pe / amplitude derived, or for comparison)
  VehicleDefaults defaults;        ///< optim/vehicle_defaults.hpp at the chosen phi_PE
  ValueSource phi_pe_source = ValueSource::kGiven;
  double phi_pe = 0;               ///< rad, flown
  std::string phi_pe_reason;
  bool horizon_certified = false;  ///< minimal certified at every plan (else fixed)
  std::optional<double> horizon_s; ///< s, fixed, or the certified horizon from the start state
  std::string horizon_reason;
  ValueSource amplitude_source = ValueSource::kGiven;
  std::optional<double> amplitude_cap;  ///< rad, PlannerOptions::max_amplitude (unset = none)
  double margin_N = 0;             ///< N, the margin of a derived amplitude
  std::string margin_text;         ///< "10 % of F_max"
  std::string amplitude_reason;
  ValueSource bsc_filter_source = ValueSource::kGiven;
  double bsc_filter_rad_s = 0;     ///< rad/s, BSC command-filter bandwidth flown
  std::string bsc_filter_reason;
  ValueSource allocation_source = ValueSource::kGiven;
  ThrustAllocation allocation = ThrustAllocation::kUnclipped;  ///< flown
  std::string allocation_reason;
  ValueSource gains_source = ValueSource::kGiven;  ///< the preset flown is spec.gains
  std::string gains_reason;
  std::optional<ProgressEstimate> progress;  ///< waypoint kinds
  /// Human-readable lines (phi_PE, horizon, amplitude, progress), for stderr.
  std::vector<std::string> lines;
};

/// Sets spec.planner.phi_pe, .asmp_horizon and .max_amplitude from spec.vehicle for `airframe`
/// (kind I-2: the horizon only; its phi_PE candidates are its own) and estimates the progress of a
/// waypoint route (spec.planner.waypoints as they will be flown). Throws std::invalid_argument when
/// a derived value cannot be computed (the airframe cannot hold a PE, naming it).
VehicleValuesReport resolve_vehicle_values(ScenarioSpec& spec, const Airframe& airframe);

/// verify-envelope's choice for each vehicle-dependent value of a sweep.
struct EnvelopeValueChoices {
  ValueSource phi_pe = ValueSource::kDerived;
  ValueSource allocation = ValueSource::kDerived;
  ValueSource gains = ValueSource::kDerived;
  ValueSource bsc_filter = ValueSource::kDerived;
};

/// The recovery envelope's counterpart of resolve_vehicle_values, same rules
/// (docs/vehicle-defaults.md), recorded in o.sources:
///   phi_pe      derived = {the Remark 4 optimum for this airframe and o.failed_rotor} | paper = {40 deg};
///   allocation  derived = limit-aware | paper = unclipped;
///   gains       derived = GainPreset::kCode (tanh SMC) | paper = kPaper;
///   bsc_filter  derived = kBscFilterSpinRatio x the fastest candidate's |psi_dot_PE| | paper = 100 rad/s.
/// kGiven keeps the field as set. (The ASMP horizon is always the minimal certified one.) Throws
/// std::invalid_argument naming the airframe when a derived phi_PE cannot be computed.
void resolve_envelope_values(EnvelopeOptions& o, const Airframe& airframe, const EnvelopeValueChoices& c);

}  // namespace ftmr
