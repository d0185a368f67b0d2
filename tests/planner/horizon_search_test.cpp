// The pruned minimal-certified-horizon search (HorizonMethod::kPruned, docs/asmp-horizon.md)
// against the dense reference (kDenseGrid), and the certificate fixes it relies on.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "ftmr/core/airframe_io.hpp"
#include "ftmr/planner/asmp.hpp"
#include "ftmr/planner/quad_fault_model.hpp"
#include "test_fixtures.hpp"

using namespace ftmr;

namespace {
constexpr double kDeg = M_PI / 180;

struct Vehicle {
  std::string name;
  QuadFaultModel q;
};

std::vector<Vehicle> vehicles() {
  std::vector<Vehicle> v;
  v.push_back({"table1 (hand-written)", test::table1_model()});
  for (const char* f : {FTMR_DATA_DIR "/airframes/quadrotor_paper.toml", FTMR_TEST_DIR "/data/heavy_quadrotor.toml"}) {
    const QuadFaultModelResult r = quad_fault_model(load_airframe(f), 3);
    REQUIRE(r);
    v.push_back({f, r.model});
  }
  const QuadFaultModelResult x = quad_fault_model(test::x_quadrotor(), 3);
  REQUIRE(x);
  v.push_back({"table1 body, X layout", x.model});
  return v;
}
}  // namespace

TEST_CASE("Pruned horizon search never misses what the dense grid search certifies (seeded property)",
          "[planner][asmp][horizon]") {
  // Source: independent computation. The reference is the dense search (certificate (29) at all
  // 120 grid points, bisection of the first feasible bracket); the pruned result is re-certified
  // by asmp_feasibility() directly. Seeded draws: phi0 in [-40, 40] deg, phi_dot0 in [-3, 3] rad/s,
  // phi_ddot0 in [-20, 20] rad/s^2 (30 % from rest), phi_PE in [5, 60] deg, r0 = 0 or in [-5, 10] rad/s.
  const HorizonSearch dense_opts = [] { HorizonSearch h; h.method = HorizonMethod::kDenseGrid; return h; }();
  const HorizonSearch pruned_opts;
  REQUIRE(pruned_opts.method == HorizonMethod::kPruned);  // the default
  const double tol = pruned_opts.tol;
  const double step = std::pow(pruned_opts.T_max / pruned_opts.T_min, 1.0 / (pruned_opts.grid - 1));
  std::mt19937_64 rng(20240610);
  std::uniform_real_distribution<double> U(0, 1);
  int cases = 0, both_certified = 0, both_refused = 0, within_tol = 0, pruned_shorter = 0;
  long dense_certs = 0, pruned_certs = 0;
  for (const Vehicle& veh : vehicles()) {
    int veh_certified = 0;
    for (int c = 0; c < 700; ++c) {
      RollInitial in{(-40 + 80 * U(rng)) * kDeg, -3 + 6 * U(rng), -20 + 40 * U(rng)};
      if (U(rng) < 0.3) in.phi_dot = in.phi_ddot = 0;
      const double pe = (5 + 55 * U(rng)) * kDeg;
      const double r0 = U(rng) < 0.5 ? 0.0 : -5 + 15 * U(rng);
      const AsmpHorizon d = minimal_certified_horizon(veh.q, 0, in, pe, r0, dense_opts);
      const AsmpHorizon p = minimal_certified_horizon(veh.q, 0, in, pe, r0, pruned_opts);
      INFO(veh.name << ": phi0 " << in.phi / kDeg << " deg, phi_dot0 " << in.phi_dot << ", phi_ddot0 "
                    << in.phi_ddot << ", phi_PE " << pe / kDeg << " deg, r0 " << r0 << ": dense " << d.T << " ("
                    << d.message << "), pruned " << p.T << " (" << p.message << ")");
      ++cases;
      dense_certs += d.certificates;
      pruned_certs += p.certificates;
      REQUIRE(d.status == p.status);  // a certified dense case the pruned search refused = a miss
      if (!p) {
        ++both_refused;
        continue;
      }
      ++both_certified;
      ++veh_certified;
      CHECK(p.T <= d.T + tol);                   // never longer than the dense search's horizon
      CHECK(p.T >= d.T / step - tol);            // same first certified grid bracket
      CHECK(asmp_feasibility(veh.q, make_asmp(0, p.T, in, pe), r0));  // independently certified
      CHECK(p.feasibility.status == PlanStatus::kOk);
      CHECK(p.feasibility.line3 == asmp_feasibility(veh.q, make_asmp(0, p.T, in, pe), r0).line3);
      if (std::abs(p.T - d.T) <= tol) ++within_tol;
      else if (p.T < d.T) ++pruned_shorter;
    }
    WARN(veh.name << ": " << veh_certified << " of 700 seeded states certified");
  }
  WARN("pruned vs dense horizon search: " << cases << " cases, " << both_certified << " certified by both ("
                                          << within_tol << " within tol, " << pruned_shorter
                                          << " shorter by more than tol), " << both_refused
                                          << " refused by both; certificates per search: dense "
                                          << double(dense_certs) / cases << ", pruned " << double(pruned_certs) / cases);
  CHECK(both_certified > 200);  // the property is exercised on certified cases ...
  CHECK(both_refused > 200);    // ... and on refused ones (heavy_quadrotor: 2 F_max < m g, line 1 never holds)
  CHECK(pruned_certs * 4 < dense_certs);
}

TEST_CASE("Pruned horizon search from rest (guessed first range) never misses a dense-search horizon",
          "[planner][asmp][horizon]") {
  // Source: independent computation, as above, on the states of an envelope / a first re-plan
  // from rest (phi_dot0 = phi_ddot0 = 0), where the pruned search orders its bounds by the
  // closed-form guess CertificateBounds::rest_excludes (asmp.cpp): phi0 in [-40, 40] deg,
  // phi_PE in [5, 60] deg (phi_PE > phi0 and < phi0 both drawn), r0 = 0 or in [-5, 10] rad/s.
  const HorizonSearch dense_opts = [] { HorizonSearch h; h.method = HorizonMethod::kDenseGrid; return h; }();
  const HorizonSearch pruned_opts;
  const double tol = pruned_opts.tol;
  std::mt19937_64 rng(20261217);
  std::uniform_real_distribution<double> U(0, 1);
  int certified = 0, refused = 0;
  long bounds = 0, certs = 0;
  for (const Vehicle& veh : vehicles()) {
    for (int c = 0; c < 400; ++c) {
      const RollInitial in{(-40 + 80 * U(rng)) * kDeg, 0, 0};
      const double pe = (5 + 55 * U(rng)) * kDeg;
      const double r0 = U(rng) < 0.5 ? 0.0 : -5 + 15 * U(rng);
      const AsmpHorizon d = minimal_certified_horizon(veh.q, 0, in, pe, r0, dense_opts);
      const AsmpHorizon p = minimal_certified_horizon(veh.q, 0, in, pe, r0, pruned_opts);
      INFO(veh.name << ": phi0 " << in.phi / kDeg << " deg, phi_PE " << pe / kDeg << " deg, r0 " << r0 << ": dense "
                    << d.T << " (" << d.message << "), pruned " << p.T << " (" << p.message << ")");
      REQUIRE(d.status == p.status);
      bounds += p.bounds;
      certs += p.certificates;
      if (!p) {
        ++refused;
        continue;
      }
      ++certified;
      CHECK(std::abs(p.T - d.T) <= tol);
      CHECK(asmp_feasibility(veh.q, make_asmp(0, p.T, in, pe), r0));
    }
  }
  WARN("from rest: " << certified << " certified by both, " << refused << " refused by both; pruned: "
                     << double(certs) / (certified + refused) << " certificates, "
                     << double(bounds) / (certified + refused) << " bounds per search");
  CHECK(certified > 100);
  CHECK(refused > 100);
}

TEST_CASE("Pruned horizon search from rest on perturbed vehicles: the guess estimate never costs a horizon",
          "[planner][asmp][horizon]") {
  // Source: independent computation, as above. The from-rest guess starts its bisection at the
  // estimate CertificateBounds::rest_boundary (closed-form line 2, Newton on line 3; asmp.cpp):
  // vehicles with F_max scaled by 0.55..1.5 and I_z by 0.7..1.6 move the boundary between the
  // line-2 root (large T2 for a weak rotor) and the line-3 root, and across the grid ends
  // (F_max low enough that no T is certified). phi0 in [0, 40] deg below phi_PE in [5, 70] deg, r0 = 0 or in
  // [-5, 10] rad/s.
  const HorizonSearch dense_opts = [] { HorizonSearch h; h.method = HorizonMethod::kDenseGrid; return h; }();
  const HorizonSearch pruned_opts;
  const double tol = pruned_opts.tol;
  const QuadFaultModel base = test::table1_model();
  std::mt19937_64 rng(101217);
  std::uniform_real_distribution<double> U(0, 1);
  int certified = 0, refused = 0;
  for (int c = 0; c < 1500; ++c) {
    QuadFaultModel q = base;
    q.Fmax = base.Fmax * (0.55 + 0.95 * U(rng));
    q.Iz = base.Iz * (0.7 + 0.9 * U(rng));
    const double pe = (5 + 65 * U(rng)) * kDeg;
    const RollInitial in{U(rng) * std::min(40 * kDeg, pe), 0, 0};
    const double r0 = U(rng) < 0.5 ? 0.0 : -5 + 15 * U(rng);
    const AsmpHorizon d = minimal_certified_horizon(q, 0, in, pe, r0, dense_opts);
    const AsmpHorizon p = minimal_certified_horizon(q, 0, in, pe, r0, pruned_opts);
    INFO("case " << c << ": F_max " << q.Fmax << " N, I_z " << q.Iz << ", phi0 " << in.phi / kDeg << " deg, phi_PE "
                 << pe / kDeg << " deg, r0 " << r0 << ": dense " << d.T << " (" << d.message << "), pruned " << p.T
                 << " (" << p.message << ")");
    REQUIRE(d.status == p.status);
    if (!p) {
      ++refused;
      continue;
    }
    ++certified;
    CHECK(std::abs(p.T - d.T) <= tol);
    CHECK(asmp_feasibility(q, make_asmp(0, p.T, in, pe), r0));
  }
  WARN("from rest, perturbed vehicles: " << certified << " certified by both, " << refused << " refused by both");
  CHECK(certified > 300);
  CHECK(refused > 100);
}

TEST_CASE("Pruned horizon search: the paper's cases and invalid options", "[planner][asmp][horizon]") {
  const QuadFaultModel q = test::table1_model();
  HorizonSearch dense;
  dense.method = HorizonMethod::kDenseGrid;
  // phi0 = -10 deg -> 30 deg from rest: certified only on a window (asmp.hpp), found by both.
  const AsmpHorizon a = minimal_certified_horizon(q, 0, RollInitial{-10 * kDeg, 0, 0}, 30 * kDeg, 0.0);
  const AsmpHorizon b = minimal_certified_horizon(q, 0, RollInitial{-10 * kDeg, 0, 0}, 30 * kDeg, 0.0, dense);
  REQUIRE(a);
  REQUIRE(b);
  CHECK(std::abs(a.T - b.T) <= HorizonSearch{}.tol);
  CHECK(a.certificates < b.certificates);
  // Line 1 (eq. (29)): phi_PE = 62 deg > acos(1/2) = 60 deg: refused by the bounds alone.
  const AsmpHorizon c = minimal_certified_horizon(q, 0, RollInitial{0, 0, 0}, 62 * kDeg, 0.0);
  CHECK(c.status == PlanStatus::kInfeasible);
  CHECK(c.certificates == 0);
  HorizonSearch bad;
  bad.T_max = bad.T_min;
  CHECK(minimal_certified_horizon(q, 0, RollInitial{}, 40 * kDeg, 0.0, bad).status == PlanStatus::kInvalidInput);
}

TEST_CASE("Certificate margin has the sign of the certificate", "[planner][asmp][horizon]") {
  // Source: definition of asmp_margin (>= 0 iff kOk), checked over a T sweep that crosses the
  // lower end of the certified set of phi0 = 0 -> 40 deg from rest.
  const QuadFaultModel q = test::table1_model();
  int ok = 0, not_ok = 0;
  for (double T = 0.2; T < 4; T *= 1.07) {
    const AsmpFeasibility f = asmp_feasibility(q, make_asmp(0, T, RollInitial{0, 0.5, 2}, 40 * kDeg), 1.0);
    const double g = asmp_margin(q, f);
    CHECK(std::isfinite(g));
    CHECK((g >= 0) == static_cast<bool>(f));
    (f ? ok : not_ok) += 1;
  }
  CHECK(ok > 3);
  CHECK(not_ok > 3);
}

TEST_CASE("Braking-only quintic: phi''(T) = 0 of (26) is not round-off in line 3", "[planner][asmp]") {
  // phi0 = 8.1 deg, phi_dot0 = -0.88 rad/s, phi_ddot0 = 16.59 rad/s^2 -> phi_PE = 6.7 deg at
  // T = 0.07 s: phi_a'' >= 0 on [0, T] (for T <= 0.08 s) (checked on a dense sample below), so its minimum is the
  // end value 0 of (26) and, with the lower yaw rate clamped at 0 (r0 = -2.78 rad/s), line 3 is
  // exactly 0 (feasible). The evaluated cubic gave +-1e-13 there, and the certified set of T
  // chattered on [0.05, 0.19] s (hundreds of windows on a 1e-4 s scan).
  const QuadFaultModel q = test::table1_model();
  const RollInitial in{8.1 * kDeg, -0.88, 16.59};
  const AsmpTrajectory tr = make_asmp(0, 0.07, in, 6.7 * kDeg);
  double dd_min = 1e9;
  for (int k = 0; k < 10000; ++k) {
    double p, d, dd;
    tr.eval(0.07 * k / 10000, &p, &d, &dd);
    dd_min = std::min(dd_min, dd);
  }
  REQUIRE(dd_min >= 0);
  CHECK(critical_times(tr).ddphi_min == 0.0);
  CHECK(asmp_feasibility(q, tr, -2.78).line3 == 0.0);
  int points = 0, certified = 0;
  for (double T = 0.05; T < 0.08; T += 1e-4, ++points)  // phi_a'' >= 0 on [0, T] for all these T (cubic in s sampled at 2001 points, by hand)
    certified += asmp_feasibility(q, make_asmp(0, T, in, 6.7 * kDeg), -2.78) ? 1 : 0;
  CHECK(certified == points);
}
