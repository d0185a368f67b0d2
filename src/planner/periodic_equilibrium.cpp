#include "ftmr/planner/periodic_equilibrium.hpp"

#include <algorithm>
#include <cmath>
#include "ftmr/core/constants.hpp"
#include "ftmr/core/numerics.hpp"

namespace ftmr {
namespace {


bool model_ok(const QuadFaultModel& q) noexcept {
  auto pos = [](double v) { return std::isfinite(v) && v > 0; };
  return pos(q.m) && pos(q.g) && pos(q.l) && pos(q.Ix) && pos(q.Iy) && pos(q.Iz) &&
         std::isfinite(q.kt) && q.kt >= 0 && std::isfinite(q.kr) && std::isfinite(q.b) &&
         std::isfinite(q.Fmax);
}

/// Reason no PE can exist at any phi_PE, or nullptr. The rotor limits are NOT checked here: at
/// phi_PE > 0 the opposite rotor R2 carries part of the weight (F2 = u_p / l > 0) and the
/// neighbours need less than m g / 2 each, so 2 F_max < m g does not rule a PE out; the limits
/// are decided per phi_PE by pe_min_constraint (pe_phi_range).
const char* hover_problem(const QuadFaultModel& q) noexcept {
  if (!(q.kr > 0)) return "no periodic equilibrium: yaw drag k_r must be > 0";
  if (q.b == 0) return "no periodic equilibrium: torque/thrust ratio b must be nonzero";
  return nullptr;
}

/// Rotor thrusts (F1, F2) at the PE (F3 = F1), eq. (5) with u_q = 0.
void pe_thrusts(const QuadFaultModel& q, double phi, double* F1, double* F2) noexcept {
  const double r = pe_yaw_rate(q, phi);
  const double uf = q.m * q.g / std::cos(phi);
  const double up = (q.Iz - q.Iy) * r * r * std::tan(phi);
  *F2 = up / q.l;
  *F1 = 0.5 * (uf - *F2);
}

/// Discriminant k^2 + 4 a c of (B.4) (see pe_yaw_rate): < 0 means no PE yaw rate exists at phi.
/// It can be negative only if I_z < I_y (a < 0 for phi > 0).
double pe_discriminant(const QuadFaultModel& q, double phi) noexcept {
  const double a = 2.0 * (q.Iz - q.Iy) * std::tan(phi) / q.l;
  const double k = q.kr / std::abs(q.b);
  const double c = q.m * q.g / std::cos(phi);
  return k * k + 4.0 * a * c;
}

/// Constraint values g_k >= 0 <=> feasible. Index: 0: F1 >= 0, 1: F2 >= 0, 2: F1 <= F_max,
/// 3: F2 <= F_max, 4: (B.4) has a real root (value -F_max when it has none: no PE at all, so
/// the thrusts are undefined). Returns the minimum and its index.
double pe_min_constraint(const QuadFaultModel& q, double phi, int* which) noexcept {
  if (!(pe_discriminant(q, phi) >= 0)) {
    if (which) *which = 4;
    return -q.Fmax;
  }
  double F1 = 0, F2 = 0;
  pe_thrusts(q, phi, &F1, &F2);
  const double g[4] = {F1, F2, q.Fmax - F1, q.Fmax - F2};
  int k = 0;
  for (int i = 1; i < 4; ++i)
    if (g[i] < g[k]) k = i;
  if (which) *which = k;
  return g[k];
}

// Boundary tolerance: phi_PE = 0 has F2 = 0 exactly; accept round-off below 1e-12 F_max.
double feas_tol(const QuadFaultModel& q) noexcept { return 1e-12 * std::max(q.Fmax, q.m * q.g); }

}  // namespace

const char* to_string(PlanStatus s) noexcept {
  switch (s) {
    case PlanStatus::kOk: return "ok";
    case PlanStatus::kInfeasible: return "infeasible";
    case PlanStatus::kInvalidInput: return "invalid_input";
  }
  return "unknown";
}

double pe_yaw_rate(const QuadFaultModel& q, double phi) noexcept {
  return pe_yaw_rate_tc(q, std::tan(phi), std::cos(phi));
}

double pe_yaw_rate_tc(const QuadFaultModel& q, double tan_phi, double cos_phi) noexcept {
  const double babs = std::abs(q.b);
  if (!(babs > 0) || !(q.kr > 0)) return 0.0;
  const double a = 2.0 * (q.Iz - q.Iy) * tan_phi / q.l;  // (B.4) r^2 coefficient
  const double k = q.kr / babs;                          // (B.4) r coefficient
  const double c = q.m * q.g / cos_phi;                  // (B.4) constant (negated)
  const double disc = k * k + 4.0 * a * c;
  if (!(disc >= 0)) return 0.0;
  // a r^2 + k r - c = 0; root continuous with c/k at a = 0: r = 2c / (k + sqrt(k^2 + 4ac)).
  const double r = 2.0 * c / (k + std::sqrt(disc));
  return q.b > 0 ? r : -r;
}

PeriodicEquilibrium periodic_equilibrium(const QuadFaultModel& q, double phi) noexcept {
  PeriodicEquilibrium pe;
  if (!model_ok(q)) {
    pe.status = PlanStatus::kInvalidInput;
    pe.message = "QuadFaultModel: expected finite m, g, l, I > 0, k_t >= 0";
    return pe;
  }
  if (!std::isfinite(phi) || !(std::abs(phi) < 0.5 * kPi)) {
    pe.status = PlanStatus::kInvalidInput;
    pe.message = "phi_PE: expected finite |phi_PE| < pi/2";
    return pe;
  }
  pe.phi = phi;
  if (const char* why = hover_problem(q)) {
    pe.status = PlanStatus::kInfeasible;
    pe.message = why;
    return pe;
  }
  const double c = std::cos(phi), t = std::tan(phi);
  const double r = pe_yaw_rate(q, phi);
  pe.r = r;
  pe.q = r * t;
  pe.p = 0;
  pe.psi_dot = r * (t * std::sin(phi) + c);  // eq. (20)
  pe.u_f = q.m * q.g / c;
  pe.u_p = (q.Iz - q.Iy) * r * r * t;
  pe.u_q = 0;
  pe.u_r = q.b * (pe.u_f - 2.0 * pe.u_p / q.l);  // eq. (6)
  pe.F[1] = pe.u_p / q.l;                        // eq. (5): u_p = l F2
  pe.F[0] = 0.5 * (pe.u_f - pe.F[1]);            // u_q = l (F3 - F1) = 0, u_f = F1 + F2 + F3
  pe.F[2] = pe.F[0];
  pe.margin = std::min({pe.F[0], pe.F[1], q.Fmax - pe.F[0], q.Fmax - pe.F[1]});
  const double w = std::abs(pe.psi_dot);
  if (!(w > 0)) {
    pe.status = PlanStatus::kInfeasible;
    pe.message = "no periodic equilibrium: (B.4) has no real root at this phi_PE";
    return pe;
  }
  pe.period = 2.0 * kPi / w;
  pe.radius = q.g * t / (pe.psi_dot * pe.psi_dot);  // eq. (19)
  // Drag-corrected orbit: complex horizontal position z = x + i y, force -i m g tan(phi) e^{i psi},
  // psi = psi_dot t; steady state z_dot = V e^{i psi}, V = -i m g tan(phi) / (k_t + i m psi_dot).
  pe.radius_drag = q.m * q.g * t / (w * std::hypot(q.kt, q.m * pe.psi_dot));
  pe.speed = w * pe.radius_drag;
  if (pe.margin < -feas_tol(q)) {
    pe.status = PlanStatus::kInfeasible;
    pe.message = "phi_PE outside the allowable range: a rotor thrust leaves [0, F_max] at the PE";
    return pe;
  }
  pe.status = PlanStatus::kOk;
  pe.message = "";
  return pe;
}

PeRange pe_phi_range(const QuadFaultModel& q) noexcept {
  PeRange out;
  if (!model_ok(q)) {
    out.status = PlanStatus::kInvalidInput;
    out.message = "QuadFaultModel: expected finite m, g, l, I > 0, k_t >= 0";
    return out;
  }
  out.phi_min_paper = 0;
  const double ratio = q.m * q.g / (2.0 * q.Fmax);
  out.phi_max_paper = (ratio <= 1 && ratio >= 0) ? std::acos(ratio) : 0.0;
  if (const char* why = hover_problem(q)) {
    out.status = PlanStatus::kInfeasible;
    out.message = why;
    return out;
  }
  const double tol = feas_tol(q);
  auto margin = [&](double phi) { return pe_min_constraint(q, phi, nullptr); };
  auto feasible = [&](double phi) { return margin(phi) >= -tol; };
  static constexpr int kCode[5] = {1, 2, 11, 12, 20};
  auto code_at = [&](double phi) {
    int which = 0;
    pe_min_constraint(q, phi, &which);
    return kCode[which];
  };
  // Domain phi_PE in [0, pi/2) (the paper's (E.1)). Scan a 4000-point grid for the first
  // feasible phi; the largest margin on the grid is kept for the diagnosis.
  constexpr int kGrid = 4000;
  const double top = 0.5 * kPi - 1e-6;
  auto grid = [&](int k) { return top * k / kGrid; };
  int first_ok = -1, best_k = 0;
  double best = -1e300;
  for (int k = 0; k <= kGrid; ++k) {
    const double v = margin(grid(k));
    if (v > best) {
      best = v;
      best_k = k;
    }
    if (v >= -tol) {
      first_ok = k;
      break;
    }
  }
  double inside = 0;  // a feasible phi of the first feasible interval
  if (first_ok >= 0) {
    inside = grid(first_ok);
  } else {
    // No grid point is feasible: the feasible set, if any, is narrower than the grid step.
    // Maximise the margin by golden-section search on the two cells around the best grid point.
    const double a = grid(std::max(best_k - 1, 0)), b = grid(std::min(best_k + 1, kGrid));
    const double phi = numerics::golden_section_max(margin, a, b, 1e-15).x;
    out.best_phi = phi;
    out.best_margin = margin(phi);
    out.best_limiting_constraint = code_at(phi);
    if (!(out.best_margin >= -tol)) {
      out.status = PlanStatus::kInfeasible;
      out.message =
          "no periodic equilibrium: at every phi_PE in [0, pi/2) some rotor thrust leaves [0, F_max] "
          "(best_margin < 0 at best_phi; best_limiting_constraint says which)";
      return out;
    }
    inside = phi;
  }
  // Lower end: 0 if phi = 0 is feasible (F2 = 0 there, code 2), else bisection between the last
  // infeasible and the first feasible point (phi_lo > 0 when 2 F_max < m g: the neighbours'
  // thrust (m g / cos(phi) - F2) / 2 first drops to F_max as R2 takes over part of the weight).
  if (feasible(0.0)) {
    out.phi_min = 0;
    out.limiting_constraint_min = 2;
  } else {
    // The grid point below `inside` is infeasible (it precedes the first feasible one).
    const double lo = first_ok > 0 ? grid(first_ok - 1) : grid(static_cast<int>(std::floor(inside / top * kGrid))),
           hi = inside;
    const numerics::Bracket br = numerics::bisect(feasible, lo, hi, false, 1e-14);
    out.phi_min = br.flip;
    out.limiting_constraint_min = code_at(br.keep);
  }
  // Upper end: first infeasible grid point after `inside`, then bisection.
  const int k_in = static_cast<int>(std::floor(inside / top * kGrid));
  int first_bad = -1;
  for (int k = k_in + 1; k <= kGrid; ++k)
    if (!feasible(grid(k))) {
      first_bad = k;
      break;
    }
  if (first_bad < 0) {
    out.phi_max = top;
    out.limiting_constraint = 0;
  } else {
    const double lo = std::max(inside, grid(first_bad - 1)), hi = grid(first_bad);
    const numerics::Bracket br = numerics::bisect(feasible, lo, hi, true, 1e-14);
    out.phi_max = br.keep;
    out.limiting_constraint = code_at(br.flip);
    out.connected = true;
    for (int k = first_bad + 1; k <= kGrid; ++k)
      if (feasible(grid(k))) {
        out.connected = false;
        break;
      }
  }
  out.status = PlanStatus::kOk;
  return out;
}

}  // namespace ftmr
