// NloptSolver (include/ftmr/solvers/nlopt_solver.hpp): problems with hand-derived optima, every
// result code through the name table, rejected arguments and forced stops as codes, never throws.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <string>
#include <utility>

#include "ftmr/solvers/nlopt_solver.hpp"

using ftmr::solvers::NloptAlgorithm;
using ftmr::solvers::NloptCode;
using ftmr::solvers::NloptSolver;

namespace {

/// f(x) = (x0 - 1)^2 + 2 (x1 + 0.5)^2: minimum 0 at (1, -0.5) (by inspection).
double bowl(unsigned, const double* x, double* g, void* data) {
  ++*static_cast<int*>(data);
  if (g) {
    g[0] = 2 * (x[0] - 1);
    g[1] = 4 * (x[1] + 0.5);
  }
  return (x[0] - 1) * (x[0] - 1) + 2 * (x[1] + 0.5) * (x[1] + 0.5);
}

/// f(x) = x0^2 + x1^2.
double norm2(unsigned, const double* x, double* g, void*) {
  if (g) {
    g[0] = 2 * x[0];
    g[1] = 2 * x[1];
  }
  return x[0] * x[0] + x[1] * x[1];
}

/// c(x) = 1 - x0 - x1 <= 0 (i.e. x0 + x1 >= 1). With norm2: Lagrange, 2 x = lambda (1, 1) and
/// x0 + x1 = 1 give x = (1/2, 1/2), f = 1/2.
double half_plane(unsigned, const double* x, double* g, void*) {
  if (g) g[0] = g[1] = -1;
  return 1 - x[0] - x[1];
}

/// h(x) = x0 - 2 x1 = 0 as a vector (m = 1) equality. With norm2 and x0 + x1 >= 1:
/// x = (2/3, 1/3), f = 5/9 (substitute x0 = 2 x1 into x0 + x1 = 1).
void line(unsigned m, double* r, unsigned n, const double* x, double* g, void*) {
  CHECK(m == 1);  // CHECK, not REQUIRE: nothing may throw through NLopt's C code
  CHECK(n == 2);
  r[0] = x[0] - 2 * x[1];
  if (g) {
    g[0] = 1;
    g[1] = -2;
  }
}

double stop_at_once(unsigned, const double* x, double*, void* data) {
  static_cast<NloptSolver*>(data)->force_stop();
  return x[0];
}

}  // namespace

TEST_CASE("NloptSolver: unconstrained bowl, gradient and derivative-free", "[solvers]") {
  for (NloptAlgorithm alg : {NloptAlgorithm::kLdSlsqp, NloptAlgorithm::kLnNelderMead, NloptAlgorithm::kLnCobyla}) {
    int evals = 0;
    NloptSolver s(alg, 2);
    REQUIRE(s.ok());
    s.set_lower_bounds(-5.0).set_upper_bounds(5.0).set_min_objective(bowl, &evals).set_xtol_abs(1e-10);
    s.set_maxeval(5000).set_initial_step(0.5);
    double x[2] = {3, 3}, f = -1;
    const NloptCode c = s.optimize(x, &f);
    INFO(ftmr::solvers::to_string(c));
    CHECK(ftmr::solvers::converged(c));
    CHECK(x[0] == Approx(1).margin(1e-5));
    CHECK(x[1] == Approx(-0.5).margin(1e-5));
    CHECK(f == Approx(0).margin(1e-9));
    CHECK(evals > 0);
  }
}

TEST_CASE("NloptSolver: SLSQP with an inequality and a vector equality (hand-derived optima)", "[solvers]") {
  NloptSolver s(NloptAlgorithm::kLdSlsqp, 2);
  s.set_lower_bounds(-10.0).set_upper_bounds(10.0).set_min_objective(norm2, nullptr);
  s.add_inequality_constraint(half_plane, nullptr, 1e-12).set_xtol_abs(1e-12).set_maxeval(500);
  double x[2] = {3, -1}, f = 0;
  CHECK(ftmr::solvers::converged(s.optimize(x, &f)));
  CHECK(x[0] == Approx(0.5).margin(1e-7));
  CHECK(x[1] == Approx(0.5).margin(1e-7));
  CHECK(f == Approx(0.5).margin(1e-9));

  const double tol[1] = {1e-12};
  s.add_equality_constraints(1, line, nullptr, tol);
  double y[2] = {3, -1};
  CHECK(ftmr::solvers::converged(s.optimize(y, &f)));
  CHECK(y[0] == Approx(2.0 / 3).margin(1e-7));
  CHECK(y[1] == Approx(1.0 / 3).margin(1e-7));
  CHECK(f == Approx(5.0 / 9).margin(1e-9));
}

TEST_CASE("NloptSolver: maximisation is the minimisation of -f", "[solvers]") {
  // max -(x - 0.3)^2 on [0, 1] at x = 0.3 (by inspection).
  auto neg_par = [](unsigned, const double* x, double* g, void*) {
    if (g) g[0] = -2 * (x[0] - 0.3);
    return -(x[0] - 0.3) * (x[0] - 0.3);
  };
  NloptSolver s(NloptAlgorithm::kGnDirectL, 1);
  s.set_lower_bounds(0.0).set_upper_bounds(1.0).set_max_objective(neg_par, nullptr).set_maxeval(400);
  double x = 0.9, f = 0;
  const NloptCode c = s.optimize(&x, &f);
  CHECK(static_cast<int>(c) > 0);
  CHECK(x == Approx(0.3).margin(1e-3));
}

TEST_CASE("NloptSolver: budget, forced stop and rejected arguments are codes, not exceptions", "[solvers]") {
  int evals = 0;
  NloptSolver a(NloptAlgorithm::kLnNelderMead, 2);
  a.set_lower_bounds(-5.0).set_upper_bounds(5.0).set_min_objective(bowl, &evals).set_maxeval(3);
  double x[2] = {3, 3}, f = 0;
  CHECK(a.optimize(x, &f) == NloptCode::kMaxevalReached);
  CHECK(ftmr::solvers::budget_exhausted(NloptCode::kMaxevalReached));
  CHECK(evals == 3);

  NloptSolver b(NloptAlgorithm::kLnNelderMead, 1);
  b.set_lower_bounds(-1.0).set_upper_bounds(1.0).set_min_objective(stop_at_once, &b);
  double y = 0.5;
  CHECK(b.optimize(&y, &f) == NloptCode::kForcedStop);

  // Nelder-Mead has no constraint support: NLopt refuses the constraint, optimize() reports it.
  NloptSolver c(NloptAlgorithm::kLnNelderMead, 2);
  c.set_min_objective(norm2, nullptr).add_inequality_constraint(half_plane, nullptr, 0.0);
  double z[2] = {1, 1};
  CHECK(c.optimize(z, &f) == NloptCode::kInvalidArgs);
  CHECK(std::strcmp(c.first_error(), "add_inequality_constraint") == 0);

  NloptSolver none(NloptAlgorithm::kLdSlsqp, 0);
  CHECK_FALSE(none.ok());
  CHECK(none.optimize(z, &f) == NloptCode::kInvalidArgs);

  // Moved-from solvers are empty and safe to destroy.
  NloptSolver moved = std::move(a);
  CHECK(moved.ok());
  CHECK_FALSE(a.ok());  // NOLINT(bugprone-use-after-move): the documented moved-from state
}

TEST_CASE("NLopt result names: one table, NLopt's spelling, prefixed message", "[solvers]") {
  // Names as in nlopt.h's nlopt_result enumerators without the NLOPT_ prefix.
  const std::pair<NloptCode, const char*> expected[] = {
      {NloptCode::kFailure, "FAILURE"},           {NloptCode::kInvalidArgs, "INVALID_ARGS"},
      {NloptCode::kOutOfMemory, "OUT_OF_MEMORY"}, {NloptCode::kRoundoffLimited, "ROUNDOFF_LIMITED"},
      {NloptCode::kForcedStop, "FORCED_STOP"},    {NloptCode::kSuccess, "SUCCESS"},
      {NloptCode::kStopvalReached, "STOPVAL_REACHED"}, {NloptCode::kFtolReached, "FTOL_REACHED"},
      {NloptCode::kXtolReached, "XTOL_REACHED"},  {NloptCode::kMaxevalReached, "MAXEVAL_REACHED"},
      {NloptCode::kMaxtimeReached, "MAXTIME_REACHED"}};
  for (const auto& [code, name] : expected) {
    CHECK(std::string(ftmr::solvers::to_string(code)) == name);
    CHECK(std::string(ftmr::solvers::to_message(code)) == std::string("NLopt: ") + name);
  }
  CHECK(std::string(ftmr::solvers::to_string(static_cast<NloptCode>(-99))) == "FAILURE");
  CHECK(ftmr::solvers::converged(NloptCode::kXtolReached));
  CHECK_FALSE(ftmr::solvers::converged(NloptCode::kRoundoffLimited));
  CHECK_FALSE(ftmr::solvers::converged(NloptCode::kMaxevalReached));
}
