#pragma once
// Optimal periodic-equilibrium roll angle phi_PE (Nam et al., Remark 4).
//
// At the PE with theta_PE = 0 the rotor thrusts F_1..F_3 are functions of phi alone
// (planner/periodic_equilibrium.hpp). The saturation margin is
//
//   M(phi) = min_{i=1..3} min( F_i(phi), F_max - F_i(phi) )      [N]
//
// and the optimal roll angle is
//
//   phi* = argmax M(phi)   subject to  phi_min <= phi <= phi_max,
//
// [phi_min, phi_max] the exact allowable range (pe_phi_range, docs/papers.md Q2). M is a
// max-min, non-smooth where two thrusts cross, so it is solved in epigraph form
// (optim/maxmin_1d.hpp): maximise s s.t. s <= F_i, s <= F_max - F_i, by Ipopt (exact first and
// second derivatives, pe_thrust_jet) and/or NLopt, which must agree to agreement_tolerance.
//
// Derivatives (hand derivation, checked against finite differences in tests/optim):
// with A = 2 (I_z - I_y) tan(phi) / l, B = k_r / b (b signed), C = m g / cos(phi), the PE yaw
// rate solves (B.4)  A r^2 + B r - C = 0.  Implicit differentiation gives
//   r'  = (C' - A' r^2) / (2 A r + B),
//   r'' = (C'' - A'' r^2 - 4 A' r r' - 2 A r'^2) / (2 A r + B),
// A' = 2 (I_z - I_y) sec^2 / l, A'' = 4 (I_z - I_y) sec^2 tan / l, C' = m g sec tan,
// C'' = m g (sec tan^2 + sec^3). Then F_2 = u_p / l = A r^2 / 2 and F_1 = F_3 = (C - F_2) / 2:
//   F_2'  = (A' r^2 + 2 A r r') / 2,  F_2'' = (A'' r^2 + 4 A' r r' + 2 A r'^2 + 2 A r r'') / 2,
//   F_1'  = (C' - F_2') / 2,          F_1'' = (C'' - F_2'') / 2.
#include <array>
#include <string>
#include <vector>

#include "ftmr/optim/maxmin_1d.hpp"
#include "ftmr/planner/periodic_equilibrium.hpp"
#include "ftmr/planner/quad_fault_model.hpp"

namespace ftmr {

/// PE rotor thrusts and their first two derivatives with respect to phi_PE.
struct PeThrustJet {
  std::array<double, 3> F{{0, 0, 0}};    ///< N, F_1..F_3 (from periodic_equilibrium())
  std::array<double, 3> dF{{0, 0, 0}};   ///< N/rad
  std::array<double, 3> d2F{{0, 0, 0}};  ///< N/rad^2
  double r = 0, dr = 0, d2r = 0;         ///< rad/s and its derivatives per rad, per rad^2
};

/// Analytic jet at phi (rad, |phi| < pi/2); F and r come from the planner's PE.
PeThrustJet pe_thrust_jet(const QuadFaultModel& q, double phi);

enum class PhiPeSolvers { kIpopt, kNlopt, kBoth };

/// "ipopt", "nlopt", "both" <-> PhiPeSolvers; parse throws std::invalid_argument otherwise.
const char* to_string(PhiPeSolvers s);
PhiPeSolvers parse_phi_pe_solvers(const std::string& name);

struct PhiPeOptimiserOptions {
  PhiPeSolvers solvers = PhiPeSolvers::kBoth;  ///< which back-ends run
  /// Back-end settings (tolerance 1e-10, 500 iterations, NLopt SLSQP, Ipopt exact Hessian).
  MaxMin1dOptions solver;
  /// rad; with kBoth, |phi_ipopt - phi_nlopt| above this is reported as kSolversDisagree.
  /// Must be in (0, 0.1].
  double agreement_tolerance = 1e-4;

  /// True if valid; otherwise false and "<key>: expected ..., got ..." in *why (may be null).
  bool IsValid(std::string* why) const;
};

enum class PhiPeStatus {
  kOk,               ///< every requested solver converged (and, with kBoth, they agree)
  kSolversDisagree,  ///< both converged but differ by more than agreement_tolerance
  kSolverFailed,     ///< a requested solver did not converge (see runs)
  kInfeasible,       ///< no allowable phi_PE range (vehicle cannot hover on three rotors)
};
const char* to_string(PhiPeStatus s);

struct PhiPeSolverRun {
  std::string solver;  ///< "ipopt", "nlopt-slsqp", "nlopt-cobyla"
  SolveStatus status = SolveStatus::kFailed;
  std::string message;
  double phi = 0;      ///< rad
  double margin = 0;   ///< N, M(phi) re-evaluated
  int iterations = 0;  ///< Ipopt iterations; NLopt objective evaluations
  double time_ms = 0;
};

struct [[nodiscard]] PhiPeOptimum {
  PhiPeStatus status = PhiPeStatus::kInfeasible;
  std::string message;
  PeRange range;                    ///< exact and paper ranges (planner)
  double phi_opt = 0;               ///< rad: the converged run with the larger margin
  double margin = 0;                ///< N, M(phi_opt)
  PeriodicEquilibrium pe;           ///< PE at phi_opt
  std::vector<PhiPeSolverRun> runs; ///< one per requested solver, Ipopt first
  double disagreement = 0;          ///< rad, |phi_ipopt - phi_nlopt| (0 unless both ran)
  explicit operator bool() const { return status == PhiPeStatus::kOk; }
};

/// Solves Remark 4's problem. Throws std::invalid_argument for invalid options.
PhiPeOptimum optimise_phi_pe(const QuadFaultModel& q, const PhiPeOptimiserOptions& options = {});

/// One row of the Fig. 5 sweep (PE figures against phi_PE).
struct PeSweepPoint {
  double phi = 0;                       ///< rad
  bool feasible = false;                ///< periodic_equilibrium() status == kOk
  std::array<double, 3> F{{0, 0, 0}};   ///< N
  double margin = 0;                    ///< N, M(phi) (negative outside the range)
  double radius = 0, radius_drag = 0;   ///< m, eq. (19) and drag-corrected
  double psi_dot = 0;                   ///< rad/s
};

/// PE at n >= 2 equally spaced phi in [phi_lo, phi_hi] (|phi| < pi/2). Throws
/// std::invalid_argument on bad arguments.
std::vector<PeSweepPoint> pe_sweep(const QuadFaultModel& q, double phi_lo, double phi_hi, int n);

}  // namespace ftmr
