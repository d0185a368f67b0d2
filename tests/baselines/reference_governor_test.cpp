// Tests of the baselines module: the reference governor (Nam et al. Section 5.3, their ref. [26]).
// Every expected value names its source. Airframe: data/airframes/quadrotor_paper.toml (Table 1).
#include <catch2/catch.hpp>
#include "paper_vehicle.hpp"
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "ftmr/baselines/reference_governor.hpp"
#include "ftmr/core/airframe_io.hpp"
#include "ftmr/core/constants.hpp"
#include "ftmr/core/validation.hpp"

using namespace ftmr;

namespace {

constexpr double kDeg = kRadPerDeg;

using ftmr::test::paper_model;

State governor_test_state() {
  // A spinning, slightly tilted fault state (paper frame): yaw rate near the PE value 4.9 rad/s
  // (docs/authors-code.md A18), moving at 1 m/s in x.
  State x = State::Zero();
  x(kZ) = 3.0;
  x(kVx) = 1.0;
  x(kPhi) = 0.2;
  x(kTheta) = 0.05;
  x(kPsi) = 0.7;
  x(kP) = 0.3;
  x(kQ) = -0.2;
  x(kR) = 4.9;
  return x;
}

}  // namespace

TEST_CASE("governor: projection respects its constraint set (hand bounds)", "[baselines][governor]") {
  const QuadFaultModel q = paper_model();
  const State x = governor_test_state();
  for (GovernorInputSet set : {GovernorInputSet::kExactRotorLimits, GovernorInputSet::kCodeBox}) {
    ReferenceGovernorOptions o;
    o.input_set = set;
    ReferenceGovernor g(q, o, {{10.0, 10.0}}, 1.5);
    for (double phi_star : {0.0, 0.35, 0.7}) {
      const GovernorProjection p = g.project(x, phi_star, 3.0);
      REQUIRE(p.report.status == GovernorStatus::kOk);
      const double mg = q.m * q.g, l = q.l, Fb = q.Fmax;
      if (set == GovernorInputSet::kCodeBox) {
        // Hand bounds of the coded set: m g <= u_f <= 2 m g, 0 <= u_p <= l m g (m g = 12.576 N).
        CHECK(p.u_f >= mg - 1e-9);
        CHECK(p.u_f <= 2 * mg + 1e-9);
        CHECK(p.u_p >= -1e-12);
        CHECK(p.u_p <= l * mg + 1e-12);
      } else {
        // Eq. (5) inverted by hand: F2 = u_p / l, F1 + F3 = u_f - F2, F3 - F1 = u_q / l; each in [0, F̄].
        const double F2 = p.u_p / l, F1 = 0.5 * (p.u_f - F2 - p.u_q / l), F3 = 0.5 * (p.u_f - F2 + p.u_q / l);
        for (double F : {F1, F2, F3}) {
          CHECK(F >= -1e-9);
          CHECK(F <= Fb + 1e-9);
        }
        CHECK(std::abs(F1 - p.F[0]) < 1e-9);
      }
      CHECK(governor_input_admissible(q, set, p.u_f, p.u_p, p.u_q, 1e-9));
      // Optimality on a coarse grid of the same box (independent search): no grid point of the
      // admissible set gives a lower objective than the solver (tolerance 1e-6 relative).
      double best = std::numeric_limits<double>::infinity();
      const int n = 12;
      for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j)
          for (int k = 0; k <= n; ++k) {
            double uf, up, uq;
            if (set == GovernorInputSet::kCodeBox) {
              uf = mg + mg * i / n;
              up = l * mg * j / n;
              uq = -2 * l * Fb + 4 * l * Fb * k / n;
            } else {
              const double F1g = Fb * i / n, F2g = Fb * j / n, F3g = Fb * k / n;
              uf = F1g + F2g + F3g;
              up = l * F2g;
              uq = l * (F3g - F1g);
            }
            const GovernorOneStep y = governor_one_step(q, x, uf, up, uq, o.horizon);
            const double J = (y.phi1 - phi_star) * (y.phi1 - phi_star) + y.theta1 * y.theta1 +
                             (y.z1 - 3.0) * (y.z1 - 3.0);
            best = std::fmin(best, J);
          }
      CHECK(p.objective <= best * (1 + 1e-6) + 1e-15);
    }
  }
}

TEST_CASE("governor: the roll choice minimises the predicted distance (grid search)", "[baselines][governor]") {
  const QuadFaultModel q = paper_model();
  ReferenceGovernorOptions o;
  State x = governor_test_state();
  for (GovernorMethod method : {GovernorMethod::kSlsqp, GovernorMethod::kCobyla}) {
    o.method = method;
    ReferenceGovernor g(q, o, {{0.0, 0.0}}, 1.5);
    // Several targets around the vehicle: the best roll is at either bound or (target nearly
    // along the thrust direction) interior.
    for (const Waypoint& w : {Waypoint{10, 0}, Waypoint{-10, 0}, Waypoint{0, 10}, Waypoint{0, -10},
                              Waypoint{0.01, -0.0002}}) {
      const RollChoice c = g.choose_roll(x, w);
      REQUIRE(c.report.status == GovernorStatus::kOk);
      CHECK(c.phi_star >= o.roll_min);
      CHECK(c.phi_star <= o.roll_max);
      // Independent grid search over [0, 40 deg] in 0.01 deg steps of the same prediction.
      double best = std::numeric_limits<double>::infinity();
      for (int i = 0; i <= 4000; ++i)
        best = std::fmin(best, governor_predicted_distance_sq(q, x, w, o.roll_max * i / 4000.0, o.horizon));
      const double d0 = governor_predicted_distance_sq(q, x, w, c.phi_star, o.horizon);
      CHECK(d0 <= best + 1e-12 * (1 + best));
      // Neighbouring roll values (+-0.5 deg, clipped to the interval) do not do better.
      for (double dphi : {-0.5 * kDeg, 0.5 * kDeg}) {
        const double phi = std::clamp(c.phi_star + dphi, o.roll_min, o.roll_max);
        CHECK(d0 <= governor_predicted_distance_sq(q, x, w, phi, o.horizon) + 1e-12);
      }
    }
  }
  // The prediction itself, by hand at zero velocity and phi = 0: a level vehicle with no
  // horizontal thrust stays put, so the predicted distance is |p - w|^2 = 3^2 + 4^2 = 25.
  x(kVx) = 0;
  x(kX) = 0;
  x(kY) = 0;
  CHECK(governor_predicted_distance_sq(q, x, {3.0, 4.0}, 0.0, 0.01) == Approx(25.0).epsilon(1e-12));
}

TEST_CASE("governor: the authors' phi/theta swap turns the predicted thrust direction by +90 deg", "[baselines][governor]") {
  // Hand derivation at rest, psi = 0, r = 0 (so psi(tau) = 0), roll phi, horizon h: the forced
  // response of d'' = -c d' + g u (c = k_t / m, unit direction u) is s u with
  // s = g (h / c - (1 - exp(-c h)) / c^2), and p(t + h) = p + tan(phi) s u. Correct model (eq. (3),
  // theta = 0): u = (sin psi, -cos psi) = (0, -1); the authors' swap (A17): u = (cos psi, sin psi)
  // = (1, 0). Target w = (1, 0) from the origin: |p - w|^2 = 1 + t^2 s^2 (correct), (t s - 1)^2 (swap).
  const QuadFaultModel q = paper_model();
  State x = State::Zero();
  x(kZ) = 3;
  const double h = 0.5, phi = 20 * kDeg, c = q.kt / q.m, t = std::tan(phi);
  const double s = q.g * (h / c - (1 - std::exp(-c * h)) / (c * c));
  // RK4 with 8 substeps over 0.5 s: s to ~1e-8 relative, so both to 1e-7 m^2 (s = 1.15 m here).
  CHECK(governor_predicted_distance_sq(q, x, {1.0, 0.0}, phi, h) == Approx(1 + t * t * s * s).margin(1e-7));
  CHECK(governor_predicted_distance_sq(q, x, {1.0, 0.0}, phi, h, true) == Approx((t * s - 1) * (t * s - 1)).margin(1e-7));
  // and the two models differ by far more than that (the direction matters): 1.18 vs 0.34 m^2.
  CHECK(std::abs(governor_predicted_distance_sq(q, x, {1.0, 0.0}, phi, h) -
                 governor_predicted_distance_sq(q, x, {1.0, 0.0}, phi, h, true)) > 0.5);
  // The option reaches the governor's own choice: toward (10, 0) only the swapped model sees progress.
  ReferenceGovernorOptions o;
  o.authors_axis_swap = true;
  ReferenceGovernor g(q, o, {{10.0, 0.0}}, 1.5);
  const RollChoice swapped = g.choose_roll(x, {10.0, 0.0});
  REQUIRE(swapped.report.status == GovernorStatus::kOk);
  CHECK(swapped.phi_star == Approx(o.roll_max));  // moving along +x only helps: the upper bound
  ReferenceGovernor plain(q, ReferenceGovernorOptions{}, {{10.0, 0.0}}, 1.5);
  CHECK(plain.choose_roll(x, {10.0, 0.0}).phi_star == Approx(o.roll_min).margin(1e-6));  // thrust along -y only adds distance
}

TEST_CASE("governor: invalid options name the key", "[baselines][governor]") {
  ReferenceGovernorOptions o;
  o.roll_max = 2.0;
  CHECK_THROWS_WITH(ValidateOrThrow(o, "ReferenceGovernorOptions"), Catch::Contains("ReferenceGovernorOptions.roll_max"));
  o = ReferenceGovernorOptions{};
  o.period = 0;
  CHECK_THROWS_WITH(ValidateOrThrow(o, "ReferenceGovernorOptions"), Catch::Contains("ReferenceGovernorOptions.period"));
  CHECK_THROWS_WITH(ReferenceGovernor(paper_model(), ReferenceGovernorOptions{}, {}, 1.5),
                    Catch::Contains("waypoints"));
}
