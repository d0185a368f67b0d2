#pragma once
// One-dimensional max-min problems solved through their smooth epigraph form.
//
//   maximise_x  min_j g_j(x)        subject to  lower <= x <= upper,   j = 1..m
//
// The objective is non-smooth where two g_j cross, so both back-ends solve the equivalent smooth
// problem in (x, s):
//
//   maximise_{x,s}  s   subject to  g_j(x) - s >= 0  (j = 1..m),  lower <= x <= upper.
//
// Ipopt (interior point) uses the exact first and second derivatives supplied by the caller;
// NLopt uses LD_SLSQP (first derivatives) or LN_COBYLA (derivative-free). Solver headers stay in
// src/optim/*.cpp; this interface is plain C++.
#include <functional>
#include <optional>
#include <string>

namespace ftmr {

/// Evaluates g_j(x) into g[0..m-1]; if dg (d2g) is non-null also dg_j/dx (d^2 g_j/dx^2).
using MaxMinFunctions = std::function<void(double x, double* g, double* dg, double* d2g)>;

struct MaxMin1dProblem {
  double lower = 0;                ///< lower bound on x (finite)
  double upper = 0;                ///< upper bound on x (finite, > lower)
  int num_functions = 0;           ///< m >= 1
  MaxMinFunctions functions;       ///< must be callable
  std::optional<double> x_start;   ///< start point; default: (lower + upper) / 2

  /// True if valid; otherwise false and "<key>: expected ..., got ..." in *why (may be null).
  bool IsValid(std::string* why) const;
};

enum class NloptMethod {
  kSlsqp,   ///< NLOPT_LD_SLSQP on the epigraph form (uses dg/dx)
  kCobyla,  ///< NLOPT_LN_COBYLA on the epigraph form (derivative-free)
};

enum class IpoptHessian {
  kExact,          ///< Hessian of the Lagrangian from d^2 g/dx^2
  kLimitedMemory,  ///< Ipopt's L-BFGS approximation (d2g not requested)
};

struct MaxMin1dOptions {
  /// Convergence tolerance: Ipopt `tol` (scaled NLP error) and NLopt absolute x tolerance
  /// (xtol_abs on both x and s). Must be in (0, 1e-2].
  double tolerance = 1e-10;
  /// Iteration limit: Ipopt `max_iter`; NLopt `maxeval` (NLopt counts function evaluations).
  /// Must be >= 1.
  int max_iterations = 500;
  NloptMethod nlopt_method = NloptMethod::kSlsqp;
  IpoptHessian ipopt_hessian = IpoptHessian::kExact;

  /// True if valid; otherwise false and "<key>: expected ..., got ..." in *why (may be null).
  bool IsValid(std::string* why) const;
};

enum class SolveStatus {
  kConverged,      ///< solver reports success (Ipopt Solve_Succeeded / Solved_To_Acceptable_Level;
                   ///< NLopt SUCCESS, XTOL/FTOL reached, or round-off limited at a feasible point)
  kMaxIterations,  ///< iteration/evaluation limit hit: x is the last iterate, not an optimum
  kFailed,         ///< any other solver outcome; see message
};

const char* to_string(SolveStatus status);

struct [[nodiscard]] MaxMin1dResult {
  SolveStatus status = SolveStatus::kFailed;
  std::string message;   ///< solver's own return code name, plus context
  std::string solver;    ///< "ipopt" or "nlopt-slsqp" / "nlopt-cobyla"
  double x = 0;          ///< solution (last iterate unless converged)
  double value = 0;      ///< min_j g_j(x) re-evaluated at x (not the epigraph variable s)
  int iterations = 0;    ///< Ipopt iterations; NLopt objective evaluations
  double time_ms = 0;    ///< wall-clock time of the solve, ms
  explicit operator bool() const { return status == SolveStatus::kConverged; }
};

/// Solves the epigraph problem with Ipopt 3.11 (MUMPS). Throws std::invalid_argument if the
/// problem or options are invalid; solver outcomes are reported in the status.
MaxMin1dResult maximise_min_ipopt(const MaxMin1dProblem& problem, const MaxMin1dOptions& options);

/// Solves the epigraph problem with NLopt (options.nlopt_method). Same contract as above.
MaxMin1dResult maximise_min_nlopt(const MaxMin1dProblem& problem, const MaxMin1dOptions& options);

/// min_j g_j(x) (helper used by both back-ends and the tests).
double min_of_functions(const MaxMin1dProblem& problem, double x);

}  // namespace ftmr
