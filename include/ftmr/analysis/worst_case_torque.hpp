#pragma once
// Worst-case torque allocation effort f (Giribet et al. Sec. III-C, Fig. 4; docs/papers.md H7).
//
// For failed rotor j, with A~_j the 3 x (n-1) torque map (per command unit):
//   g(q) = min ||u||_2  s.t.  A~_j u = q,  u >= 0                         (kTorqueOnly)
//   g(q) = min ||u||_2  s.t.  A~_j u = q,  b_z~_j u = T,  u >= 0          (kTorqueAndThrust)
//   f    = max_{||q|| <= q_max} g(q)            [command units, e.g. % PWM]
// g is convex; in the torque-only case it is positively homogeneous, so f = q_max * max over the
// unit sphere. In the thrust variant g is convex in q for fixed T, so the max lies on ||q|| = q_max.
// Inner problem: least-distance program solved exactly by Lawson-Hanson NNLS (LDP, Lawson &
// Hanson 1974 ch. 23), bounded-size Eigen, no heap allocation. Outer: NLopt global search over
// sphere coordinates (azimuth, z = cos polar) then a local refinement.
// If some q has no u >= 0 (g = +inf) the status is kUnbounded; f is then empty, never inf/NaN.
#include <cstdint>
#include <optional>
#include <string>

#include "ftmr/core/airframe.hpp"
#include "ftmr/core/eigen_types.hpp"

namespace ftmr::analysis {

/// Up to 4 rows: torque (3) or torque + f_z (4).
using AllocMap = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4, kMaxRotors>;
using AllocTarget = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4, 1>;

struct [[nodiscard]] MinNormAllocation {
  bool feasible = false;       ///< some u >= 0 reaches the target (within infeasibility_tolerance)
  std::optional<double> norm;  ///< g = ||u||_2 [command units]; empty if infeasible
  RotorVec u;                  ///< minimiser (one entry per column); empty if infeasible
};

/// g for one target: min ||u|| s.t. map u = target, u >= 0 (map r x m, r <= 4, m <= kMaxRotors).
/// infeasibility_tolerance: the LDP is declared infeasible when the NNLS residual norm (which is
/// 1 at u = 0 and 0 exactly when infeasible) is <= this; also when the target leaves range(map)
/// by more than this relative to ||target||. rank_tolerance as in PositiveKernelOptions.
/// noexcept, no heap allocation. Empty map or size mismatch -> infeasible.
MinNormAllocation min_norm_nonnegative_allocation(const AllocMap& map, const AllocTarget& target,
                                                  double infeasibility_tolerance = 1e-10,
                                                  double rank_tolerance = 1e-9) noexcept;

enum class WorstCaseVariant {
  kTorqueOnly,       ///< Fig. 4 of the paper (the default)
  kTorqueAndThrust,  ///< extension: f_z row fixed to `thrust`
};
const char* to_string(WorstCaseVariant v);

enum class GlobalMethod {
  kDirectL,  ///< NLopt GN_DIRECT_L (deterministic)
  kMlslLds,  ///< NLopt G_MLSL_LDS with the local method below (uses the seed)
};

enum class WorstCaseStatus {
  kFinite,        ///< f finite (value set)
  kUnbounded,     ///< some direction q has no u >= 0 (g = +inf): not fault tolerant for torque
  kRankDeficient, ///< the map has rank < rows (some q not reachable even with signed u)
};
const char* to_string(WorstCaseStatus s);

struct WorstCaseTorqueOptions {
  /// Torque bound [N m], default 0.01 (Example 2). Must be finite and > 0.
  double q_max = 0.01;
  WorstCaseVariant variant = WorstCaseVariant::kTorqueOnly;
  /// Vertical thrust T [N] for kTorqueAndThrust (ignored otherwise). Must be finite and > 0 then.
  double thrust = 0.0;
  GlobalMethod global_method = GlobalMethod::kDirectL;
  /// Objective evaluations for the global stage (>= 10) and the local Nelder-Mead refinement
  /// (>= 0). Defaults 300 + 150 (+ 6 axis probes); with them the tests find f within 1 % of, and
  /// never below, a 20k-point sphere sampling. Measured time per call: docs/results.md.
  int global_evaluations = 300;
  int local_evaluations = 150;
  /// Seed for NLopt's random numbers (MLSL; set with nlopt_srand, which is process-global, so do
  /// not run MLSL concurrently); every run with the same seed is identical. DIRECT-L is deterministic.
  std::uint64_t seed = 1;
  double infeasibility_tolerance = 1e-10;  ///< see min_norm_nonnegative_allocation, in [0, 1)
  double rank_tolerance = 1e-9;            ///< in (0, 1)
  bool IsValid(std::string* why) const;  ///< else false and the field in *why (core/validation.hpp)
};

struct [[nodiscard]] WorstCaseTorqueReport {
  WorstCaseStatus status = WorstCaseStatus::kRankDeficient;
  std::string message;
  WorstCaseVariant variant = WorstCaseVariant::kTorqueOnly;
  int failed_rotor = -1;           ///< 0-based, -1 = nominal
  std::optional<double> f;         ///< max_{||q||<=q_max} g(q) [command units]; empty unless kFinite
  /// Unit worst-case torque direction q_wc (kFinite), or an infeasible direction (kUnbounded).
  std::optional<Vec3> q_wc;
  RotorVec u_wc;                   ///< minimiser of g at q_max * q_wc (kFinite), healthy rotors in index order
  int evaluations = 0;             ///< g evaluations used
};

/// W = 6 x n effectiveness, failed_rotor 0-based or -1 (nominal). Throws std::invalid_argument
/// for bad options or index.
WorstCaseTorqueReport worst_case_torque(const WrenchMap& W, int failed_rotor,
                                        const WorstCaseTorqueOptions& options = {});
WorstCaseTorqueReport worst_case_torque(const Airframe& airframe, std::optional<int> failed_rotor,
                                        const WorstCaseTorqueOptions& options = {});

}  // namespace ftmr::analysis
