#pragma once
// The offline study of a quadrotor that has lost one rotor (Nam et al., Remarks 4 and 5): the
// library call behind `optimise-phiPE`.
//   1. the fault model of the airframe with `failed_rotor` lost (planner/quad_fault_model.hpp);
//   2. phi_PE maximising the saturation margin min_i min(F_i, F_max - F_i) [N] over the exact
//      allowable range (optimise_phi_pe; Ipopt and/or NLopt, cross-checked);
//   3. the PE at a user-given phi_PE for comparison;
//   4. ASMP horizons [s] from phi0 at rest (r(t0) = 0, Assumption 1) to both: certified by
//      eq. (29) and the first horizon whose inverse dynamics stay in [0, F_max];
//   5. the PSMP amplitude at both (psmp_amplitude: corrected bound (35), margin, (F.7)).
// Angles in radians, rotors 0-based.
#include <optional>
#include <string>

#include "ftmr/core/airframe.hpp"
#include "ftmr/optim/phi_pe_optimiser.hpp"
#include "ftmr/optim/psmp_amplitude.hpp"
#include "ftmr/optim/vehicle_defaults.hpp"
#include "ftmr/planner/asmp.hpp"
#include "ftmr/planner/periodic_equilibrium.hpp"
#include "ftmr/planner/quad_fault_model.hpp"

namespace ftmr {

struct FailedQuadStudyOptions {
  int failed_rotor = 3;              ///< 0-based (3 = the paper's R4 in quadrotor_paper)
  double phi0 = 0.3490658503988659;  ///< [rad] roll at the failure (ASMP start, at rest); |phi0| < pi/2
  double phi_pe_user = 0.6981317007977318;  ///< [rad] phi_PE to compare with (default 40 deg, the paper's)
  /// true: compare at the optimum itself (phi_pe_user is not used): a vehicle-derived default.
  bool phi_pe_user_optimal = false;
  PhiPeOptimiserOptions optimiser;
  PsmpAmplitudeOptions psmp;         ///< margin [N], distance [m], travel time [s]
  /// If set, psmp.margin is replaced by margin->newtons(F_max of this vehicle) (e.g. 10 % of F_max).
  std::optional<ThrustMargin> margin;
  bool IsValid(std::string* why) const;
};

enum class FailedQuadStudyStatus {
  kOk,
  kNoFaultModel,        ///< quad_fault_model refused the airframe (model_status says why)
  kCannotHover,         ///< no PE exists (optimiser infeasible)
  kPhiPeOutsideRange,   ///< phi_pe_user outside the exact allowable range
};
const char* to_string(FailedQuadStudyStatus s);

struct [[nodiscard]] FailedQuadStudyReport {
  FailedQuadStudyStatus status = FailedQuadStudyStatus::kNoFaultModel;
  std::string message;
  QuadFaultModelStatus model_status = QuadFaultModelStatus::kOk;
  QuadFaultModel model;
  PhiPeOptimum optimum;
  PeriodicEquilibrium pe_user;
  AsmpHorizon horizon_certified_opt, horizon_certified_user;
  AsmpHorizon horizon_inverse_dynamics_opt, horizon_inverse_dynamics_user;
  PsmpAmplitudeReport psmp_opt, psmp_user;
  double agreement_tolerance = 0;  ///< rad, the optimiser option the solvers were checked against
  double phi_pe_user = 0;          ///< rad, the phi_PE compared with (the optimum if phi_pe_user_optimal)
  double margin_N = 0;             ///< N, the PSMP margin used
  explicit operator bool() const { return status == FailedQuadStudyStatus::kOk; }
};

/// Throws std::invalid_argument if the options are invalid (naming the field); outcomes about
/// the vehicle are statuses. `progress` (optional) receives one line per phase.
FailedQuadStudyReport study_failed_quadrotor(const Airframe& airframe, const FailedQuadStudyOptions& options,
                                             void (*progress)(const char*) = nullptr);

}  // namespace ftmr
