// NloptSolver over NLopt's C API (nlopt.h): no exceptions cross this file, every call's result
// code is kept (include/ftmr/solvers/nlopt_solver.hpp).
#include "ftmr/solvers/nlopt_solver.hpp"

#include <nlopt.h>

#include <cstddef>
#include <utility>

namespace ftmr::solvers {
namespace {

nlopt_algorithm to_nlopt(NloptAlgorithm a) noexcept {
  switch (a) {
    case NloptAlgorithm::kLdSlsqp: return NLOPT_LD_SLSQP;
    case NloptAlgorithm::kLnCobyla: return NLOPT_LN_COBYLA;
    case NloptAlgorithm::kLnNelderMead: return NLOPT_LN_NELDERMEAD;
    case NloptAlgorithm::kGnDirectL: return NLOPT_GN_DIRECT_L;
    case NloptAlgorithm::kGMlslLds: return NLOPT_G_MLSL_LDS;
  }
  return NLOPT_LD_SLSQP;
}

}  // namespace

namespace {
struct CodeName {
  NloptCode code;
  const char* message;  ///< "NLopt: " + NLopt's name of the code
};
constexpr CodeName kNames[] = {
    {NloptCode::kFailure, "NLopt: FAILURE"},
    {NloptCode::kInvalidArgs, "NLopt: INVALID_ARGS"},
    {NloptCode::kOutOfMemory, "NLopt: OUT_OF_MEMORY"},
    {NloptCode::kRoundoffLimited, "NLopt: ROUNDOFF_LIMITED"},
    {NloptCode::kForcedStop, "NLopt: FORCED_STOP"},
    {NloptCode::kSuccess, "NLopt: SUCCESS"},
    {NloptCode::kStopvalReached, "NLopt: STOPVAL_REACHED"},
    {NloptCode::kFtolReached, "NLopt: FTOL_REACHED"},
    {NloptCode::kXtolReached, "NLopt: XTOL_REACHED"},
    {NloptCode::kMaxevalReached, "NLopt: MAXEVAL_REACHED"},
    {NloptCode::kMaxtimeReached, "NLopt: MAXTIME_REACHED"},
};
constexpr std::size_t kPrefix = sizeof("NLopt: ") - 1;
}  // namespace

const char* to_message(NloptCode code) noexcept {
  for (const CodeName& n : kNames)
    if (n.code == code) return n.message;
  return kNames[0].message;  // any other negative code: NLopt's generic failure
}

const char* to_string(NloptCode code) noexcept { return to_message(code) + kPrefix; }

void seed_nlopt(unsigned long seed) noexcept { nlopt_srand(seed); }

NloptSolver::NloptSolver(NloptAlgorithm algorithm, unsigned n) noexcept
    : opt_(n > 0 ? nlopt_create(to_nlopt(algorithm), n) : nullptr), n_(n) {
  if (!opt_) first_error_ = n > 0 ? "nlopt_create failed (out of memory)" : "nlopt_create: no variables";
}

NloptSolver::~NloptSolver() {
  if (opt_) nlopt_destroy(opt_);
}

NloptSolver::NloptSolver(NloptSolver&& other) noexcept
    : opt_(std::exchange(other.opt_, nullptr)), n_(other.n_), first_error_(other.first_error_) {}

NloptSolver& NloptSolver::operator=(NloptSolver&& other) noexcept {
  if (this != &other) {
    if (opt_) nlopt_destroy(opt_);
    opt_ = std::exchange(other.opt_, nullptr);
    n_ = other.n_;
    first_error_ = other.first_error_;
  }
  return *this;
}

void NloptSolver::record(int r, const char* what) noexcept {
  if (r < 0 && *first_error_ == '\0') first_error_ = what;
}

NloptSolver& NloptSolver::set_lower_bounds(const double* lb) noexcept {
  if (opt_) record(nlopt_set_lower_bounds(opt_, lb), "set_lower_bounds");
  return *this;
}
NloptSolver& NloptSolver::set_upper_bounds(const double* ub) noexcept {
  if (opt_) record(nlopt_set_upper_bounds(opt_, ub), "set_upper_bounds");
  return *this;
}
NloptSolver& NloptSolver::set_lower_bounds(double lb) noexcept {
  if (opt_) record(nlopt_set_lower_bounds1(opt_, lb), "set_lower_bounds");
  return *this;
}
NloptSolver& NloptSolver::set_upper_bounds(double ub) noexcept {
  if (opt_) record(nlopt_set_upper_bounds1(opt_, ub), "set_upper_bounds");
  return *this;
}
NloptSolver& NloptSolver::set_min_objective(NloptFunc f, void* data) noexcept {
  if (opt_) record(nlopt_set_min_objective(opt_, f, data), "set_min_objective");
  return *this;
}
NloptSolver& NloptSolver::set_max_objective(NloptFunc f, void* data) noexcept {
  if (opt_) record(nlopt_set_max_objective(opt_, f, data), "set_max_objective");
  return *this;
}
NloptSolver& NloptSolver::add_inequality_constraint(NloptFunc c, void* data, double tol) noexcept {
  if (opt_) record(nlopt_add_inequality_constraint(opt_, c, data, tol), "add_inequality_constraint");
  return *this;
}
NloptSolver& NloptSolver::add_inequality_constraints(unsigned m, NloptMFunc c, void* data,
                                                     const double* tol) noexcept {
  if (opt_) record(nlopt_add_inequality_mconstraint(opt_, m, c, data, tol), "add_inequality_constraints");
  return *this;
}
NloptSolver& NloptSolver::add_equality_constraints(unsigned m, NloptMFunc h, void* data,
                                                   const double* tol) noexcept {
  if (opt_) record(nlopt_add_equality_mconstraint(opt_, m, h, data, tol), "add_equality_constraints");
  return *this;
}
NloptSolver& NloptSolver::set_xtol_abs(double tol) noexcept {
  if (opt_) record(nlopt_set_xtol_abs1(opt_, tol), "set_xtol_abs");
  return *this;
}
NloptSolver& NloptSolver::set_xtol_abs(const double* tol) noexcept {
  if (opt_) record(nlopt_set_xtol_abs(opt_, tol), "set_xtol_abs");
  return *this;
}
NloptSolver& NloptSolver::set_maxeval(int max_evaluations) noexcept {
  if (opt_) record(nlopt_set_maxeval(opt_, max_evaluations), "set_maxeval");
  return *this;
}
NloptSolver& NloptSolver::set_initial_step(const double* dx) noexcept {
  if (opt_) record(nlopt_set_initial_step(opt_, dx), "set_initial_step");
  return *this;
}
NloptSolver& NloptSolver::set_initial_step(double dx) noexcept {
  if (opt_) record(nlopt_set_initial_step1(opt_, dx), "set_initial_step");
  return *this;
}
NloptSolver& NloptSolver::set_local_optimizer(const NloptSolver& local) noexcept {
  if (opt_ && local.opt_) record(nlopt_set_local_optimizer(opt_, local.opt_), "set_local_optimizer");
  else if (opt_) record(-2, "set_local_optimizer: no local solver");
  return *this;
}

NloptCode NloptSolver::optimize(double* x, double* f) noexcept {
  if (!opt_) return n_ > 0 ? NloptCode::kOutOfMemory : NloptCode::kInvalidArgs;
  if (*first_error_ != '\0') return NloptCode::kInvalidArgs;
  return static_cast<NloptCode>(nlopt_optimize(opt_, x, f));
}

void NloptSolver::force_stop() noexcept {
  if (opt_) nlopt_force_stop(opt_);
}

}  // namespace ftmr::solvers
