// hover_model: thrust-unit maps, the exact max-min LP, consistency roots, zero-torque reach.
#include <catch2/catch.hpp>

#include <random>

#include "equilibrium_test_util.hpp"
#include "ftmr/planner/periodic_equilibrium.hpp"
#include "ftmr/planner/quad_fault_model.hpp"

using namespace ftmr;
using namespace ftmr::equilibrium;
using eq_test::rad;

TEST_CASE("make_hover_model: per-newton maps and thrust limits from the effectiveness matrix", "[equilibrium][model]") {
  // hexacopter_paper: commands in % PWM, k_f = 0.0667 N/%, 0..100 %. Per newton of thrust the
  // force column is the unit axis and the torque column p x a + s c a (core/effectiveness.hpp / k).
  const Airframe a = eq_test::preset("hexacopter_paper");
  const HoverModel m = make_hover_model(a, {3, 0});
  REQUIRE(m.m() == 4);
  CHECK(m.healthy == std::vector<int>{1, 2, 4, 5});
  const WrenchMap W = effectiveness(a);
  for (int c = 0; c < 4; ++c) {
    const int i = m.healthy[static_cast<size_t>(c)];
    CHECK((m.A_f.col(c) - W.block<3, 1>(3, i) / 0.0667).norm() < 1e-12);
    CHECK((m.A_tau.col(c) - W.block<3, 1>(0, i) / 0.0667).norm() < 1e-12);
    const Rotor& r = a.rotors[static_cast<size_t>(i)];
    const Vec3 tau = r.position_B.cross(r.axis_B) + spin_sign(r.spin) * r.moment_ratio * r.axis_B;
    CHECK((m.A_tau.col(c) - tau).norm() < 1e-12);
    CHECK(m.F_hi[c] == Approx(6.67).epsilon(1e-12));
    CHECK(m.F_lo[c] == 0);
  }
  CHECK(m.weight() == Approx(1.4 * 9.8));
  CHECK_THROWS_AS(make_hover_model(a, {6}), std::invalid_argument);
  CHECK_THROWS_AS(make_hover_model(a, {1, 1}), std::invalid_argument);
  CHECK_THROWS_AS(make_hover_model(a, {0, 1, 2, 3, 4, 5}), std::invalid_argument);
}

TEST_CASE("torque_demand and orbit radius against Nam et al.'s PE (B.1)-(B.3), eq. (19) with drag",
          "[equilibrium][model]") {
  // PE with theta_PE = 0 in the paper frame (= body frame for quadrotor_paper, rotor 4 lost):
  // n = (0, sin phi, cos phi), w = psi_dot n = (0, q, r). Hand derivation with I = diag(Ix, Iy, Iz):
  // n x I n = ((Iz - Iy) n_y n_z, 0, 0), so the demand is (u_p, u_q, u_r) =
  // ((Iz - Iy) r^2 tan(phi), 0, k_r r) (periodic_equilibrium.hpp), and the orbit radius is
  // radius_drag (docs/papers.md Q3).
  const Airframe a = eq_test::preset("quadrotor_paper");
  const HoverModel m = make_hover_model(a, {3});
  const QuadFaultModel q = quad_fault_model(a, 3).model;
  for (double deg : {0.0, 20.0, 40.0, 56.0}) {
    const PeriodicEquilibrium pe = periodic_equilibrium(q, rad(deg));
    REQUIRE(pe);
    const Vec3 n(0, std::sin(rad(deg)), std::cos(rad(deg)));
    const Vec3 t = torque_demand(m, n, pe.psi_dot);
    CHECK(t.x() == Approx(pe.u_p).margin(1e-12));
    CHECK(t.y() == Approx(0).margin(1e-12));
    CHECK(t.z() == Approx(pe.u_r).epsilon(1e-12));
    Eigen::VectorXd F(3);
    F << pe.F[0], pe.F[1], pe.F[2];
    CHECK(orbit_radius(m, n, pe.psi_dot, F) == Approx(pe.radius_drag).epsilon(1e-10).margin(1e-14));
    CHECK(saturation_margin(m, F) == Approx(pe.margin).epsilon(1e-12));
  }
  const Eigen::Vector2d rp = roll_pitch_from_up(Vec3(-std::sin(0.3), std::sin(0.2) * std::cos(0.3), std::cos(0.2) * std::cos(0.3)));
  CHECK(rp[0] == Approx(0.2));
  CHECK(rp[1] == Approx(0.3));
}

TEST_CASE("max_margin_lp: hand-solved cases", "[equilibrium][lp]") {
  // 1. F1 + F2 = 1 in [0, 1]^2: F = (1/2, 1/2), margin min(F_i, 1 - F_i) = 1/2.
  Eigen::MatrixXd E(1, 2);
  E << 1, 1;
  Eigen::VectorXd d(1), lo = Eigen::VectorXd::Zero(2), hi = Eigen::VectorXd::Ones(2);
  d << 1;
  MarginLp r = max_margin_lp(E, d, lo, hi);
  REQUIRE(r.status == LpStatus::kOk);
  CHECK(r.margin == Approx(0.5));
  CHECK(r.kernel_dimension == 1);
  // 2. F1 + F2 = 1.8: F = (0.9, 0.9), margin 0.1 (upper limits bind).
  d << 1.8;
  r = max_margin_lp(E, d, lo, hi);
  CHECK(r.margin == Approx(0.1));
  CHECK(r.F[0] == Approx(0.9));
  // 3. F1 + F2 = 2.5: infeasible box, best margin -0.25 (F = 1.25 each).
  d << 2.5;
  r = max_margin_lp(E, d, lo, hi);
  CHECK(r.margin == Approx(-0.25));
  // 4. Inconsistent equalities: F1 + F2 = 1 and F1 + F2 = 2.
  Eigen::MatrixXd E2(2, 2);
  E2 << 1, 1, 1, 1;
  Eigen::VectorXd d2(2);
  d2 << 1, 2;
  CHECK(max_margin_lp(E2, d2, lo, hi).status == LpStatus::kInconsistent);
  // 5. Unique solution (k = 0): F = (0.2, 0.7), margin 0.2.
  Eigen::MatrixXd E3 = Eigen::MatrixXd::Identity(2, 2);
  Eigen::VectorXd d3(2);
  d3 << 0.2, 0.7;
  r = max_margin_lp(E3, d3, lo, hi);
  CHECK(r.kernel_dimension == 0);
  CHECK(r.margin == Approx(0.2));
  // 6. The candidate cap is honoured (k = 2 here; k <= 1 is solved in closed form, no cap).
  Eigen::MatrixXd E4(1, 3);
  E4 << 1, 1, 1;
  Eigen::VectorXd d4(1);
  d4 << 1.5;
  CHECK(max_margin_lp(E4, d4, Eigen::VectorXd::Zero(3), Eigen::VectorXd::Ones(3), 1).status == LpStatus::kTooLarge);
  CHECK(max_margin_lp(E4, d4, Eigen::VectorXd::Zero(3), Eigen::VectorXd::Ones(3)).margin == Approx(0.5));
}

TEST_CASE("max_margin_lp: one kernel direction (closed form) against a dense scan (seeded)", "[equilibrium][lp]") {
  // Independent computation: F = F0 + N z with one kernel column; min_i min(F_i - lo_i, hi_i - F_i)
  // scanned at 200001 values of z in [-4, 4] (Lipschitz 1: grid error <= 4e-5).
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::MatrixXd E(4, 5);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 5; ++j) E(i, j) = U(rng);
    Eigen::VectorXd lo(5), hi(5), Fs(5);
    for (int j = 0; j < 5; ++j) {
      lo[j] = 0.5 * U(rng);
      hi[j] = lo[j] + 1 + std::abs(U(rng));
      Fs[j] = lo[j] + (hi[j] - lo[j]) * (0.5 + 0.7 * U(rng));
    }
    const Eigen::VectorXd d = E * Fs;
    const MarginLp r = max_margin_lp(E, d, lo, hi);
    REQUIRE(r.status == LpStatus::kOk);
    REQUIRE(r.kernel_dimension == 1);
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(E, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::VectorXd N = svd.matrixV().col(4), F0 = svd.solve(d);
    double best = -1e300;
    for (int i = 0; i <= 200000; ++i) {
      const Eigen::VectorXd F = F0 + N * (-4 + 8e-5 * i);
      best = std::max(best, std::min((F - lo).minCoeff(), (hi - F).minCoeff()));
    }
    INFO("trial " << trial);
    CHECK(r.margin >= best - 1e-12);
    CHECK(r.margin <= best + 4e-5);
    CHECK((E * r.F - d).norm() < 1e-12);
  }
}

TEST_CASE("max_margin_lp: random LPs against a dense grid over the kernel (seeded)", "[equilibrium][lp]") {
  // Independent computation: with E 2 x 4 the solution set is F0 + N z, z in R^2; the margin
  // min_i min(F_i - lo_i, hi_i - F_i) is maximised by brute force on a 401 x 401 grid of z (the LP
  // optimum must be >= every grid value and within the grid's resolution of the best one).
  std::mt19937 rng(20261212);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::MatrixXd E(2, 4);
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 4; ++j) E(i, j) = U(rng);
    Eigen::VectorXd lo(4), hi(4), Fs(4);
    for (int j = 0; j < 4; ++j) {
      lo[j] = 0.5 * U(rng) - 1;
      hi[j] = lo[j] + 1 + std::abs(U(rng));
      Fs[j] = lo[j] + (hi[j] - lo[j]) * (0.5 + 0.6 * U(rng));
    }
    const Eigen::VectorXd d = E * Fs;
    const MarginLp r = max_margin_lp(E, d, lo, hi);
    REQUIRE(r.status == LpStatus::kOk);
    CHECK((E * r.F - d).norm() < 1e-12);
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(E, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::MatrixXd N = svd.matrixV().rightCols(2);
    const Eigen::VectorXd F0 = svd.solve(d);
    double grid_best = -1e300;
    const double span = 4;
    for (int i = 0; i <= 400; ++i)
      for (int j = 0; j <= 400; ++j) {
        const Eigen::Vector2d z(-span + 2 * span * i / 400, -span + 2 * span * j / 400);
        const Eigen::VectorXd F = F0 + N * z;
        grid_best = std::max(grid_best, std::min((F - lo).minCoeff(), (hi - F).minCoeff()));
      }
    INFO("trial " << trial);
    CHECK(r.margin >= grid_best - 1e-12);
    CHECK(r.margin <= grid_best + 2 * span / 400 * 1.5);  // Lipschitz 1 per unit |z| (N orthonormal)
  }
}

TEST_CASE("consistent_rates: the PE yaw rate of Nam et al. is the root at the PE tilt", "[equilibrium][model]") {
  // Three healthy rotors: [A_tau; n^T A_f] is 4 x 3, so (E1)-(E2) fix Omega at a given tilt. At the
  // PE tilt (theta_PE = 0, phi_PE) the root must be psi_dot_PE (eq. (20)) and the unique thrusts
  // the PE thrusts F1..F3 (eq. (5)). quadrotor_paper_x: paper frame rotated by yaw_offset.
  for (const char* name : {"quadrotor_paper", "quadrotor_paper_x"}) {
    const Airframe a = eq_test::preset(name);
    for (int failed = 0; failed < 4; ++failed) {
      const QuadFaultModelResult qm = quad_fault_model(a, failed);
      REQUIRE(qm);
      const HoverModel m = make_hover_model(a, {failed});
      const Mat3 R_BP = Eigen::AngleAxisd(qm.model.yaw_offset, Vec3::UnitZ()).toRotationMatrix();
      for (double deg : {0.0, 15.0, 40.0, 60.0}) {
        const PeriodicEquilibrium pe = periodic_equilibrium(qm.model, rad(deg));
        REQUIRE(pe);
        const Vec3 n = R_BP * Vec3(0, std::sin(rad(deg)), std::cos(rad(deg)));
        const ConsistentRates cr = consistent_rates(m, n, 100);
        INFO(name << " failed " << failed << " phi " << deg);
        REQUIRE_FALSE(cr.any_rate);
        bool found = false;
        for (double Om : cr.rates)
          if (std::abs(Om - pe.psi_dot) < 1e-9 * std::abs(pe.psi_dot)) found = true;
        CHECK(found);
        const MarginLp lp = relaxed_hover_lp(m, n, pe.psi_dot);
        REQUIRE(lp.status == LpStatus::kOk);
        CHECK(lp.kernel_dimension == 0);
        for (int k = 0; k < 3; ++k) {
          const int rotor = qm.model.airframe_rotor[static_cast<size_t>(k)];
          const auto col = std::find(m.healthy.begin(), m.healthy.end(), rotor) - m.healthy.begin();
          CHECK(lp.F[col] == Approx(pe.F[static_cast<size_t>(k)]).epsilon(1e-9).margin(1e-9));
        }
        CHECK(lp.margin == Approx(pe.margin).epsilon(1e-9).margin(1e-9));
      }
    }
  }
}

TEST_CASE("zero_torque_reach: hand-derived cases", "[equilibrium][model]") {
  const Airframe hexa = eq_test::preset("hexacopter_paper");
  const double Fmax = 6.67;
  // Standard hexagon, rotor 1 lost: zero torque forces the opposite rotor 4 to 0 (the positive-
  // kernel boundary); the other four at F_max cancel in roll, pitch and yaw (two CW, two CCW in
  // opposite pairs), so the largest |f| is 4 F_max = 26.68 N.
  ZeroTorqueReach r = zero_torque_reach(make_hover_model(hexa, {0}));
  CHECK(r.kernel_dimension == 2);
  CHECK(r.max_force == Approx(4 * Fmax).epsilon(1e-12));
  // Rotors 1 and 4 lost (a rectangle): all four at F_max give zero torque, |f| = 4 F_max.
  r = zero_torque_reach(make_hover_model(hexa, {0, 3}));
  CHECK(r.max_force == Approx(4 * Fmax).epsilon(1e-12));
  // Three healthy rotors of a quadrotor: the torque map is nonsingular, F = 0 only.
  r = zero_torque_reach(make_hover_model(eq_test::preset("quadrotor_paper"), {3}));
  CHECK(r.kernel_dimension == 0);
  CHECK(r.max_force == 0);
}

TEST_CASE("still_hover_lp: a reversible rotor's margin counts from command_min < 0", "[equilibrium][lp][reversible]") {
  // quadrotor_paper_x upright (n = z): four equations (three torques, thrust m g) in four thrusts
  // have the one solution F_i = m g / 4 = 12.57642 / 4 = 3.144105 N (the file: command_max = m g).
  // Margin min_i min(F_i - F_lo, F_hi - F_i): fixed-sign F_lo = 0 -> min(3.144105, 9.432315) =
  // 3.144105 N; reversible F_lo = -12.57642 -> min(15.720525, 9.432315) = 9.432315 N.
  Airframe a = eq_test::preset("quadrotor_paper_x");
  const MarginLp fixed = still_hover_lp(make_hover_model(a, {}), Vec3::UnitZ());
  REQUIRE(fixed.status == LpStatus::kOk);
  CHECK(fixed.margin == Approx(3.144105).epsilon(1e-9));
  for (Rotor& r : a.rotors) r.command_min = -r.command_max;
  const MarginLp rev = still_hover_lp(make_hover_model(a, {}), Vec3::UnitZ());
  REQUIRE(rev.status == LpStatus::kOk);
  CHECK(rev.margin == Approx(9.432315).epsilon(1e-9));
}
