// One of the two translation units of ftmr_analysis that include CGAL (exact LP solver); the
// other is attainable_set.cpp (convex hull, LP cross-checks).
#include "ftmr/analysis/fault_tolerance.hpp"

#include <CGAL/Gmpzf.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>

#include <Eigen/SVD>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "detail.hpp"
#include "ftmr/core/effectiveness.hpp"
#include "ftmr/core/validation.hpp"

namespace ftmr::analysis {
namespace {

using LP = CGAL::Quadratic_program<double>;
using ET = CGAL::Gmpzf;  // exact: every double converts exactly

}  // namespace

const char* to_string(KernelStatus s) {
  switch (s) {
    case KernelStatus::kFaultTolerant: return "fault_tolerant";
    case KernelStatus::kNoPositiveKernel: return "no_positive_kernel";
    case KernelStatus::kRankDeficient: return "rank_deficient";
    case KernelStatus::kNoKernel: return "no_kernel";
  }
  return "unknown";
}

bool PositiveKernelOptions::IsValid(std::string* why) const {
  if (!(rank_tolerance > 0 && rank_tolerance < 1))
    return InvalidBecause(why, detail::bad("rank_tolerance", "in (0, 1)", rank_tolerance));
  if (!(margin_tolerance >= 0) || !std::isfinite(margin_tolerance))
    return InvalidBecause(why, detail::bad("margin_tolerance", "finite and >= 0", margin_tolerance));
  return true;
}

PositiveKernelReport positive_kernel_test(const TorqueMap& A, const PositiveKernelOptions& o, RotorMask free_columns) {
  ValidateOrThrow(o, "PositiveKernelOptions");
  const int m = static_cast<int>(A.cols());
  if (m < 1) throw std::invalid_argument("positive_kernel_test: A: expected at least one column, got 0");
  if (!A.allFinite()) throw std::invalid_argument("positive_kernel_test: A: expected finite entries");

  PositiveKernelReport r;
  r.columns = m;
  r.column_rotor.resize(static_cast<size_t>(m));
  for (int k = 0; k < m; ++k) r.column_rotor[static_cast<size_t>(k)] = k;

  // Rank and conditioning (3 x m, singular values sorted decreasingly).
  Eigen::JacobiSVD<TorqueMap> svd(A);
  const auto& sv = svd.singularValues();
  for (int k = 0; k < sv.size() && k < 3; ++k) r.singular_values(k) = sv(k);
  const double smax = r.singular_values(0);
  for (int k = 0; k < 3; ++k)
    if (r.singular_values(k) > o.rank_tolerance * smax && r.singular_values(k) > 0) ++r.rank;
  if (r.rank == 3) r.condition_number = r.singular_values(0) / r.singular_values(2);
  const auto is_free = [&](int k) { return (free_columns & rotor_bit(k)) != 0; };
  int fixed_sign = 0;
  for (int k = 0; k < m; ++k) fixed_sign += is_free(k) ? 0 : 1;
  if (fixed_sign == 0) {  // every rotor reversible: the torques attainable are span(A)
    r.status = r.rank == 3 ? KernelStatus::kFaultTolerant : KernelStatus::kRankDeficient;
    r.message = "every column reversible (thrust of both signs): rank(A) = " + std::to_string(r.rank) +
                (r.rank == 3 ? " gives every torque" : " < 3");
    return r;
  }

  // LP: variables x = [w_0..w_{m-1}, t], all free. maximise t <=> minimise -t.
  //   rows 0..2: A w = 0;  row 3: sum w = 1;  rows 4..3+m: w_k - t >= 0 (the sum and these rows
  //   over the fixed-sign columns only; a free column's row is 0 >= 0).
  LP lp(CGAL::EQUAL, false, 0.0, false, 0.0);
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < m; ++k) lp.set_a(k, i, A(i, k));
    lp.set_b(i, 0.0);
    lp.set_r(i, CGAL::EQUAL);
  }
  for (int k = 0; k < m; ++k)
    if (!is_free(k)) lp.set_a(k, 3, 1.0);
  lp.set_b(3, 1.0);
  lp.set_r(3, CGAL::EQUAL);
  for (int k = 0; k < m; ++k) {
    if (is_free(k)) {
      lp.set_b(4 + k, 0.0);
      lp.set_r(4 + k, CGAL::LARGER);
      continue;
    }
    lp.set_a(k, 4 + k, 1.0);
    lp.set_a(m, 4 + k, -1.0);
    lp.set_b(4 + k, 0.0);
    lp.set_r(4 + k, CGAL::LARGER);
  }
  lp.set_c(m, -1.0);
  const CGAL::Quadratic_program_solution<ET> sol = CGAL::solve_linear_program(lp, ET());

  std::ostringstream msg;
  if (sol.is_infeasible()) {
    r.status = r.rank < 3 ? KernelStatus::kRankDeficient : KernelStatus::kNoKernel;
    msg << "no kernel vector with nonzero sum (LP infeasible)";
    if (r.rank < 3) msg << "; rank(A) = " << r.rank << " < 3";
    r.message = msg.str();
    return r;
  }
  if (!sol.is_optimal()) {  // cannot happen: t <= 1/m bounds the LP
    r.status = KernelStatus::kNoKernel;
    r.message = "LP not solved to optimality (unbounded?)";
    return r;
  }
  r.kernel_vector.resize(m);
  auto it = sol.variable_values_begin();
  for (int k = 0; k < m; ++k, ++it) r.kernel_vector(k) = CGAL::to_double(*it);
  const auto t_exact = -sol.objective_value();
  r.margin = CGAL::to_double(t_exact);
  const bool exact_positive = CGAL::is_positive(t_exact);

  if (r.rank < 3) {
    r.status = KernelStatus::kRankDeficient;
    msg << "rank(A) = " << r.rank << " < 3 (sigma = " << r.singular_values.transpose() << ")";
  } else if (exact_positive && *r.margin > o.margin_tolerance) {
    r.status = KernelStatus::kFaultTolerant;
    msg << "rank 3 and positive kernel vector, margin t* = " << *r.margin;
  } else {
    r.status = KernelStatus::kNoPositiveKernel;
    msg << "max_w min_i w_i = " << *r.margin << " <= margin_tolerance " << o.margin_tolerance
        << ": no strictly positive kernel vector (Theorem 1)";
  }
  r.message = msg.str();
  return r;
}

PositiveKernelReport positive_kernel_test(const Airframe& airframe, std::optional<int> failed_rotor,
                                          const PositiveKernelOptions& o) {
  detail::check_airframe(airframe, "positive_kernel_test");
  const int n = airframe.num_rotors();
  const int j = detail::checked_rotor(failed_rotor, n, "positive_kernel_test");
  const RotorMask failed = j >= 0 ? rotor_bit(j) : RotorMask{0};
  const TorqueMap A = torque_rows(effectiveness(airframe, failed, FailedColumns::kRemoved));
  PositiveKernelReport r = positive_kernel_test(A, o, reversible_columns(airframe, failed));
  r.failed_rotor = j;
  for (int i = 0, k = 0; i < n; ++i)
    if (i != j) r.column_rotor[static_cast<size_t>(k++)] = i;
  return r;
}

RotorMask reversible_columns(const Airframe& airframe, RotorMask failed) {
  RotorMask out = 0;
  for (int i = 0, k = 0; i < airframe.num_rotors(); ++i) {
    if (failed & rotor_bit(i)) continue;
    if (airframe.rotors[static_cast<size_t>(i)].command_min < 0) out |= rotor_bit(k);
    ++k;
  }
  return out;
}

FaultToleranceReport single_failure_analysis(const Airframe& airframe, const PositiveKernelOptions& o) {
  FaultToleranceReport rep;
  rep.nominal = positive_kernel_test(airframe, std::nullopt, o);
  bool all = rep.nominal.fault_tolerant();
  bool all_margins = true;
  int first_bad = -1;
  for (int j = 0; j < airframe.num_rotors(); ++j) {
    rep.single_failure.push_back(positive_kernel_test(airframe, j, o));
    const PositiveKernelReport& r = rep.single_failure.back();
    if (!r.fault_tolerant() && first_bad < 0) first_bad = j;
    all = all && r.fault_tolerant();
    if (!r.margin) all_margins = false;
  }
  rep.all_fault_tolerant = all;
  rep.worst_rotor = first_bad;
  if (all_margins) {
    size_t w = 0;
    for (size_t j = 1; j < rep.single_failure.size(); ++j)
      if (*rep.single_failure[j].margin < *rep.single_failure[w].margin) w = j;
    rep.worst_margin = rep.single_failure[w].margin;
    rep.worst_rotor = static_cast<int>(w);
  }
  return rep;
}

}  // namespace ftmr::analysis
