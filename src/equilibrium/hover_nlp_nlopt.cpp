// NLopt back-end of the hover NLPs (hover_nlp.hpp): LD_SLSQP with the equality rows as one vector
// equality constraint and every finite side of the other rows as a vector inequality c <= 0
// (NLopt's sign convention: g - g_hi <= 0, g_lo - g <= 0).
#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "ftmr/equilibrium/hover_nlp.hpp"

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

const char* result_name(nlopt::result r) {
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
  try {
    nlopt::opt opt(nlopt::LD_SLSQP, n);
    opt.set_lower_bounds(std::vector<double>(nlp.x_lo().data(), nlp.x_lo().data() + n));
    opt.set_upper_bounds(std::vector<double>(nlp.x_hi().data(), nlp.x_hi().data() + n));
    opt.set_max_objective(objective_value, &ctx);
    // Tolerances > 0: NLopt 2.7.1's SLSQP records an iterate as its best point only if every
    // constraint is within its tolerance (see src/optim/maxmin_1d_nlopt.cpp).
    const double ctol = 1e-2 * settings.tolerance;
    if (nlp.num_equalities() > 0)
      opt.add_equality_mconstraint(equalities, &ctx, std::vector<double>(static_cast<size_t>(nlp.num_equalities()), ctol));
    if (!ctx.sides.empty())
      opt.add_inequality_mconstraint(inequalities, &ctx, std::vector<double>(ctx.sides.size(), ctol));
    // xtol only: an ftol test stops SLSQP on these max-min problems at points where the margin
    // stalls for one iteration while the thrusts still move (seen on the hexacopter preset).
    opt.set_xtol_abs(std::vector<double>(n, settings.tolerance));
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
      try {
        const nlopt::result res = opt.optimize(x, f);
        r.message = std::string("NLopt: ") + result_name(res);
        r.converged = res != nlopt::MAXEVAL_REACHED && res != nlopt::MAXTIME_REACHED;
      } catch (const nlopt::roundoff_limited&) {
        r.message = "NLopt: ROUNDOFF_LIMITED";
        r.converged = true;  // the caller re-checks feasibility of the returned point
      }
      if (!r.converged) break;
      double moved = 0;
      for (unsigned i = 0; i < n; ++i) moved = std::max(moved, std::abs(x[i] - before[i]));
      if (moved <= 10 * settings.tolerance) {
        if (restart > 0) r.message += " (after " + std::to_string(restart) + " restarts)";
        break;
      }
    }
    r.x = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
  } catch (const std::exception& e) {
    r.converged = false;
    r.message = std::string("NLopt: ") + e.what();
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
