// Tests of the generic 1-D max-min epigraph solvers (Ipopt and NLopt back-ends).
#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>

#include "ftmr/optim/maxmin_1d.hpp"

using namespace ftmr;

namespace {
// g1 = x^2 (rising), g2 = 2 - x (falling) on [0, 2]. Hand derivation: min(g1, g2) is maximal where
// they cross, x^2 = 2 - x  =>  x = 1 (positive root of x^2 + x - 2), value 1.
MaxMin1dProblem crossing_problem() {
  MaxMin1dProblem p;
  p.lower = 0.0;
  p.upper = 2.0;
  p.num_functions = 2;
  p.functions = [](double x, double* g, double* dg, double* d2g) {
    g[0] = x * x;
    g[1] = 2.0 - x;
    if (dg) {
      dg[0] = 2.0 * x;
      dg[1] = -1.0;
    }
    if (d2g) {
      d2g[0] = 2.0;
      d2g[1] = 0.0;
    }
  };
  return p;
}
// Smooth interior maximum: g1 = 1 - (x - 0.3)^2, g2 = 5 (never active) on [-1, 1].
// Hand derivation: maximum of g1 at x = 0.3, value 1.
MaxMin1dProblem smooth_problem() {
  MaxMin1dProblem p;
  p.lower = -1.0;
  p.upper = 1.0;
  p.num_functions = 2;
  p.functions = [](double x, double* g, double* dg, double* d2g) {
    g[0] = 1.0 - (x - 0.3) * (x - 0.3);
    g[1] = 5.0;
    if (dg) {
      dg[0] = -2.0 * (x - 0.3);
      dg[1] = 0.0;
    }
    if (d2g) {
      d2g[0] = -2.0;
      d2g[1] = 0.0;
    }
  };
  return p;
}
// Boundary maximum: g = x on [0, 1]. Hand derivation: x = 1 (upper bound), value 1.
MaxMin1dProblem boundary_problem() {
  MaxMin1dProblem p;
  p.lower = 0.0;
  p.upper = 1.0;
  p.num_functions = 1;
  p.functions = [](double x, double* g, double* dg, double* d2g) {
    g[0] = x;
    if (dg) dg[0] = 1.0;
    if (d2g) d2g[0] = 0.0;
  };
  return p;
}

void check_all_solvers(const MaxMin1dProblem& p, double x_expected, double v_expected,
                       double tol) {
  MaxMin1dOptions o;
  const MaxMin1dResult ip = maximise_min_ipopt(p, o);
  INFO(ip.message);
  REQUIRE(ip.status == SolveStatus::kConverged);
  CHECK(ip.x == Approx(x_expected).margin(tol));
  CHECK(ip.value == Approx(v_expected).margin(tol));
  CHECK(ip.iterations > 0);
  CHECK(ip.time_ms > 0.0);  // the solve is timed (maxmin_1d.hpp time_ms; an Ipopt solve lasts >> 1 ns)

  o.ipopt_hessian = IpoptHessian::kLimitedMemory;
  const MaxMin1dResult ipl = maximise_min_ipopt(p, o);
  INFO(ipl.message);
  REQUIRE(ipl.status == SolveStatus::kConverged);
  CHECK(ipl.x == Approx(x_expected).margin(tol));

  o.nlopt_method = NloptMethod::kSlsqp;
  const MaxMin1dResult sl = maximise_min_nlopt(p, o);
  INFO(sl.message);
  REQUIRE(sl.status == SolveStatus::kConverged);
  CHECK(sl.x == Approx(x_expected).margin(tol));
  CHECK(sl.value == Approx(v_expected).margin(tol));

  o.nlopt_method = NloptMethod::kCobyla;
  o.tolerance = 1e-9;
  o.max_iterations = 5000;
  const MaxMin1dResult co = maximise_min_nlopt(p, o);
  INFO(co.message);
  REQUIRE(co.status == SolveStatus::kConverged);
  CHECK(co.x == Approx(x_expected).margin(1e3 * tol));
}
}  // namespace

TEST_CASE("maxmin_1d: crossing optimum (hand-derived x = 1)", "[optim][maxmin]") {
  check_all_solvers(crossing_problem(), 1.0, 1.0, 1e-6);
}

TEST_CASE("maxmin_1d: smooth interior optimum (hand-derived x = 0.3)", "[optim][maxmin]") {
  check_all_solvers(smooth_problem(), 0.3, 1.0, 1e-6);
}

TEST_CASE("maxmin_1d: optimum on the bound (hand-derived x = 1)", "[optim][maxmin]") {
  check_all_solvers(boundary_problem(), 1.0, 1.0, 1e-6);
}

TEST_CASE("maxmin_1d: invalid problem and options throw naming the key", "[optim][maxmin]") {
  MaxMin1dProblem p = crossing_problem();
  p.upper = p.lower;
  CHECK_THROWS_WITH(maximise_min_ipopt(p, {}), Catch::Contains("upper"));
  CHECK_THROWS_WITH(maximise_min_nlopt(p, {}), Catch::Contains("upper"));
  p = crossing_problem();
  p.x_start = 3.0;
  CHECK_THROWS_WITH(maximise_min_nlopt(p, {}), Catch::Contains("x_start"));
  MaxMin1dOptions o;
  o.tolerance = 0.0;
  CHECK_THROWS_WITH(maximise_min_ipopt(crossing_problem(), o), Catch::Contains("tolerance"));
  o = MaxMin1dOptions{};
  o.max_iterations = 0;
  CHECK_THROWS_WITH(maximise_min_nlopt(crossing_problem(), o), Catch::Contains("max_iterations"));
}

TEST_CASE("maxmin_1d: iteration limit is reported, not hidden", "[optim][maxmin]") {
  MaxMin1dOptions o;
  o.max_iterations = 1;
  const MaxMin1dResult ip = maximise_min_ipopt(crossing_problem(), o);
  CHECK(ip.status == SolveStatus::kMaxIterations);
  o.nlopt_method = NloptMethod::kCobyla;
  const MaxMin1dResult co = maximise_min_nlopt(crossing_problem(), o);
  CHECK(co.status == SolveStatus::kMaxIterations);
}
