// Numerical safety: over seeded random physical parameters and states, the PE
// solver, the ASMP/PSMP design, the planner and the NDI controllers never hand back NaN/Inf as
// a result. Either the status is ok and every figure is finite (and inside its own stated
// bounds), or the status says why (with a non-empty message). The parameter ranges span
// multirotors from ~20 g to ~20 kg; the ratios (inertia ~ m l^2, F_max ~ m g, b, drag) vary
// independently, so many draws have no PE at all: those must be reported, not computed.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "ftmr/control/ndi_ftc.hpp"
#include "ftmr/planner/asmp.hpp"
#include "ftmr/planner/periodic_equilibrium.hpp"
#include "ftmr/planner/planner.hpp"
#include "ftmr/planner/psmp.hpp"

using namespace ftmr;

namespace {

using Rng = std::mt19937_64;

double uniform(Rng& g, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(g); }
double log_uniform(Rng& g, double lo, double hi) { return std::exp(uniform(g, std::log(lo), std::log(hi))); }

/// A random symmetric quadrotor with rotor R4 lost (paper frame, no yaw offset).
QuadFaultModel random_model(Rng& g) {
  QuadFaultModel q;
  q.m = log_uniform(g, 0.02, 20.0);
  q.g = 9.81;
  q.l = log_uniform(g, 0.04, 1.0);
  const double ml2 = q.m * q.l * q.l;
  q.Ix = ml2 * log_uniform(g, 0.2, 2.0);
  q.Iy = q.Ix * log_uniform(g, 0.8, 1.25);
  q.Iz = (q.Ix + q.Iy) * uniform(g, 0.5, 1.0);  // rigid body: I_z <= I_x + I_y
  const double b = log_uniform(g, 0.002, 0.05);
  q.b = uniform(g, 0, 1) < 0.5 ? b : -b;
  q.kt = q.m * log_uniform(g, 1e-3, 1.0);
  q.kr = q.Iz * log_uniform(g, 1e-3, 10.0);
  q.Fmax = q.m * q.g * log_uniform(g, 0.3, 3.0);
  return q;
}

bool is_finite(double v) { return std::isfinite(v); }

std::string describe(const QuadFaultModel& q) {
  return "m=" + std::to_string(q.m) + " l=" + std::to_string(q.l) + " Ix=" + std::to_string(q.Ix) +
         " Iy=" + std::to_string(q.Iy) + " Iz=" + std::to_string(q.Iz) + " b=" + std::to_string(q.b) +
         " kt=" + std::to_string(q.kt) + " kr=" + std::to_string(q.kr) + " Fmax=" + std::to_string(q.Fmax);
}

bool finite_pe(const PeriodicEquilibrium& pe) {
  return is_finite(pe.phi) && is_finite(pe.q) && is_finite(pe.r) && is_finite(pe.psi_dot) && is_finite(pe.radius) &&
         is_finite(pe.radius_drag) && is_finite(pe.speed) && is_finite(pe.period) && is_finite(pe.u_f) && is_finite(pe.u_p) &&
         is_finite(pe.u_r) && is_finite(pe.F[0]) && is_finite(pe.F[1]) && is_finite(pe.F[2]) && is_finite(pe.margin);
}

bool finite_ref(const AttitudeReference& r) {
  return is_finite(r.phi) && is_finite(r.phi_dot) && is_finite(r.phi_ddot) && is_finite(r.theta) && is_finite(r.theta_dot) &&
         is_finite(r.theta_ddot) && is_finite(r.z) && is_finite(r.z_dot) && is_finite(r.z_ddot);
}

bool finite_feasibility(const AsmpFeasibility& f) {
  return is_finite(f.phi_max) && is_finite(f.phi_min) && is_finite(f.u_r_max) && is_finite(f.u_r_min) && is_finite(f.u_p_max) &&
         is_finite(f.r_max) && is_finite(f.r_low_tc2) && is_finite(f.line1) && is_finite(f.line2) && is_finite(f.line3) &&
         is_finite(f.line3_neg) && is_finite(f.tc.tc1) && is_finite(f.tc.tc2) && is_finite(f.tc.tc3);
}

bool has_message(const char* m) { return m != nullptr && m[0] != '\0'; }

State random_state(Rng& g, double phi_scale) {
  State x = State::Zero();
  x(kX) = uniform(g, -20, 20);
  x(kY) = uniform(g, -20, 20);
  x(kZ) = uniform(g, 0.5, 10);
  x(kVx) = uniform(g, -5, 5);
  x(kVy) = uniform(g, -5, 5);
  x(kVz) = uniform(g, -2, 2);
  x(kPhi) = uniform(g, -phi_scale, phi_scale);
  x(kTheta) = uniform(g, -phi_scale, phi_scale);
  x(kPsi) = uniform(g, -M_PI, M_PI);
  x(kP) = uniform(g, -5, 5);
  x(kQ) = uniform(g, -5, 5);
  x(kR) = uniform(g, -30, 30);
  return x;
}

}  // namespace

TEST_CASE("PE, PE range, ASMP horizon and PSMP: ok means finite, otherwise a status (seeded random vehicles)",
          "[planner][numerical_safety]") {
  Rng g(20261216);
  int models = 0, with_range = 0, pe_ok = 0, horizon_ok = 0, horizon_refused = 0, psmp_ok = 0, psmp_refused = 0;
  for (int k = 0; k < 300; ++k) {
    const QuadFaultModel q = random_model(g);
    ++models;
    INFO("draw " << k << ": " << describe(q));
    const PeRange range = pe_phi_range(q);
    if (!range) {
      REQUIRE(has_message(range.message));
      // The diagnosis of an infeasible range is a number too (docs: best phi and its margin).
      REQUIRE(is_finite(range.best_phi));
      REQUIRE(is_finite(range.best_margin));
      continue;
    }
    ++with_range;
    REQUIRE(is_finite(range.phi_min));
    REQUIRE(is_finite(range.phi_max));
    REQUIRE(range.phi_min >= 0);
    REQUIRE(range.phi_min <= range.phi_max);
    REQUIRE(range.phi_max < M_PI / 2);

    // Every phi_PE of the reported range has a PE (the range's own definition). This caught
    // pe_phi_range counting a phi without a real root of (B.4) as feasible (I_z < I_y, tiny k_r).
    for (int j = 0; j <= 20; ++j) {
      const double phi = range.phi_min + (range.phi_max - range.phi_min) * j / 20.0;
      INFO("phi " << phi << " in [" << range.phi_min << ", " << range.phi_max << "]");
      REQUIRE(periodic_equilibrium(q, phi).status == PlanStatus::kOk);
    }
    // Arbitrary roll angles, inside and outside the range and the domain.
    for (double phi : {uniform(g, -1.5, 1.5), uniform(g, range.phi_min, range.phi_max), 1.5707, -0.3, 2.0,
                       std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
      const PeriodicEquilibrium pe = periodic_equilibrium(q, phi);
      if (pe) {
        ++pe_ok;
        REQUIRE(finite_pe(pe));
        // Source: the definition of the margin (Remark 4), 0 <= F_i <= F_max at an ok PE.
        REQUIRE(pe.margin >= -1e-9 * q.Fmax);
      } else {
        REQUIRE(has_message(pe.message));
        if (!std::isfinite(phi)) REQUIRE(pe.status == PlanStatus::kInvalidInput);
      }
    }

    const double phi_pe = uniform(g, range.phi_min, range.phi_max);
    const PeriodicEquilibrium pe = periodic_equilibrium(q, phi_pe);
    REQUIRE(pe);  // inside the exact range by construction
    for (int s = 0; s < 4; ++s) {
      const RollInitial init{uniform(g, -1.2, 1.2), uniform(g, -3, 3), uniform(g, -10, 10)};
      const double r0 = pe.r * uniform(g, -2, 2);
      const HorizonSearch search;
      const AsmpHorizon h = minimal_certified_horizon(q, 0.0, init, phi_pe, r0, search);
      if (h) {
        ++horizon_ok;
        REQUIRE(is_finite(h.T));
        REQUIRE(h.T >= search.T_min - search.tol);
        REQUIRE(h.T <= search.T_max + search.tol);
        REQUIRE(h.feasibility.status == PlanStatus::kOk);
        REQUIRE(finite_feasibility(h.feasibility));
        // Independent re-check: the returned horizon is certified by a fresh evaluation of (29).
        const AsmpFeasibility again = asmp_feasibility(q, make_asmp(0.0, h.T, init, phi_pe), r0);
        REQUIRE(again.status == PlanStatus::kOk);
      } else {
        ++horizon_refused;
        REQUIRE(has_message(h.message));
      }
      // Any fixed horizon: the certificate's margin is a number whatever the verdict.
      const double T = log_uniform(g, 0.05, 30);
      const AsmpFeasibility f = asmp_feasibility(q, make_asmp(0.0, T, init, phi_pe), r0);
      REQUIRE(is_finite(asmp_margin(q, f)));
      if (f) REQUIRE(finite_feasibility(f));
      else REQUIRE(has_message(f.message));
    }

    for (int s = 0; s < 3; ++s) {
      const double duration = uniform(g, 0, 1) < 0.3 ? 0.0 : log_uniform(g, 0.5, 500);
      const PsmpPlan p = design_psmp(q, pe, 0.0, uniform(g, -50, 50), uniform(g, -50, 50), uniform(g, -M_PI, M_PI),
                                     uniform(g, -50, 50), uniform(g, -50, 50), uniform(g, 0, 5), duration,
                                     uniform(g, 0.05, 1.0));
      if (p) {
        ++psmp_ok;
        for (double v : {p.a, p.omega, p.t_p, p.heading, p.phi_psmp, p.r_psmp, p.psi_dot_psmp, p.a_max, p.mean_speed,
                         p.distance})
          REQUIRE(is_finite(v));
        // Source: design_psmp's contract, a <= fraction * bound (35) <= bound (35).
        REQUIRE(p.a <= p.a_max * (1 + 1e-12));
        REQUIRE(p.a >= 0);
        for (double t : {0.0, p.t_p, p.t_p + 0.37, p.t_p + 100.0}) REQUIRE(finite_ref(p.reference(t, 1.0)));
      } else {
        ++psmp_refused;
        REQUIRE(has_message(p.message));
      }
    }
  }
  // The draws must exercise both outcomes of every computation, or the test proves little.
  CHECK(with_range > 30);
  CHECK(with_range < models);
  CHECK(pe_ok > 0);
  CHECK(horizon_ok > 0);
  CHECK(horizon_refused > 0);
  CHECK(psmp_ok > 0);
  WARN("numerical safety: " << models << " vehicles, " << with_range << " with a PE range, " << horizon_ok
                            << " certified horizons, " << horizon_refused << " refused, " << psmp_ok << " PSMP legs, "
                            << psmp_refused << " refused");
}

TEST_CASE("Planner and NDI FTC outputs stay finite on random vehicles and arbitrary measured states (seeded)",
          "[planner][control][numerical_safety]") {
  Rng g(42);
  int planners = 0, ndi_singular_or_invalid = 0, ndi_ok = 0;
  for (int k = 0; k < 60; ++k) {
    const QuadFaultModel q = random_model(g);
    const PeRange range = pe_phi_range(q);
    if (!range) continue;
    INFO("draw " << k << ": " << describe(q));
    PlannerOptions o;
    o.phi_pe = range.phi_min + (range.phi_max - range.phi_min) * uniform(g, 0.05, 0.95);
    if (k % 2 == 0) o.asmp_horizon = std::nullopt;  // the certified-horizon search at every re-plan
    o.num_waypoints = 2;
    o.waypoints[0] = {uniform(g, -30, 30), uniform(g, -30, 30)};
    o.waypoints[1] = {uniform(g, -30, 30), uniform(g, -30, 30)};
    Planner planner(q, o);
    ++planners;
    auto law = [](VirtualControl v) {
      NdiFtcOptions c;
      c.law = v;
      return c;
    };
    NdiFtc pd(q, law(VirtualControl::kPD)), smc(q, law(VirtualControl::kSMC)), bsc(q, law(VirtualControl::kBSC));
    // Measured states are arbitrary (not a simulated trajectory): wild attitudes and rates,
    // including phi = pi/2 (cos(phi) = 6e-17 in double: J h nearly singular).
    for (int s = 0; s < 200; ++s) {
      State x = random_state(g, s % 10 == 0 ? 1.6 : 0.8);
      if (s % 37 == 0) x(kPhi) = M_PI / 2;
      const double t = 0.01 * s;
      const PlannerOutput out = planner.step(t, x);
      REQUIRE(finite_ref(out.ref));
      if (out.status != PlanStatus::kOk) REQUIRE(has_message(out.reason));
      for (NdiFtc* c : {&pd, &smc, &bsc}) {
        const NdiOutput u = c->compute(x, out.ref, 0.01);
        // Source: NdiOutput's contract, the hover fallback [m g, 0, 0] when not ok, never NaN.
        REQUIRE(u.u.allFinite());
        REQUIRE(is_finite(u.u_r));
        REQUIRE(u.thrust_paper.allFinite());
        REQUIRE(u.thrust_airframe.allFinite());
        if (u) ++ndi_ok;
        else ++ndi_singular_or_invalid;
      }
    }
    // Non-finite measurements: a status, a finite fallback.
    State bad = random_state(g, 0.5);
    bad(kPhi) = std::numeric_limits<double>::quiet_NaN();
    const NdiOutput u = pd.compute(bad, AttitudeReference{}, 0.01);
    REQUIRE(u.status == NdiStatus::kInvalidInput);
    ++ndi_singular_or_invalid;
    REQUIRE(u.u.allFinite());
    REQUIRE(u.u(0) == Approx(q.m * q.g));  // the documented hover fallback
  }
  CHECK(planners > 10);
  CHECK(ndi_ok > 0);
  CHECK(ndi_singular_or_invalid > 0);
}
