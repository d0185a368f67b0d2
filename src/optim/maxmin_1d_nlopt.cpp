// NLopt back-end of the 1-D max-min solver (epigraph form, maxmin_1d.hpp).
//
// Variables z = (x, s); maximise s subject to the m inequality constraints
// c_j(z) = s - g_j(x) <= 0 (NLopt's sign convention), gradient row j = (-g_j'(x), 1).
#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "ftmr/optim/maxmin_1d.hpp"
#include "ftmr/core/validation.hpp"

namespace ftmr {
namespace {

struct Context {
  const MaxMin1dProblem* problem;
  std::vector<double> g, dg;
  int objective_evaluations = 0;
};

double objective(unsigned /*n*/, const double* z, double* grad, void* data) {
  auto* c = static_cast<Context*>(data);
  ++c->objective_evaluations;
  if (grad) {
    grad[0] = 0.0;
    grad[1] = 1.0;
  }
  return z[1];
}

void constraints(unsigned m, double* result, unsigned /*n*/, const double* z, double* grad,
                 void* data) {
  auto* c = static_cast<Context*>(data);
  c->problem->functions(z[0], c->g.data(), grad ? c->dg.data() : nullptr, nullptr);
  for (unsigned j = 0; j < m; ++j) {
    result[j] = z[1] - c->g[j];
    if (grad) {
      grad[2 * j] = -c->dg[j];  // d c_j / dx
      grad[2 * j + 1] = 1.0;    // d c_j / ds
    }
  }
}

const char* nlopt_result_name(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "SUCCESS";
    case nlopt::STOPVAL_REACHED: return "STOPVAL_REACHED";
    case nlopt::FTOL_REACHED: return "FTOL_REACHED";
    case nlopt::XTOL_REACHED: return "XTOL_REACHED";
    case nlopt::MAXEVAL_REACHED: return "MAXEVAL_REACHED";
    case nlopt::MAXTIME_REACHED: return "MAXTIME_REACHED";
    default: return "FAILURE";
  }
}

}  // namespace

MaxMin1dResult maximise_min_nlopt(const MaxMin1dProblem& problem,
                                  const MaxMin1dOptions& options) {
  ValidateOrThrow(problem, "MaxMin1dProblem");
  ValidateOrThrow(options, "MaxMin1dOptions");

  const bool slsqp = options.nlopt_method == NloptMethod::kSlsqp;
  MaxMin1dResult r;
  r.solver = slsqp ? "nlopt-slsqp" : "nlopt-cobyla";
  const auto t0 = std::chrono::steady_clock::now();

  const auto m = static_cast<size_t>(problem.num_functions);
  Context ctx{&problem, std::vector<double>(m), std::vector<double>(m), 0};

  const double x0 = problem.x_start ? *problem.x_start : 0.5 * (problem.lower + problem.upper);
  const double g0 = min_of_functions(problem, x0);
  const double scale = std::max(1.0, std::abs(g0));
  // s is bounded to a box around the start value so that COBYLA has a finite scale; the bound
  // is far from active (any feasible s is <= max_j g_j, and the optimum >= g0).
  const double span = 1e3 * scale;

  nlopt::opt opt(slsqp ? nlopt::LD_SLSQP : nlopt::LN_COBYLA, 2);
  opt.set_lower_bounds(std::vector<double>{problem.lower, g0 - span});
  opt.set_upper_bounds(std::vector<double>{problem.upper, g0 + span});
  opt.set_max_objective(objective, &ctx);
  // Constraint tolerance > 0: NLopt 2.7.1's SLSQP only records an iterate as its best point if
  // every c_j <= tol; with tol = 0 iterates on the active epigraph boundary (c_j = +1e-16 by
  // round-off) never count, and it returns the start point (stevengj/nlopt PR #514).
  opt.add_inequality_mconstraint(constraints, &ctx,
                                 std::vector<double>(m, 1e-3 * options.tolerance * scale));
  opt.set_xtol_abs(std::vector<double>{options.tolerance, options.tolerance});
  if (!slsqp) {
    const double w = problem.upper - problem.lower;
    opt.set_initial_step(std::vector<double>{0.1 * w, 0.1 * scale});
  }

  // The same release can also stop on xtol at an infeasible iterate and hand back the last
  // feasible one; restarting from the returned point (s re-anchored on the epigraph boundary)
  // until x moves by less than the tolerance removes that early exit.
  constexpr int kMaxRestarts = 20;
  std::vector<double> z{x0, g0};
  r.status = SolveStatus::kFailed;
  for (int restart = 0; restart < kMaxRestarts; ++restart) {
    const int budget = options.max_iterations - ctx.objective_evaluations;
    if (budget <= 0) {
      r.status = SolveStatus::kMaxIterations;
      r.message = "NLopt: MAXEVAL_REACHED";
      break;
    }
    opt.set_maxeval(budget);
    const double x_before = z[0];
    z[1] = min_of_functions(problem, z[0]);
    double f = 0.0;
    try {
      const nlopt::result res = opt.optimize(z, f);
      r.message = std::string("NLopt: ") + nlopt_result_name(res);
      r.status = (res == nlopt::MAXEVAL_REACHED || res == nlopt::MAXTIME_REACHED)
                     ? SolveStatus::kMaxIterations
                     : SolveStatus::kConverged;
    } catch (const nlopt::roundoff_limited&) {
      // z holds the last iterate; accepted below only if it is feasible (s <= min g_j + tol).
      r.message = "NLopt: ROUNDOFF_LIMITED";
      r.status = SolveStatus::kConverged;
    } catch (const std::exception& e) {
      r.message = std::string("NLopt: ") + e.what();
      r.status = SolveStatus::kFailed;
    }
    if (r.status != SolveStatus::kConverged) break;
    if (std::abs(z[0] - x_before) <= options.tolerance) {
      if (restart > 0) r.message += " (after " + std::to_string(restart) + " restarts)";
      break;
    }
  }
  r.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                  .count();
  r.iterations = ctx.objective_evaluations;
  r.x = std::clamp(z[0], problem.lower, problem.upper);
  r.value = min_of_functions(problem, r.x);
  if (!std::isfinite(r.value)) {
    r.status = SolveStatus::kFailed;
    r.value = 0.0;
    r.message += " (objective not finite at the final iterate)";
  } else if (r.status == SolveStatus::kConverged &&
             z[1] > r.value + 1e3 * options.tolerance * std::max(1.0, std::abs(r.value))) {
    r.status = SolveStatus::kFailed;
    r.message += " (final epigraph point infeasible: s > min_j g_j(x))";
  }
  return r;
}

}  // namespace ftmr
