// NLopt back-end of the 1-D max-min solver (epigraph form, maxmin_1d.hpp).
//
// Variables z = (x, s); maximise s subject to the m inequality constraints
// c_j(z) = s - g_j(x) <= 0 (NLopt's sign convention), gradient row j = (-g_j'(x), 1).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "ftmr/optim/maxmin_1d.hpp"
#include "ftmr/solvers/nlopt_solver.hpp"
#include "ftmr/core/validation.hpp"

namespace ftmr {
namespace {

struct Context {
  const MaxMin1dProblem* problem;
  std::vector<double> g, dg;
  int objective_evaluations = 0;
  solvers::NloptSolver* solver = nullptr;
  std::string error;  ///< what the user's functions threw (the run is stopped, never unwound through NLopt)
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
  try {
    c->problem->functions(z[0], c->g.data(), grad ? c->dg.data() : nullptr, nullptr);
  } catch (const std::exception& e) {
    if (c->error.empty()) c->error = e.what();
    c->solver->force_stop();
    std::fill(result, result + m, 0.0);
    return;
  }
  for (unsigned j = 0; j < m; ++j) {
    result[j] = z[1] - c->g[j];
    if (grad) {
      grad[2 * j] = -c->dg[j];  // d c_j / dx
      grad[2 * j + 1] = 1.0;    // d c_j / ds
    }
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
  Context ctx{&problem, std::vector<double>(m), std::vector<double>(m), 0, nullptr, {}};

  const double x0 = problem.x_start ? *problem.x_start : 0.5 * (problem.lower + problem.upper);
  const double g0 = min_of_functions(problem, x0);
  const double scale = std::max(1.0, std::abs(g0));
  // s is bounded to a box around the start value so that COBYLA has a finite scale; the bound
  // is far from active (any feasible s is <= max_j g_j, and the optimum >= g0).
  const double span = 1e3 * scale;

  solvers::NloptSolver opt(slsqp ? solvers::NloptAlgorithm::kLdSlsqp : solvers::NloptAlgorithm::kLnCobyla, 2);
  ctx.solver = &opt;
  const double lb[2] = {problem.lower, g0 - span}, ub[2] = {problem.upper, g0 + span};
  opt.set_lower_bounds(lb).set_upper_bounds(ub).set_max_objective(objective, &ctx);
  // Constraint tolerance > 0: NLopt 2.7.1's SLSQP only records an iterate as its best point if
  // every c_j <= tol; with tol = 0 iterates on the active epigraph boundary (c_j = +1e-16 by
  // round-off) never count, and it returns the start point (stevengj/nlopt PR #514).
  const std::vector<double> ctol(m, 1e-3 * options.tolerance * scale);
  opt.add_inequality_constraints(static_cast<unsigned>(m), constraints, &ctx, ctol.data());
  opt.set_xtol_abs(options.tolerance);
  if (!slsqp) {
    const double w = problem.upper - problem.lower;
    const double step[2] = {0.1 * w, 0.1 * scale};
    opt.set_initial_step(step);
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
    const solvers::NloptCode res = opt.optimize(z.data(), &f);
    r.message = solvers::to_message(res);
    if (!ctx.error.empty()) {
      r.message += " (the functions threw: " + ctx.error + ")";
      r.status = SolveStatus::kFailed;
    } else if (solvers::budget_exhausted(res)) {
      r.status = SolveStatus::kMaxIterations;
    } else if (solvers::converged(res) || res == solvers::NloptCode::kRoundoffLimited) {
      // ROUNDOFF_LIMITED: z holds the last iterate; accepted below only if it is feasible
      // (s <= min g_j + tol).
      r.status = SolveStatus::kConverged;
    } else {
      if (*opt.first_error()) r.message += std::string(" (") + opt.first_error() + ")";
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
