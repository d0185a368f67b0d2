#pragma once
// The planner values of ONE airframe with one rotor lost, computed from that vehicle alone (no
// Table 1 number): the defaults of simulate-scenario and optimise-phiPE when the user gives none
// (docs/vehicle-defaults.md).
//   phi_PE     the optimum of Remark 4 (optimise_phi_pe: max of the PE saturation margin), or a
//              given value;
//   T^A        the minimal certified ASMP horizon of eq. (29) from phi0 at rest (reported; the
//              planner searches it again at every re-plan);
//   a          the PSMP amplitude min(amplitude_fraction * bound (35), a_margin), a_margin = the
//              largest amplitude keeping `margin` newtons from both thrust limits along the whole
//              PSMP reference (psmp_amplitude), i.e. PlannerOptions::max_amplitude = a_margin;
//   margin     newtons, or a fraction of the rotor's thrust range F̄ (ThrustMargin, default 10 %).
#include <optional>
#include <string>

#include "ftmr/optim/phi_pe_optimiser.hpp"
#include "ftmr/optim/psmp_amplitude.hpp"
#include "ftmr/planner/asmp.hpp"
#include "ftmr/planner/periodic_equilibrium.hpp"
#include "ftmr/planner/quad_fault_model.hpp"

namespace ftmr {

/// The paper's phi_PE (Nam et al. Section 5, the authors' code: 40 deg), rad. Used only where a
/// user asks for "paper"; never as a default of a vehicle-derived value.
inline constexpr double kPaperPhiPe = 0.6981317007977318;

/// A saturation margin: newtons, or a fraction of the per-rotor thrust limit F̄.
struct ThrustMargin {
  enum class Unit { kNewton, kFractionOfFmax };
  Unit unit = Unit::kFractionOfFmax;
  double value = 0.10;  ///< N (kNewton) or fraction in [0, 1) (kFractionOfFmax); default 10 % of F̄
  /// The margin in newtons for a rotor limit f_max (N).
  double newtons(double f_max) const noexcept { return unit == Unit::kNewton ? value : value * f_max; }
  /// true if valid, else false and "<key>: expected ..., got ..." in *why.
  bool IsValid(std::string* why) const;
};

/// Parses "0.5", "0.5N", "0.5 N" (newtons, >= 0) or "10%" (percent of F̄, in [0, 100)). Throws
/// std::invalid_argument("expected newtons (0.5, 0.5N) or a percentage of F_max (10%), got '...'")
/// or naming the violated range.
ThrustMargin parse_thrust_margin(const std::string& text);
/// "10 % of F_max" / "0.5 N".
std::string to_string(const ThrustMargin& m);

struct VehicleDefaultsOptions {
  std::optional<double> phi_pe;  ///< rad, given phi_PE; unset = the optimum of Remark 4
  double phi0 = 0;               ///< rad, |phi0| < pi/2: roll at the failure (at rest) for T^A
  double r0 = 0;                 ///< rad/s, yaw rate at the failure for T^A
  ThrustMargin margin;           ///< kept along the PSMP
  double amplitude_fraction = 0.8;  ///< (0, 1], PlannerOptions::amplitude_fraction
  double distance = 10.0;        ///< m, > 0, for the reported travel time of psmp_amplitude
  PhiPeOptimiserOptions optimiser;
  PsmpAmplitudeOptions psmp;     ///< scan / tolerance / thrust options (margin, distance set from above)
  HorizonSearch horizon;
  bool IsValid(std::string* why) const;
};

enum class VehicleDefaultsStatus {
  kOk,
  kCannotHover,        ///< no allowable phi_PE (optimiser infeasible)
  kPhiPeOutsideRange,  ///< the given phi_PE is not an allowable PE
  kNoAmplitude,        ///< no PSMP amplitude keeps the margin (or (35) admits none): the PE itself only
};
const char* to_string(VehicleDefaultsStatus s) noexcept;

struct [[nodiscard]] VehicleDefaults {
  VehicleDefaultsStatus status = VehicleDefaultsStatus::kCannotHover;
  std::string message;
  PhiPeOptimum optimum;          ///< Remark 4 (always run: also the reference for a given phi_PE)
  double phi_pe = 0;             ///< rad, chosen
  bool phi_pe_optimal = false;   ///< chosen = optimum.phi_opt
  double pe_margin_N = 0;        ///< N, PE saturation margin at phi_pe
  AsmpHorizon horizon;           ///< certified minimal T^A from (phi0, at rest) to phi_pe
  double margin_N = 0;           ///< N, the margin in newtons
  PsmpAmplitudeReport psmp;      ///< at phi_pe with margin_N
  double amplitude_cap = 0;      ///< rad, a_margin (PlannerOptions::max_amplitude); 0 if none
  double amplitude = 0;          ///< rad, min(amplitude_fraction * a_bound, a_margin)
  double mean_speed = 0;         ///< m/s, (F.7) at `amplitude`
  explicit operator bool() const noexcept { return status == VehicleDefaultsStatus::kOk; }
};

/// Computes the values above for `q`. Throws std::invalid_argument for invalid options; outcomes
/// about the vehicle are statuses (the figures computed so far are kept).
VehicleDefaults vehicle_defaults(const QuadFaultModel& q, const VehicleDefaultsOptions& options = {});

}  // namespace ftmr
