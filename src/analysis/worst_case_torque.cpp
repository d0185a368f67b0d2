// Worst-case torque effort f (Fig. 4). The only translation unit that includes NLopt.
#include "ftmr/analysis/worst_case_torque.hpp"


#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "detail.hpp"
#include "ftmr/core/effectiveness.hpp"
#include "ftmr/core/constants.hpp"
#include "ftmr/solvers/nlopt_solver.hpp"
#include "ftmr/core/validation.hpp"

namespace ftmr::analysis {
namespace {

constexpr int kMaxE = kMaxRotors + 1;
using EMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxE, kMaxRotors>;
using EVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxE, 1>;
using ZMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxRotors, kMaxRotors>;
using PinvMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxRotors, 4>;
using SquareMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxRotors, kMaxRotors>;

/// Lawson-Hanson NNLS: x = argmin ||E x - f||, x >= 0 (Lawson & Hanson 1974, Alg. 23.10).
/// Returns the residual norm ||E x - f||. Bounded sizes: no heap allocation.
double nnls(const EMat& E, const EVec& f, RotorVec& x) noexcept {
  const int M = static_cast<int>(E.rows()), N = static_cast<int>(E.cols());
  x.setZero(N);
  bool passive[kMaxRotors] = {};
  bool excluded[kMaxRotors] = {};
  const double tol = 1e-13 * (E.cwiseAbs().sum() + 1.0) * (f.norm() + 1.0);
  EVec resid = f;
  RotorVec w = E.transpose() * resid;
  RotorVec z(N);
  EMat Ep(M, N);
  for (int outer = 0; outer < 3 * N + 3; ++outer) {
    int t = -1;
    double wt = tol;
    for (int j = 0; j < N; ++j)
      if (!passive[j] && !excluded[j] && w(j) > wt) { wt = w(j); t = j; }
    if (t < 0) break;
    passive[t] = true;
    for (int inner = 0; inner < 3 * N + 3; ++inner) {
      // z_P = least squares on the passive columns, z = 0 elsewhere.
      int np = 0;
      int idx[kMaxRotors];
      for (int j = 0; j < N; ++j)
        if (passive[j]) { Ep.col(np) = E.col(j); idx[np++] = j; }
      Eigen::ColPivHouseholderQR<EMat> qr(Ep.leftCols(np));
      const EVec zp = qr.solve(f);
      z.setZero();
      bool all_pos = true;
      for (int k = 0; k < np; ++k) {
        z(idx[k]) = zp(k);
        if (!(zp(k) > 0)) all_pos = false;
      }
      if (all_pos) { x = z; break; }
      double alpha = 1.0;
      for (int k = 0; k < np; ++k) {
        const int j = idx[k];
        if (!(z(j) > 0)) {
          const double d = x(j) - z(j);
          if (d > 0) alpha = std::min(alpha, x(j) / d);
        }
      }
      x += alpha * (z - x);
      bool removed_any = false;
      for (int k = 0; k < np; ++k) {
        const int j = idx[k];
        if (!(x(j) > 1e-15) ) { passive[j] = false; x(j) = 0.0; removed_any = true; }
      }
      if (!removed_any) break;  // numerical safeguard
    }
    // Safeguard against cycling: the entering column left the passive set at once.
    if (!passive[t]) excluded[t] = true;
    else for (int j = 0; j < N; ++j) excluded[j] = false;
    resid = f - E * x;
    w = E.transpose() * resid;
  }
  return (E * x - f).norm();
}

/// Precomputed pieces of min ||u|| s.t. A u = b, u >= 0 for a fixed A (r x m, r <= 4):
/// u = A+ b + Z y with Z an orthonormal basis of N(A) and ||u||^2 = ||A+ b||^2 + ||y||^2, so
/// the problem is the least-distance program  min ||y||  s.t.  Z y >= -A+ b.
struct MinNormSolver {
  int rows = 0, m = 0, rank = 0, k = 0;
  AllocMap A;
  PinvMat pinv;  // m x rows
  ZMat Z;        // m x k
  double infeas_tol = 1e-10;

  MinNormSolver(const AllocMap& map, double infeasibility_tolerance, double rank_tol) noexcept
      : rows(static_cast<int>(map.rows())), m(static_cast<int>(map.cols())), A(map), infeas_tol(infeasibility_tolerance) {
    // Full SVD of A^T (m x rows): A^T = U S V^T, so A = V S U^T; N(A) = span of U's last m - rank columns.
    SquareMat At = map.transpose();
    Eigen::JacobiSVD<SquareMat> svd(At, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const auto& sv = svd.singularValues();
    const double smax = sv.size() ? sv(0) : 0.0;
    pinv = PinvMat::Zero(m, rows);
    for (int i = 0; i < sv.size(); ++i) {
      if (!(sv(i) > rank_tol * smax) || !(sv(i) > 0)) continue;
      ++rank;
      pinv.noalias() += (svd.matrixU().col(i) / sv(i)) * svd.matrixV().col(i).transpose();
    }
    k = m - rank;
    Z = svd.matrixU().rightCols(k);
  }

  MinNormAllocation solve(const AllocTarget& b) const noexcept {
    MinNormAllocation out;
    const RotorVec up = pinv * b;
    const double bn = b.norm();
    if ((A * up - b).norm() > infeas_tol * std::max(bn, 1e-300) && bn > 0) return out;  // b not in range(A)
    const double hn = up.norm();
    if (!(hn > 0)) {  // b = 0: u = 0
      out.feasible = true;
      out.norm = 0.0;
      out.u = RotorVec::Zero(m);
      return out;
    }
    RotorVec u = up;
    if (k == 0) {
      if (up.minCoeff() < -infeas_tol * hn) return out;
    } else {
      // LDP (Lawson-Hanson ch. 23): E = [Z^T; h^T] with h = -up/||up||, f = e_{k+1};
      // NNLS residual r = E x - f; infeasible iff r = 0; else ybar = -r_{1..k} / r_{k+1}.
      EMat E(k + 1, m);
      E.topRows(k) = Z.transpose();
      E.row(k) = -up.transpose() / hn;
      EVec f = EVec::Zero(k + 1);
      f(k) = 1.0;
      RotorVec x;
      nnls(E, f, x);
      const EVec r = E * x - f;
      if (!(r.norm() > infeas_tol) || !(std::abs(r(k)) > 0)) return out;
      const EVec ybar = -r.head(k) / r(k);
      u.noalias() += Z * (hn * ybar);
      if (u.minCoeff() < -1e-7 * u.cwiseAbs().maxCoeff()) return out;  // numerically lost
    }
    u = u.cwiseMax(0.0);
    out.feasible = true;
    out.norm = u.norm();
    out.u = u;
    return out;
  }
};

struct Objective {
  const MinNormSolver* solver = nullptr;
  WorstCaseVariant variant = WorstCaseVariant::kTorqueOnly;
  double q_max = 1.0, thrust = 0.0;
  int evaluations = 0;
  bool infeasible = false;
  Vec3 infeasible_dir = Vec3::Zero();
  double best = -1.0;
  Vec3 best_dir = Vec3::Zero();
  solvers::NloptSolver* current = nullptr;

  static Vec3 direction(const double* x) {
    const double z = std::clamp(x[1], -1.0, 1.0), rho = std::sqrt(std::max(0.0, 1.0 - z * z));
    return Vec3(rho * std::cos(x[0]), rho * std::sin(x[0]), z);
  }
  /// g at the unit direction s: torque-only g(s) (f = q_max * max g), thrust variant g(q_max s, T).
  double eval(const Vec3& s) {
    ++evaluations;
    AllocTarget b(solver->rows);
    if (variant == WorstCaseVariant::kTorqueOnly) {
      b = s;
    } else {
      b.head<3>() = q_max * s;
      b(3) = thrust;
    }
    const MinNormAllocation a = solver->solve(b);
    if (!a.feasible) {
      if (!infeasible) infeasible_dir = s;
      infeasible = true;
      if (current) current->force_stop();
      return 0.0;
    }
    if (*a.norm > best) { best = *a.norm; best_dir = s; }
    return *a.norm;
  }
  static double callback(unsigned, const double* x, double*, void* data) {
    auto* self = static_cast<Objective*>(data);
    return self->eval(direction(x));
  }
};

void run(solvers::NloptAlgorithm alg, Objective& obj, double* x, const double* lb, const double* ub, int maxeval,
         const double* step, solvers::NloptAlgorithm local_alg, int local_maxeval) {
  solvers::NloptSolver opt(alg, 2);
  opt.set_lower_bounds(lb).set_upper_bounds(ub).set_max_objective(&Objective::callback, &obj);
  opt.set_maxeval(maxeval).set_xtol_abs(1e-10);
  if (step) opt.set_initial_step(step);
  if (alg == solvers::NloptAlgorithm::kGMlslLds) {
    solvers::NloptSolver local(local_alg, 2);
    local.set_maxeval(local_maxeval).set_xtol_abs(1e-9);
    opt.set_local_optimizer(local);  // NLopt keeps a copy
  }
  obj.current = &opt;
  double val = 0.0;
  (void)opt.optimize(x, &val);  // result codes: stop criteria; infeasibility via obj.infeasible
  obj.current = nullptr;
}

}  // namespace

MinNormAllocation min_norm_nonnegative_allocation(const AllocMap& map, const AllocTarget& target,
                                                  double infeasibility_tolerance, double rank_tolerance) noexcept {
  if (map.cols() < 1 || map.rows() < 1 || map.rows() != target.rows() || !map.allFinite() || !target.allFinite())
    return {};
  const MinNormSolver s(map, infeasibility_tolerance, rank_tolerance);
  return s.solve(target);
}

const char* to_string(WorstCaseVariant v) {
  return v == WorstCaseVariant::kTorqueOnly ? "torque_only" : "torque_and_thrust";
}

const char* to_string(WorstCaseStatus s) {
  switch (s) {
    case WorstCaseStatus::kFinite: return "finite";
    case WorstCaseStatus::kUnbounded: return "unbounded";
    case WorstCaseStatus::kRankDeficient: return "rank_deficient";
  }
  return "unknown";
}

bool WorstCaseTorqueOptions::IsValid(std::string* why) const {
  if (!std::isfinite(q_max) || !(q_max > 0)) return InvalidBecause(why, detail::bad("q_max", "finite and > 0 [N m]", q_max));
  if (variant == WorstCaseVariant::kTorqueAndThrust && (!std::isfinite(thrust) || !(thrust > 0)))
    return InvalidBecause(why, detail::bad("thrust", "finite and > 0 [N] for the torque_and_thrust variant", thrust));
  if (global_evaluations < 10) return InvalidBecause(why, detail::bad("global_evaluations", ">= 10", global_evaluations));
  if (local_evaluations < 0) return InvalidBecause(why, detail::bad("local_evaluations", ">= 0", local_evaluations));
  if (!(infeasibility_tolerance >= 0 && infeasibility_tolerance < 1))
    return InvalidBecause(why, detail::bad("infeasibility_tolerance", "in [0, 1)", infeasibility_tolerance));
  if (!(rank_tolerance > 0 && rank_tolerance < 1))
    return InvalidBecause(why, detail::bad("rank_tolerance", "in (0, 1)", rank_tolerance));
  return true;
}

WorstCaseTorqueReport worst_case_torque(const WrenchMap& W, int failed_rotor, const WorstCaseTorqueOptions& o) {
  ValidateOrThrow(o, "WorstCaseTorqueOptions");
  const int n = static_cast<int>(W.cols());
  if (n < 1) throw std::invalid_argument("worst_case_torque: W: expected at least one column, got 0");
  if (failed_rotor < -1 || failed_rotor >= n)
    throw std::invalid_argument(detail::bad("worst_case_torque: failed_rotor", "-1 (none) or 0 <= index < n", failed_rotor));
  if (!W.allFinite()) throw std::invalid_argument("worst_case_torque: W: expected finite entries");

  WorstCaseTorqueReport rep;
  rep.variant = o.variant;
  rep.failed_rotor = failed_rotor;
  const int rows = o.variant == WorstCaseVariant::kTorqueOnly ? 3 : 4;
  const int m = failed_rotor >= 0 ? n - 1 : n;
  AllocMap map(rows, m);
  for (int i = 0, c = 0; i < n; ++i) {
    if (i == failed_rotor) continue;
    map.col(c).head<3>() = W.col(i).head<3>();
    if (rows == 4) map(3, c) = W(5, i);
    ++c;
  }
  const MinNormSolver solver(map, o.infeasibility_tolerance, o.rank_tolerance);
  std::ostringstream msg;
  if (solver.rank < rows) {
    rep.status = WorstCaseStatus::kRankDeficient;
    msg << "rank of the " << rows << " x " << m << " map is " << solver.rank << " < " << rows;
    rep.message = msg.str();
    return rep;
  }

  Objective obj;
  obj.solver = &solver;
  obj.variant = o.variant;
  obj.q_max = o.q_max;
  obj.thrust = o.thrust;
  // Torque only: a convex cone containing +-e_x, +-e_y, +-e_z is R^3, so these six directions
  // decide (up to the tolerance) whether g is finite everywhere (Theorem 1).
  for (int a = 0; a < 3 && !obj.infeasible; ++a)
    for (double sg : {1.0, -1.0}) {
      if (obj.infeasible) break;
      obj.eval(sg * Vec3::Unit(a));
    }
  if (!obj.infeasible) {
    const double lb[2] = {-kPi, -1.0}, ub[2] = {kPi, 1.0};
    double x[2] = {0.1, 0.05};
    solvers::seed_nlopt(static_cast<unsigned long>(o.seed));
    if (o.global_method == GlobalMethod::kDirectL) {
      run(solvers::NloptAlgorithm::kGnDirectL, obj, x, lb, ub, o.global_evaluations, nullptr,
          solvers::NloptAlgorithm::kLnNelderMead, 0);
    } else {
      run(solvers::NloptAlgorithm::kGMlslLds, obj, x, lb, ub, o.global_evaluations, nullptr,
          solvers::NloptAlgorithm::kLnNelderMead,
          std::max(20, o.local_evaluations / 4));
    }
    if (!obj.infeasible && o.local_evaluations > 0) {
      // Local refinement from the best direction found (Nelder-Mead copes with the kinks of g).
      const Vec3 d = obj.best_dir;
      double xl[2] = {std::atan2(d.y(), d.x()), std::clamp(d.z(), -1.0, 1.0)};
      const double llb[2] = {-3 * kPi, -1.0}, lub[2] = {3 * kPi, 1.0}, step[2] = {0.05, 0.05};
      run(solvers::NloptAlgorithm::kLnNelderMead, obj, xl, llb, lub, o.local_evaluations, step,
          solvers::NloptAlgorithm::kLnNelderMead, 0);
    }
  }
  rep.evaluations = obj.evaluations;
  if (obj.infeasible) {
    rep.status = WorstCaseStatus::kUnbounded;
    rep.q_wc = obj.infeasible_dir;
    msg << "no u >= 0 allocates the torque direction q = [" << obj.infeasible_dir.transpose()
        << "] (" << to_string(o.variant) << "): f = +inf";
    rep.message = msg.str();
    return rep;
  }
  rep.status = WorstCaseStatus::kFinite;
  rep.q_wc = obj.best_dir;
  AllocTarget b(rows);
  if (rows == 3) b = o.q_max * obj.best_dir;
  else { b.head<3>() = o.q_max * obj.best_dir; b(3) = o.thrust; }
  const MinNormAllocation a = solver.solve(b);
  rep.u_wc = a.u;
  rep.f = o.variant == WorstCaseVariant::kTorqueOnly ? o.q_max * obj.best : obj.best;
  msg << "f = " << *rep.f << " (" << to_string(o.variant) << ", " << obj.evaluations << " evaluations)";
  rep.message = msg.str();
  return rep;
}

WorstCaseTorqueReport worst_case_torque(const Airframe& airframe, std::optional<int> failed_rotor,
                                        const WorstCaseTorqueOptions& o) {
  detail::check_airframe(airframe, "worst_case_torque");
  const int j = detail::checked_rotor(failed_rotor, airframe.num_rotors(), "worst_case_torque");
  return worst_case_torque(effectiveness(airframe), j, o);
}

}  // namespace ftmr::analysis
