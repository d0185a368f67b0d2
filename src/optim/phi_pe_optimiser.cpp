// Optimal phi_PE (Remark 4): epigraph max-min of the PE saturation margin.
#include "ftmr/optim/phi_pe_optimiser.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include "ftmr/core/constants.hpp"
#include "ftmr/core/format.hpp"
#include "ftmr/core/validation.hpp"

namespace ftmr {
namespace {


std::string num(double v) { return format_number(v); }

MaxMin1dProblem margin_problem(const QuadFaultModel& q, const PeRange& range) {
  MaxMin1dProblem p;
  p.lower = range.phi_min;
  p.upper = range.phi_max;
  // g = (F1, F2, F3, Fmax - F1, Fmax - F2, Fmax - F3): M(phi) = min_j g_j(phi).
  p.num_functions = 6;
  p.functions = [q](double phi, double* g, double* dg, double* d2g) {
    const PeThrustJet j = pe_thrust_jet(q, phi);
    for (int i = 0; i < 3; ++i) {
      g[i] = j.F[i];
      g[i + 3] = q.Fmax - j.F[i];
      if (dg) {
        dg[i] = j.dF[i];
        dg[i + 3] = -j.dF[i];
      }
      if (d2g) {
        d2g[i] = j.d2F[i];
        d2g[i + 3] = -j.d2F[i];
      }
    }
  };
  return p;
}

PhiPeSolverRun to_run(const MaxMin1dResult& r) {
  PhiPeSolverRun run;
  run.solver = r.solver;
  run.status = r.status;
  run.message = r.message;
  run.phi = r.x;
  run.margin = r.value;
  run.iterations = r.iterations;
  run.time_ms = r.time_ms;
  return run;
}

}  // namespace

PeThrustJet pe_thrust_jet(const QuadFaultModel& q, double phi) {
  PeThrustJet j;
  const PeriodicEquilibrium pe = periodic_equilibrium(q, phi);
  j.F = pe.F;
  j.r = pe.r;
  const double c = std::cos(phi), t = std::tan(phi), sec = 1.0 / c;
  const double dI = q.Iz - q.Iy;
  const double A = 2.0 * dI * t / q.l;
  const double A1 = 2.0 * dI * sec * sec / q.l;
  const double A2 = 4.0 * dI * sec * sec * t / q.l;
  const double B = q.kr / q.b;
  const double C1 = q.m * q.g * sec * t;
  const double C2 = q.m * q.g * (sec * t * t + sec * sec * sec);
  const double r = j.r;
  const double den = 2.0 * A * r + B;  // = sgn(b) sqrt(B^2 + 4 A C) != 0 at a real root
  const double r1 = (C1 - A1 * r * r) / den;
  const double r2 = (C2 - A2 * r * r - 4.0 * A1 * r * r1 - 2.0 * A * r1 * r1) / den;
  j.dr = r1;
  j.d2r = r2;
  const double F2_1 = 0.5 * (A1 * r * r + 2.0 * A * r * r1);
  const double F2_2 = 0.5 * (A2 * r * r + 4.0 * A1 * r * r1 + 2.0 * A * r1 * r1 + 2.0 * A * r * r2);
  j.dF = {0.5 * (C1 - F2_1), F2_1, 0.5 * (C1 - F2_1)};
  j.d2F = {0.5 * (C2 - F2_2), F2_2, 0.5 * (C2 - F2_2)};
  return j;
}

const char* to_string(PhiPeSolvers s) {
  switch (s) {
    case PhiPeSolvers::kIpopt: return "ipopt";
    case PhiPeSolvers::kNlopt: return "nlopt";
    case PhiPeSolvers::kBoth: return "both";
  }
  return "both";
}

PhiPeSolvers parse_phi_pe_solvers(const std::string& name) {
  if (name == "ipopt") return PhiPeSolvers::kIpopt;
  if (name == "nlopt") return PhiPeSolvers::kNlopt;
  if (name == "both") return PhiPeSolvers::kBoth;
  throw std::invalid_argument("solver: expected one of nlopt, ipopt, both; got \"" + name + "\"");
}

const char* to_string(PhiPeStatus s) {
  switch (s) {
    case PhiPeStatus::kOk: return "ok";
    case PhiPeStatus::kSolversDisagree: return "solvers_disagree";
    case PhiPeStatus::kSolverFailed: return "solver_failed";
    case PhiPeStatus::kInfeasible: return "infeasible";
  }
  return "infeasible";
}

bool PhiPeOptimiserOptions::IsValid(std::string* why) const {
  std::string w;
  if (!solver.IsValid(&w)) {
    if (why) *why = "solver." + w;
    return false;
  }
  if (!(agreement_tolerance > 0 && agreement_tolerance <= 0.1)) {
    if (why) *why = "agreement_tolerance: expected in (0, 0.1] rad, got " + num(agreement_tolerance);
    return false;
  }
  return true;
}

PhiPeOptimum optimise_phi_pe(const QuadFaultModel& q, const PhiPeOptimiserOptions& options) {
  ValidateOrThrow(options, "PhiPeOptimiserOptions");
  PhiPeOptimum out;
  out.range = pe_phi_range(q);
  if (!out.range) {
    out.status = PhiPeStatus::kInfeasible;
    out.message = std::string("no allowable phi_PE range: ") + out.range.message;
    return out;
  }
  if (!(out.range.phi_max > out.range.phi_min)) {
    // Degenerate range: the only allowable phi is phi_min.
    out.phi_opt = out.range.phi_min;
    out.pe = periodic_equilibrium(q, out.phi_opt);
    out.margin = out.pe.margin;
    out.status = PhiPeStatus::kOk;
    out.message = "allowable range is the single point phi_min; no optimisation needed";
    return out;
  }
  const MaxMin1dProblem problem = margin_problem(q, out.range);

  const bool use_ipopt = options.solvers != PhiPeSolvers::kNlopt;
  const bool use_nlopt = options.solvers != PhiPeSolvers::kIpopt;
  if (use_ipopt) out.runs.push_back(to_run(maximise_min_ipopt(problem, options.solver)));
  if (use_nlopt) out.runs.push_back(to_run(maximise_min_nlopt(problem, options.solver)));

  const PhiPeSolverRun* best = nullptr;
  bool all_converged = true;
  for (const PhiPeSolverRun& r : out.runs) {
    if (r.status != SolveStatus::kConverged) {
      all_converged = false;
      continue;
    }
    if (!best || r.margin > best->margin) best = &r;
  }
  if (out.runs.size() == 2) out.disagreement = std::abs(out.runs[0].phi - out.runs[1].phi);
  if (!best) {
    out.status = PhiPeStatus::kSolverFailed;
    out.message = "no solver converged:";
    for (const auto& r : out.runs) out.message += " " + r.solver + ": " + r.message + ";";
    // Report the best last iterate for diagnostics only.
    best = &out.runs.front();
    for (const auto& r : out.runs)
      if (r.margin > best->margin) best = &r;
  } else if (!all_converged) {
    out.status = PhiPeStatus::kSolverFailed;
    out.message = "one solver did not converge:";
    for (const auto& r : out.runs)
      if (r.status != SolveStatus::kConverged) out.message += " " + r.solver + ": " + r.message;
  } else if (out.runs.size() == 2 && out.disagreement > options.agreement_tolerance) {
    out.status = PhiPeStatus::kSolversDisagree;
    out.message = "solvers disagree: |phi_ipopt - phi_nlopt| = " + num(out.disagreement) +
                  " rad > agreement_tolerance " + num(options.agreement_tolerance) +
                  " rad; reporting the run with the larger margin (" + best->solver + ")";
  } else {
    out.status = PhiPeStatus::kOk;
    out.message = out.runs.size() == 2
                      ? "ipopt and nlopt agree to " + num(out.disagreement) + " rad"
                      : "single solver " + best->solver;
  }
  out.phi_opt = std::clamp(best->phi, out.range.phi_min, std::min(out.range.phi_max, kHalfPi));
  out.pe = periodic_equilibrium(q, out.phi_opt);
  out.margin = out.pe.margin;
  return out;
}

std::vector<PeSweepPoint> pe_sweep(const QuadFaultModel& q, double phi_lo, double phi_hi, int n) {
  if (!(std::isfinite(phi_lo) && std::abs(phi_lo) < kHalfPi))
    throw std::invalid_argument("phi_lo: expected finite |phi| < pi/2, got " + num(phi_lo));
  if (!(std::isfinite(phi_hi) && std::abs(phi_hi) < kHalfPi && phi_hi > phi_lo))
    throw std::invalid_argument("phi_hi: expected phi_lo < phi_hi < pi/2, got " + num(phi_hi));
  if (n < 2) throw std::invalid_argument("n: expected >= 2, got " + std::to_string(n));
  std::vector<PeSweepPoint> rows;
  rows.reserve(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double phi = phi_lo + (phi_hi - phi_lo) * k / (n - 1);
    const PeriodicEquilibrium pe = periodic_equilibrium(q, phi);
    PeSweepPoint p;
    p.phi = phi;
    p.feasible = static_cast<bool>(pe);
    p.F = pe.F;
    p.margin = std::min({pe.F[0], pe.F[1], pe.F[2], q.Fmax - pe.F[0], q.Fmax - pe.F[1],
                         q.Fmax - pe.F[2]});
    p.radius = pe.radius;
    p.radius_drag = pe.radius_drag;
    p.psi_dot = pe.psi_dot;
    rows.push_back(p);
  }
  return rows;
}

}  // namespace ftmr
