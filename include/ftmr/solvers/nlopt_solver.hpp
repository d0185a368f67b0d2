#pragma once
// The one NLopt wrapper of ftmr: an RAII owner of an NLopt problem (C API underneath), result codes
// as an enum with one name table, no exceptions. NLopt's header stays private to this module: the
// callbacks are plain function pointers of NLopt's own signatures, so users include nothing from
// NLopt. Used by analysis (worst-case torque), optim (1-D max-min), baselines (reference governor)
// and equilibrium (hover NLPs).
//
// Sign conventions are NLopt's: inequality constraints c(x) <= tol, equality |h(x)| <= tol;
// vector-valued constraint callbacks fill result[m] and, when grad != nullptr, the m x n gradient
// row-major (grad[j * n + i] = d c_j / d x_i).

#include <string>

struct nlopt_opt_s;  // NLopt's opaque problem type (nlopt.h: typedef struct nlopt_opt_s* nlopt_opt)

namespace ftmr::solvers {

/// The NLopt algorithms ftmr uses.
enum class NloptAlgorithm {
  kLdSlsqp,       ///< LD_SLSQP: sequential quadratic programming (gradients)
  kLnCobyla,      ///< LN_COBYLA: linear approximations (derivative-free, constraints)
  kLnNelderMead,  ///< LN_NELDERMEAD: simplex (derivative-free, bounds only)
  kGnDirectL,     ///< GN_DIRECT_L: global DIRECT-L (bounds only)
  kGMlslLds,      ///< G_MLSL_LDS: multi-level single linkage, low-discrepancy starts (needs a local solver)
};

/// NLopt's return codes (nlopt.h nlopt_result), negative = failure.
enum class NloptCode {
  kFailure = -1,
  kInvalidArgs = -2,
  kOutOfMemory = -3,
  kRoundoffLimited = -4,
  kForcedStop = -5,
  kSuccess = 1,
  kStopvalReached = 2,
  kFtolReached = 3,
  kXtolReached = 4,
  kMaxevalReached = 5,
  kMaxtimeReached = 6,
};

/// NLopt's name of the code ("SUCCESS", "XTOL_REACHED", "ROUNDOFF_LIMITED", ...).
const char* to_string(NloptCode code) noexcept;
/// The same, prefixed "NLopt: " (a static string, for allocation-free status messages).
const char* to_message(NloptCode code) noexcept;
/// A stopping criterion on the iterate or the objective was met (codes 1-4).
inline bool converged(NloptCode c) noexcept { return static_cast<int>(c) >= 1 && static_cast<int>(c) <= 4; }
/// The evaluation or time budget ran out (codes 5, 6).
inline bool budget_exhausted(NloptCode c) noexcept {
  return c == NloptCode::kMaxevalReached || c == NloptCode::kMaxtimeReached;
}

/// f(x) and, when grad != nullptr, its gradient (NLopt's nlopt_func).
using NloptFunc = double (*)(unsigned n, const double* x, double* grad, void* data);
/// m constraint values c(x) and, when grad != nullptr, their m x n gradient (nlopt_mfunc).
using NloptMFunc = void (*)(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data);

/// Seeds NLopt's global random generator (used by the stochastic algorithms, e.g. MLSL).
void seed_nlopt(unsigned long seed) noexcept;

/// One NLopt problem in n variables. Move-only; destroys the NLopt object with it. A failed
/// creation (out of memory, n == 0) gives ok() == false and every call after it is a no-op
/// whose optimize() returns kOutOfMemory / kInvalidArgs. Setters return *this; NLopt's own
/// rejection of an argument is recorded and reported by optimize() as kInvalidArgs (first_error()).
class NloptSolver {
 public:
  NloptSolver(NloptAlgorithm algorithm, unsigned n) noexcept;
  ~NloptSolver();
  NloptSolver(NloptSolver&& other) noexcept;
  NloptSolver& operator=(NloptSolver&& other) noexcept;
  NloptSolver(const NloptSolver&) = delete;
  NloptSolver& operator=(const NloptSolver&) = delete;

  bool ok() const noexcept { return opt_ != nullptr; }
  unsigned dimension() const noexcept { return n_; }

  NloptSolver& set_lower_bounds(const double* lb) noexcept;
  NloptSolver& set_upper_bounds(const double* ub) noexcept;
  NloptSolver& set_lower_bounds(double lb) noexcept;  ///< the same bound on every variable
  NloptSolver& set_upper_bounds(double ub) noexcept;
  NloptSolver& set_min_objective(NloptFunc f, void* data) noexcept;
  NloptSolver& set_max_objective(NloptFunc f, void* data) noexcept;
  NloptSolver& add_inequality_constraint(NloptFunc c, void* data, double tol) noexcept;
  NloptSolver& add_inequality_constraints(unsigned m, NloptMFunc c, void* data, const double* tol) noexcept;
  NloptSolver& add_equality_constraints(unsigned m, NloptMFunc h, void* data, const double* tol) noexcept;
  NloptSolver& set_xtol_abs(double tol) noexcept;  ///< the same absolute tolerance on every variable
  NloptSolver& set_xtol_abs(const double* tol) noexcept;
  NloptSolver& set_maxeval(int max_evaluations) noexcept;
  NloptSolver& set_initial_step(const double* dx) noexcept;
  NloptSolver& set_initial_step(double dx) noexcept;
  /// The local solver of a global algorithm (MLSL); NLopt copies it, `local` may go out of scope.
  NloptSolver& set_local_optimizer(const NloptSolver& local) noexcept;

  /// Runs from x[0..n) (updated in place to NLopt's best point, also on a failure code) and
  /// stores the objective there in *f. The first setter rejection, if any, is returned instead.
  NloptCode optimize(double* x, double* f) noexcept;
  /// From inside a callback: stop the current optimize() (it returns kForcedStop).
  void force_stop() noexcept;
  /// The first setter NLopt rejected ("" if none).
  const char* first_error() const noexcept { return first_error_; }

 private:
  void record(int nlopt_result, const char* what) noexcept;
  nlopt_opt_s* opt_ = nullptr;
  unsigned n_ = 0;
  const char* first_error_ = "";
};

}  // namespace ftmr::solvers
