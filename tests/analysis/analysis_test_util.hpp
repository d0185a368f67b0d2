#pragma once
// Shared helpers of the fault-tolerance analysis tests (test_analysis).
#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>
#include <optional>
#include <string>

#include "ftmr/analysis/symmetric_hexagon.hpp"
#include "ftmr/core/airframe_io.hpp"
#include "ftmr/core/effectiveness.hpp"

namespace ftmr_test {

constexpr double kPi = 3.14159265358979323846;
inline double rad(double deg) { return deg * kPi / 180.0; }

/// Table I of Giribet et al.: l = 0.275 m, k_f = 0.0667 N/%, k_t = 0.0346 N m/%.
inline ftmr::analysis::HexagonParams table1() { return {0.275, 0.0667, 0.0346}; }

/// The shipped preset (data/airframes/hexacopter_paper.toml), vertical rotors.
inline ftmr::Airframe hexacopter_preset() {
  return ftmr::load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/hexacopter_paper.toml");
}

/// Hexacopter preset tilted to theta [rad].
inline ftmr::Airframe hexacopter(double theta) { return ftmr::with_uniform_tilt(hexacopter_preset(), theta); }

/// A slightly asymmetric hexagon (arm lengths +-3 %, arm angles off by up to 2 deg, thrust
/// coefficients +-2 %, moment ratios +-5 %, a 1 cm CoM offset in z), untilted.
inline ftmr::Airframe perturbed_hexacopter() {
  ftmr::Airframe a = hexacopter_preset();
  const double dl[6] = {0.03, -0.02, 0.01, -0.03, 0.02, 0.0};
  const double da[6] = {0.0, 2.0, -1.0, 1.5, -2.0, 0.5};
  const double dk[6] = {0.02, -0.01, 0.0, 0.015, -0.02, 0.01};
  const double dc[6] = {-0.05, 0.03, 0.0, 0.05, -0.02, 0.04};
  for (int i = 0; i < 6; ++i) {
    ftmr::Rotor& r = a.rotors[static_cast<size_t>(i)];
    const double l = 0.275 * (1 + dl[i]), al = rad(60.0 * i + da[i]);
    r.position_B = ftmr::Vec3(l * std::cos(al), l * std::sin(al), -0.01);
    r.thrust_coefficient *= 1 + dk[i];
    r.moment_ratio *= 1 + dc[i];
  }
  return a;
}

/// Torque map with column j removed (j = -1: none).
inline ftmr::TorqueMap torque_map(const ftmr::Airframe& a, int j) {
  const ftmr::RotorMask m = j >= 0 ? ftmr::rotor_bit(j) : ftmr::RotorMask{0};
  return ftmr::torque_rows(ftmr::effectiveness(a, m, ftmr::FailedColumns::kRemoved));
}

/// Independent min ||u|| s.t. A u = b, u >= 0 by enumerating supports: the optimum restricted to
/// its support S is the minimum-norm solution of A_S u_S = b with u_S >= 0 (the constraints
/// u >= 0 are inactive on S), so the best feasible candidate over all 2^m supports is optimal.
inline std::optional<double> brute_force_min_norm(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  const int m = static_cast<int>(A.cols());
  std::optional<double> best;
  for (int mask = 1; mask < (1 << m); ++mask) {
    Eigen::MatrixXd As(A.rows(), __builtin_popcount(mask));
    for (int i = 0, k = 0; i < m; ++i)
      if (mask & (1 << i)) As.col(k++) = A.col(i);
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(As);
    const Eigen::VectorXd us = cod.solve(b);
    if ((As * us - b).norm() > 1e-10 * (1 + b.norm())) continue;
    if (us.minCoeff() < -1e-12 * (1 + us.norm())) continue;
    if (!best || us.norm() < *best) best = us.norm();
  }
  return best;
}

/// Fibonacci sphere point k of N (uniform area).
inline Eigen::Vector3d fibonacci(int k, int N) {
  const double z = 1.0 - (2.0 * k + 1.0) / N, r = std::sqrt(std::max(0.0, 1 - z * z));
  const double phi = k * kPi * (3.0 - std::sqrt(5.0));
  return {r * std::cos(phi), r * std::sin(phi), z};
}

}  // namespace ftmr_test
