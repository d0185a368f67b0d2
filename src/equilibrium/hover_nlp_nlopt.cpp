// NLopt back-end of the hover NLPs (hover_nlp.hpp): LD_SLSQP with the equality rows as one vector
// equality constraint and every finite side of the other rows as a vector inequality c <= 0
// (NLopt's sign convention: g - g_hi <= 0, g_lo - g <= 0).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "ftmr/equilibrium/hover_nlp.hpp"
#include "ftmr/solvers/nlopt_solver.hpp"

namespace ftmr::equilibrium {
namespace {

struct Side {
  int row;
  double sign;   ///< +1: g - bound <= 0 (upper); -1: bound - g <= 0 (lower)
  double bound;
};

struct Context {
  const HoverNlp* nlp;
  std::vector<Side> sides;
  Eigen::VectorXd g;
  Eigen::MatrixXd J;
  int evaluations = 0;
};

/// maximise x[objective_index]; gradient e_objective.
double objective_value(unsigned n, const double* x, double* grad, void* data) {
  auto* c = static_cast<Context*>(data);
  ++c->evaluations;
  if (grad) {
    std::fill(grad, grad + n, 0.0);
    grad[c->nlp->objective_index()] = 1.0;
  }
  return x[c->nlp->objective_index()];
}

void equalities(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  auto* c = static_cast<Context*>(data);
  const Eigen::Map<const Eigen::VectorXd> xv(x, n);
  c->nlp->constraints(xv, c->g);
  for (unsigned j = 0; j < m; ++j) result[j] = c->g[j] - c->nlp->g_lo()[j];
  if (grad) {
    c->nlp->jacobian(xv, c->J);
    for (unsigned j = 0; j < m; ++j)
      for (unsigned i = 0; i < n; ++i) grad[j * n + i] = c->J(j, i);
  }
}

void inequalities(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  auto* c = static_cast<Context*>(data);
  const Eigen::Map<const Eigen::VectorXd> xv(x, n);
  c->nlp->constraints(xv, c->g);
  if (grad) c->nlp->jacobian(xv, c->J);
  for (unsigned k = 0; k < m; ++k) {
    const Side& s = c->sides[k];
    result[k] = s.sign * (c->g[s.row] - s.bound);
    if (grad)
      for (unsigned i = 0; i < n; ++i) grad[k * n + i] = s.sign * c->J(s.row, i);
  }
}

}  // namespace

NlpRun solve_with_nlopt(const HoverNlp& nlp, const Eigen::VectorXd& x0, const NlpSettings& settings) {
  NlpRun r;
  r.x = x0;
  const auto t0 = std::chrono::steady_clock::now();
  const unsigned n = static_cast<unsigned>(nlp.num_variables());
  Context ctx{&nlp, {}, {}, {}, 0};
  for (int j = nlp.num_equalities(); j < nlp.num_constraints(); ++j) {
    if (nlp.g_hi()[j] < HoverNlp::kInfinity) ctx.sides.push_back({j, +1.0, nlp.g_hi()[j]});
    if (nlp.g_lo()[j] > -HoverNlp::kInfinity) ctx.sides.push_back({j, -1.0, nlp.g_lo()[j]});
  }
  {
    solvers::NloptSolver opt(solvers::NloptAlgorithm::kLdSlsqp, n);
    opt.set_lower_bounds(nlp.x_lo().data()).set_upper_bounds(nlp.x_hi().data());
    opt.set_max_objective(objective_value, &ctx);
    // Tolerances > 0: NLopt 2.7.1's SLSQP records an iterate as its best point only if every
    // constraint is within its tolerance (see src/optim/maxmin_1d_nlopt.cpp).
    const double ctol = 1e-2 * settings.tolerance;
    const std::vector<double> eq_tol(static_cast<size_t>(nlp.num_equalities()), ctol),
        in_tol(ctx.sides.size(), ctol);
    if (nlp.num_equalities() > 0)
      opt.add_equality_constraints(static_cast<unsigned>(nlp.num_equalities()), equalities, &ctx, eq_tol.data());
    if (!ctx.sides.empty())
      opt.add_inequality_constraints(static_cast<unsigned>(ctx.sides.size()), inequalities, &ctx, in_tol.data());
    // xtol only: an ftol test stops SLSQP on these max-min problems at points where the margin
    // stalls for one iteration while the thrusts still move (seen on the hexacopter preset).
    opt.set_xtol_abs(settings.tolerance);
    std::vector<double> x(x0.data(), x0.data() + n);
    for (unsigned i = 0; i < n; ++i) x[i] = std::clamp(x[i], nlp.x_lo()[i], nlp.x_hi()[i]);
    // Restart from the returned point while it still moves (NLopt 2.7.1 SLSQP can stop early on
    // xtol at an infeasible iterate and hand back the last feasible one).
    constexpr int kMaxRestarts = 10;
    for (int restart = 0; restart <= kMaxRestarts; ++restart) {
      const int budget = settings.max_iterations - ctx.evaluations;
      if (budget <= 0) {
        r.message = "NLopt: MAXEVAL_REACHED";
        r.converged = false;
        break;
      }
      opt.set_maxeval(budget);
      const std::vector<double> before = x;
      double f = 0;
      const solvers::NloptCode res = opt.optimize(x.data(), &f);
      r.message = solvers::to_message(res);
      // ROUNDOFF_LIMITED: the caller re-checks feasibility of the returned point.
      r.converged = solvers::converged(res) || res == solvers::NloptCode::kRoundoffLimited;
      if (!r.converged && *opt.first_error()) r.message += std::string(" (") + opt.first_error() + ")";
      if (!r.converged) break;
      double moved = 0;
      for (unsigned i = 0; i < n; ++i) moved = std::max(moved, std::abs(x[i] - before[i]));
      if (moved <= 10 * settings.tolerance) {
        if (restart > 0) r.message += " (after " + std::to_string(restart) + " restarts)";
        break;
      }
    }
    r.x = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
  }
  r.iterations = ctx.evaluations;
  r.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (!r.x.allFinite()) {
    r.x = x0;
    r.converged = false;
  }
  return r;
}

}  // namespace ftmr::equilibrium
