#pragma once
// One place for the Eigen aliases used across ftmr. Fixed sizes where sizes are fixed;
// bounded dynamic sizes (at most kMaxRotors columns) where the rotor count varies, so that
// hot paths never allocate.
#include <Eigen/Core>
#include <cstdint>

namespace ftmr {

/// Upper bound on the rotor count of any airframe ftmr handles.
inline constexpr int kMaxRotors = 12;

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;

/// Rotor command vector (one entry per rotor), bounded size: no heap allocation.
using RotorVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxRotors, 1>;
/// 6 x n wrench (effectiveness) map, bounded size.
using WrenchMap = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxRotors>;
/// 3 x n torque map, bounded size.
using TorqueMap = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxRotors>;

/// Set of rotors, bit i = rotor i (0-based). Used for failure masks.
using RotorMask = std::uint32_t;
inline constexpr RotorMask rotor_bit(int i) { return RotorMask{1} << i; }

}  // namespace ftmr
