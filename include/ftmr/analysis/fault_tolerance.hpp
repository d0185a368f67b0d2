#pragma once
// Positive-kernel fault-tolerance test (Giribet et al., Theorems 1-2).
//
// A torque map A (3 x m, per command unit, columns = healthy rotors) can produce every torque
// q in R^3 with commands u >= 0 iff rank(A) = 3 and some w > 0 lies in N(A) (Theorem 1).
// After the failure of rotor j the same test is applied to A~_j, A with column j removed
// (Theorem 2). We decide it with the linear program
//     maximise t   s.t.   A w = 0,   sum(w) = 1,   w_i >= t  (i = 1..m),
// solved in exact arithmetic (CGAL, double input converted exactly). t* is dimensionless and
// invariant to a scaling of A; the test passes iff rank(A) = 3 and t* > margin_tolerance.
// t* <= 1/m always. The LP is infeasible iff no kernel vector has a nonzero sum.
// Reversible rotors (command_min < 0, thrust of both signs): their weights w_i are free (no
// w_i >= t, not in the sum), since cone{a_i : i fixed-sign} + span{a_j : j reversible} = R^3 iff
// rank(A) = 3 and some kernel vector is positive on the fixed-sign columns (split u_j = u_j+ - u_j-
// and apply Theorem 1 to [A_fixed, A_rev, -A_rev]). With every column reversible the rank decides.
#include <optional>
#include <string>
#include <vector>

#include "ftmr/core/airframe.hpp"
#include "ftmr/core/eigen_types.hpp"

namespace ftmr::analysis {

enum class KernelStatus {
  kFaultTolerant,     ///< rank 3 and t* > margin_tolerance
  kNoPositiveKernel,  ///< rank 3 but t* <= margin_tolerance (some torque direction needs u_i < 0)
  kRankDeficient,     ///< rank(A) < 3: some torque direction cannot be produced at all
  kNoKernel,          ///< LP infeasible: no w in N(A) with sum(w) = 1 (e.g. m = 3 and rank 3)
};
const char* to_string(KernelStatus s);

struct PositiveKernelOptions {
  /// Singular value sigma_i counts toward the rank iff sigma_i > rank_tolerance * sigma_max.
  /// Default 1e-9. Must be in (0, 1).
  double rank_tolerance = 1e-9;
  /// Required margin: fault tolerant iff t* > margin_tolerance (dimensionless, t* <= 1/m).
  /// Default 1e-9 (cos(pi/2) = 6e-17 in double: the vertical rotor must fail). Must be >= 0.
  double margin_tolerance = 1e-9;
  /// true if the conditions above hold; else false and "<field>: expected ..., got ..." in *why
  /// (core/validation.hpp).
  bool IsValid(std::string* why) const;
};

/// Result of one positive-kernel test.
struct [[nodiscard]] PositiveKernelReport {
  KernelStatus status = KernelStatus::kNoKernel;
  std::string message;
  int failed_rotor = -1;        ///< 0-based rotor index, -1 = nominal (no failure) or raw matrix
  int columns = 0;              ///< m, number of columns tested
  int rank = 0;                 ///< numerical rank of A (see rank_tolerance)
  Vec3 singular_values = Vec3::Zero();     ///< sigma_1 >= sigma_2 >= sigma_3 of A (zeros pad m < 3)
  std::optional<double> condition_number;  ///< sigma_1 / sigma_3; empty if rank < 3
  std::optional<double> margin;            ///< t* of the LP; empty if the LP is infeasible (kNoKernel) or every column is free
  /// Optimal w of the LP (sum 1, A w = 0 exactly in rational arithmetic, rounded to double),
  /// one entry per tested column, i.e. per healthy rotor in index order. Empty if kNoKernel.
  RotorVec kernel_vector;
  /// Rotor index of each tested column (healthy rotors in index order; 0..m-1 for a raw matrix).
  std::vector<int> column_rotor;

  bool fault_tolerant() const { return status == KernelStatus::kFaultTolerant; }
};

/// Test a raw 3 x m torque map (m >= 1); bit k of `free_columns`: column k is a reversible rotor
/// (its weight free, see above). Throws std::invalid_argument if A is empty or not finite.
PositiveKernelReport positive_kernel_test(const TorqueMap& A, const PositiveKernelOptions& options = {},
                                          RotorMask free_columns = 0);

/// Bit k set where the k-th healthy rotor (index order, `failed` removed) is reversible
/// (command_min < 0): the free_columns of the airframe's torque map.
RotorMask reversible_columns(const Airframe& airframe, RotorMask failed);

/// Test the airframe's torque map after the failure of `failed_rotor` (0-based; std::nullopt =
/// nominal, no failure); reversible rotors counted in both directions (reversible_columns). Throws std::invalid_argument if the airframe is invalid or the index is
/// outside [0, n).
PositiveKernelReport positive_kernel_test(const Airframe& airframe, std::optional<int> failed_rotor,
                                          const PositiveKernelOptions& options = {});

/// Nominal case and every single failure in turn.
struct [[nodiscard]] FaultToleranceReport {
  PositiveKernelReport nominal;
  std::vector<PositiveKernelReport> single_failure;  ///< index j = failure of rotor j
  bool all_fault_tolerant = false;                   ///< nominal and every single failure pass
  std::optional<double> worst_margin;                ///< min t* over single failures (empty if any LP infeasible)
  int worst_rotor = -1;                              ///< failed rotor attaining worst_margin (or first non-tolerant)
};
FaultToleranceReport single_failure_analysis(const Airframe& airframe,
                                             const PositiveKernelOptions& options = {});

}  // namespace ftmr::analysis
