// Airframe report (core/report.hpp): ranks, conditioning and hover feasibility after one failure.
// "Attainable" claims are verified independently by checking the returned command (B u = b and
// command limits); "not attainable" claims against the hand derivations written next to them.
#include <catch2/catch.hpp>

#include <Eigen/LU>
#include <Eigen/QR>

#include <cmath>
#include <filesystem>
#include <random>

#include "ftmr/core/airframe_io.hpp"
#include "ftmr/core/effectiveness.hpp"
#include "ftmr/core/report.hpp"

using namespace ftmr;

namespace {

Airframe preset(const char* file) { return load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/" + file); }

/// Independent check of an attainable hover command: zero torque, f_z = m g, within limits.
void verify_hover_command(const Airframe& a, RotorMask failed, const HoverCheck& h) {
  REQUIRE(h.status == HoverStatus::kAttainable);
  REQUIRE(h.command.size() == a.num_rotors());
  const Vec6 w = effectiveness(a, failed, FailedColumns::kZeroed) * h.command;
  CHECK(w.head<3>().cwiseAbs().maxCoeff() < 1e-9 * a.weight());
  CHECK(w[5] == Approx(a.weight()).epsilon(1e-9));
  for (int i = 0; i < a.num_rotors(); ++i) {
    const Rotor& r = a.rotors[static_cast<size_t>(i)];
    if (failed & rotor_bit(i)) {
      CHECK(h.command[i] == 0.0);
    } else {
      CHECK(h.command[i] >= r.command_min - 1e-9 * r.command_max);
      CHECK(h.command[i] <= r.command_max * (1 + 1e-9));
    }
  }
}

}  // namespace

TEST_CASE("report: quadrotor of Nam et al.", "[report][paper]") {
  const Airframe a = preset("quadrotor_paper.toml");
  const AirframeReport r = analyse_airframe(a);
  CHECK(r.num_rotors == 4);
  CHECK(r.weight == Approx(1.282 * 9.81));
  CHECK(r.rank_hover_map == 4);
  REQUIRE(r.condition_number_defined);
  // Singular values of eq. (4): its rows are mutually orthogonal (check: row products vanish),
  // so sigma = row norms = {2 (u_f), sqrt(2) l (u_p), sqrt(2) l (u_q), 2 b (u_r)}.
  const double l = 0.1, b = 6.6e-3;
  CHECK(r.singular_values[0] == Approx(2.0));
  CHECK(r.singular_values[1] == Approx(std::sqrt(2.0) * l));
  CHECK(r.singular_values[2] == Approx(std::sqrt(2.0) * l));
  CHECK(r.singular_values[3] == Approx(2 * b));
  CHECK(r.condition_number == Approx(2.0 / (2 * b)));
  // Nominal hover: by symmetry F_i = m g / 4 (= 3.144 N, inside [0, 12.58]).
  verify_hover_command(a, 0, r.nominal_hover);
  for (int i = 0; i < 4; ++i) CHECK(r.nominal_hover.command[i] == Approx(a.weight() / 4));
  REQUIRE(r.single_failures.size() == 4);
  for (const RotorFailureCase& c : r.single_failures) {
    INFO("failed rotor " << c.failed_rotor);
    // 4 x 3 map: rank <= 3. Torque map with R4 failed, [[0 l 0]; [-l 0 l]; [b -b b]], has
    // det = -l (-l b - l b) = 2 l^2 b != 0 -> rank 3 (same for every rotor by symmetry).
    CHECK(c.rank_hover_map == 3);
    CHECK(c.rank_torque_map == 3);
    CHECK(c.min_singular_value > 1e-3);
    // Zero-torque hover is impossible (why the paper's vehicle must spin, Sec. 4): with R4 failed,
    // tau_x = l F2 = 0 -> F2 = 0; tau_y = l (F3 - F1) = 0 and F1 + F3 = m g -> F1 = F3 = m g / 2;
    // then tau_z = b (F1 - F2 + F3) = b m g != 0. So b = [0 0 0 m g] is outside the range.
    CHECK(c.hover.status == HoverStatus::kNotAttainable);
    CHECK(c.hover.reason.find("outside the range") != std::string::npos);
    CHECK(c.hover.command.size() == 0);
  }
}

TEST_CASE("report: standard hexagon of Giribet et al. (theta = 90 deg)", "[report][paper]") {
  const Airframe a = preset("hexacopter_paper.toml");
  const AirframeReport r = analyse_airframe(a);
  verify_hover_command(a, 0, r.nominal_hover);
  REQUIRE(r.single_failures.size() == 6);
  const double kf = 0.0667, W = 1.4 * 9.8;
  for (const RotorFailureCase& c : r.single_failures) {
    const int j = c.failed_rotor;
    INFO("failed rotor " << j + 1);
    // Sec. III-A: rank(A_j tilde) = 3 (kernel of dim 2 in R^5).
    CHECK(c.rank_torque_map == 3);
    // Hover map rank 4: the f_z row k_f [1 1 1 1 1] does not vanish on N(A_j tilde) (it gives
    // 2 k_f on each of the two kernel vectors), so it is not in the row space of A_j tilde.
    CHECK(c.rank_hover_map == 4);
    CHECK(c.min_singular_value > 1e-3);
    // Zero-torque hover IS attainable (the paper's point is the torque directions, not hover):
    // u in N(A_j tilde); for j = 2: u = a [1 0 1 0 0] + c [0 1 0 0 1]
    // over rotors (1,3,4,5,6), 2 k_f (a + c) = m g -> a + c = 102.85 %, e.g. a = c = 51.4 %,
    // and the rotor opposite the failed one gets exactly 0.
    verify_hover_command(a, rotor_bit(j), c.hover);
    const int opposite = (j + 3) % 6;
    CHECK(std::abs(c.hover.command[opposite]) < 1e-9);
    double sum = 0;
    for (int i = 0; i < 6; ++i) sum += c.hover.command[i];
    CHECK(kf * sum == Approx(W));
  }
}

TEST_CASE("report: hover check needs the vertex search and can prove infeasibility", "[report]") {
  Airframe a = preset("hexacopter_paper.toml");
  const RotorMask f2 = rotor_bit(1);
  SECTION("min-norm solution violates limits, a vertex does not") {
    // Rotors 1 and 4 limited to 30 %: a <= 30 forces c = 102.85 - a >= 72.85 (<= 100): feasible,
    // but the minimum-norm solution a = c = 51.4 % violates the new limit.
    a.rotors[0].command_max = 30;
    a.rotors[3].command_max = 30;
    const HoverCheck h = check_hover(a, f2, {});
    verify_hover_command(a, f2, h);
    CHECK(h.reason.find("vertex") != std::string::npos);
    SECTION("enumeration cap gives kUnknown, not a guess") {
      ReportOptions o;
      o.max_vertex_candidates = 1;  // needs C(5,1) 2^1 = 10
      const HoverCheck u = check_hover(a, f2, o);
      CHECK(u.status == HoverStatus::kUnknown);
      CHECK(u.command.size() == 0);
    }
  }
  SECTION("positive minimum command makes it infeasible") {
    // Every solution has u_5 = 0 (w_4 = 0 for all w in N(A_2 tilde), Sec. III-A), so with
    // command_min = 1 % on rotor 5 no admissible command exists.
    a.rotors[4].command_min = 1.0;
    const HoverCheck h = check_hover(a, f2, {});
    CHECK(h.status == HoverStatus::kNotAttainable);
    CHECK(h.reason.find("enumeration") != std::string::npos);
  }
  SECTION("too little thrust") {
    // a + c = 102.85 % with a, c <= 50 % is impossible.
    for (Rotor& r : a.rotors) r.command_max = 50;
    CHECK(check_hover(a, f2, {}).status == HoverStatus::kNotAttainable);
    for (Rotor& r : a.rotors) r.command_max = 52;  // 2 * 52 >= 102.85: feasible again
    verify_hover_command(a, f2, check_hover(a, f2, {}));
  }
}

TEST_CASE("report: tilted hexagon (theta = 73 deg, Example 2) hovers after any failure", "[report][paper]") {
  // Lemma 2: with theta != 90 deg and |tan theta| != k_t/(sqrt 3 l k_f), a positive kernel vector of
  // A_j tilde exists; hover with zero torque then needs it scaled to f_z = m g within 100 %.
  const Airframe a = with_uniform_tilt(preset("hexacopter_paper.toml"), 73.0 * M_PI / 180.0);
  const AirframeReport r = analyse_airframe(a);
  for (const RotorFailureCase& c : r.single_failures) {
    INFO("failed rotor " << c.failed_rotor + 1);
    CHECK(c.rank_torque_map == 3);
    CHECK(c.rank_hover_map == 4);
    verify_hover_command(a, rotor_bit(c.failed_rotor), c.hover);
  }
}

TEST_CASE("report: options and directory errors", "[report]") {
  const Airframe a = preset("quadrotor_paper.toml");
  ReportOptions o;
  o.rank_tolerance = 0;
  try {
    (void)analyse_airframe(a, o);
    FAIL("no exception");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("rank_tolerance: expected a finite value > 0, got 0") != std::string::npos);
  }
  CHECK_THROWS_AS(analyse_directory(std::string(FTMR_TEST_DIR) + "/no_such_dir"), std::invalid_argument);
  // The bad corpus: the first file in name order (asymmetric_inertia.toml) is reported.
  try {
    (void)analyse_directory(std::string(FTMR_TEST_DIR) + "/bad_airframes");
    FAIL("no exception");
  } catch (const AirframeError& e) {
    CHECK(std::string(e.what()).find("asymmetric_inertia.toml") != std::string::npos);
  }
  const auto all = analyse_directory(std::string(FTMR_DATA_DIR) + "/airframes");
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(FTMR_DATA_DIR) + "/airframes"))
    n += e.path().extension() == ".toml";
  CHECK(static_cast<int>(all.size()) == n);
  for (const auto& rep : all) CHECK(rep.single_failures.size() == static_cast<size_t>(rep.num_rotors));
}

TEST_CASE("report: hover check agrees with an independent 1-D interval computation", "[report]") {
  // Independent method for kernel dimension 1 (hexacopter, one failure, hover map rank 4): every
  // solution of B u = b is u(t) = u_p + t n (u_p particular solution from a QR solve, n spanning
  // ker B from a full-pivoting LU kernel); u(t) within [lo, hi] for t in the intersection of the
  // per-rotor intervals. Feasible iff max lower bound <= min upper bound.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  int feasible = 0, infeasible = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Airframe a = with_uniform_tilt(preset("hexacopter_paper.toml"), (60.0 + 60.0 * U(rng)) * M_PI / 180.0);
    for (Rotor& r : a.rotors) {
      r.command_min = 30.0 * U(rng) * U(rng);
      r.command_max = r.command_min + 20.0 + 80.0 * U(rng);
    }
    const int j = trial % 6;
    const RotorMask f = rotor_bit(j);
    const Eigen::MatrixXd B = hover_map(effectiveness(a, f, FailedColumns::kRemoved));
    const Eigen::Vector4d b(0, 0, 0, a.weight());
    const Eigen::VectorXd up = B.colPivHouseholderQr().solve(b);
    const Eigen::MatrixXd K = B.fullPivLu().kernel();
    REQUIRE(K.cols() == 1);
    const Eigen::VectorXd n = K.col(0);
    double tlo = -1e300, thi = 1e300;
    int k = 0;
    for (int i = 0; i < 6; ++i) {
      if (i == j) continue;
      const double lo = a.rotors[static_cast<size_t>(i)].command_min - up[k];
      const double hi = a.rotors[static_cast<size_t>(i)].command_max - up[k];
      if (std::abs(n[k]) < 1e-14) {
        if (lo > 1e-9 || hi < -1e-9) tlo = 1, thi = 0;  // fixed component out of range
      } else {
        const double t1 = lo / n[k], t2 = hi / n[k];
        tlo = std::max(tlo, std::min(t1, t2));
        thi = std::min(thi, std::max(t1, t2));
      }
      ++k;
    }
    const double gap = tlo - thi;  // <= 0 feasible
    if (std::abs(gap) < 1e-6) continue;  // too close to the boundary to compare statuses
    const HoverCheck h = check_hover(a, f, {});
    INFO("trial " << trial << " gap " << gap << " reason " << h.reason);
    if (gap < 0) {
      ++feasible;
      verify_hover_command(a, f, h);
    } else {
      ++infeasible;
      CHECK(h.status == HoverStatus::kNotAttainable);
    }
  }
  // The sample must exercise both outcomes for the comparison to mean anything.
  CHECK(feasible > 20);
  CHECK(infeasible > 20);
}
