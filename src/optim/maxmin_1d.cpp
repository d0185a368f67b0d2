// Shared pieces of the 1-D max-min solvers: validation and the plain objective.
#include "ftmr/optim/maxmin_1d.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>
#include "ftmr/core/format.hpp"

namespace ftmr {
namespace {
bool fail(std::string* why, const std::string& msg) {
  if (why) *why = msg;
  return false;
}
std::string num(double v) { return format_number(v); }
}  // namespace

bool MaxMin1dProblem::IsValid(std::string* why) const {
  if (!std::isfinite(lower)) return fail(why, "lower: expected a finite number, got " + num(lower));
  if (!std::isfinite(upper)) return fail(why, "upper: expected a finite number, got " + num(upper));
  if (!(upper > lower))
    return fail(why, "upper: expected > lower = " + num(lower) + ", got " + num(upper));
  if (num_functions < 1)
    return fail(why, "num_functions: expected >= 1, got " + std::to_string(num_functions));
  if (!functions) return fail(why, "functions: expected a callable, got an empty function");
  if (x_start && !(*x_start >= lower && *x_start <= upper))
    return fail(why, "x_start: expected in [" + num(lower) + ", " + num(upper) + "], got " +
                         num(*x_start));
  return true;
}

bool MaxMin1dOptions::IsValid(std::string* why) const {
  if (!(tolerance > 0 && tolerance <= 1e-2))
    return fail(why, "tolerance: expected in (0, 1e-2], got " + num(tolerance));
  if (max_iterations < 1)
    return fail(why, "max_iterations: expected >= 1, got " + std::to_string(max_iterations));
  return true;
}

const char* to_string(SolveStatus status) {
  switch (status) {
    case SolveStatus::kConverged: return "converged";
    case SolveStatus::kMaxIterations: return "max_iterations";
    case SolveStatus::kFailed: return "failed";
  }
  return "failed";
}

double min_of_functions(const MaxMin1dProblem& problem, double x) {
  std::vector<double> g(static_cast<size_t>(problem.num_functions));
  problem.functions(x, g.data(), nullptr, nullptr);
  double m = std::numeric_limits<double>::infinity();
  for (double v : g) m = std::min(m, v);
  return m;
}

}  // namespace ftmr
