// Ipopt back-end of the 1-D max-min solver (epigraph form, maxmin_1d.hpp).
//
// Variables z = (x, s). Objective f(z) = -s (Ipopt minimises), gradient (0, -1).
// Constraints c_j(z) = g_j(x) - s in [0, +inf), Jacobian row j = (g_j'(x), -1).
// Hessian of the Lagrangian sigma f + sum_j lambda_j c_j: only the (x, x) entry is non-zero,
// sum_j lambda_j g_j''(x) (f is linear).
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "ftmr/optim/maxmin_1d.hpp"
#include "ftmr/core/validation.hpp"

namespace ftmr {
namespace {

using Ipopt::Index;
using Ipopt::Number;

class EpigraphTnlp final : public Ipopt::TNLP {
 public:
  explicit EpigraphTnlp(const MaxMin1dProblem& p)
      : p_(p), m_(p.num_functions), g_(static_cast<size_t>(m_)), dg_(g_.size()), d2g_(g_.size()) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = 2;
    m = m_;
    nnz_jac_g = 2 * m_;
    nnz_h_lag = 1;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    x_l[0] = p_.lower;
    x_u[0] = p_.upper;
    x_l[1] = -1e19;  // s free (Ipopt's default "infinite" bound)
    x_u[1] = 1e19;
    for (Index j = 0; j < m; ++j) {
      g_l[j] = 0.0;
      g_u[j] = 1e19;
    }
    return true;
  }

  bool get_starting_point(Index, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (!init_x || init_z || init_lambda) return false;
    const double x0 = p_.x_start ? *p_.x_start : 0.5 * (p_.lower + p_.upper);
    x[0] = x0;
    // Strictly feasible epigraph start: s slightly below min_j g_j(x0).
    const double m0 = min_of_functions(p_, x0);
    x[1] = m0 - 1e-3 * std::max(1.0, std::abs(m0));
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& obj_value) override {
    obj_value = -x[1];
    return true;
  }

  bool eval_grad_f(Index, const Number*, bool, Number* grad_f) override {
    grad_f[0] = 0.0;
    grad_f[1] = -1.0;
    return true;
  }

  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    p_.functions(x[0], g_.data(), nullptr, nullptr);
    for (Index j = 0; j < m; ++j) g[j] = g_[static_cast<size_t>(j)] - x[1];
    return all_finite(g, m);
  }

  bool eval_jac_g(Index, const Number* x, bool, Index m, Index, Index* iRow, Index* jCol,
                  Number* values) override {
    if (values == nullptr) {
      for (Index j = 0; j < m; ++j) {
        iRow[2 * j] = j;
        jCol[2 * j] = 0;
        iRow[2 * j + 1] = j;
        jCol[2 * j + 1] = 1;
      }
      return true;
    }
    p_.functions(x[0], g_.data(), dg_.data(), nullptr);
    for (Index j = 0; j < m; ++j) {
      values[2 * j] = dg_[static_cast<size_t>(j)];
      values[2 * j + 1] = -1.0;
    }
    return all_finite(values, 2 * m);
  }

  bool eval_h(Index, const Number* x, bool, Number, Index m, const Number* lambda, bool, Index,
              Index* iRow, Index* jCol, Number* values) override {
    if (values == nullptr) {
      iRow[0] = 0;
      jCol[0] = 0;
      return true;
    }
    p_.functions(x[0], g_.data(), dg_.data(), d2g_.data());
    double h = 0.0;
    for (Index j = 0; j < m; ++j) h += lambda[j] * d2g_[static_cast<size_t>(j)];
    values[0] = h;
    return std::isfinite(h);
  }

  void finalize_solution(Ipopt::SolverReturn, Index, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    x_final_ = x[0];
    have_final_ = true;
  }

  bool have_final() const { return have_final_; }
  double x_final() const { return x_final_; }

 private:
  static bool all_finite(const Number* v, Index n) {
    for (Index i = 0; i < n; ++i)
      if (!std::isfinite(v[i])) return false;
    return true;
  }

  const MaxMin1dProblem& p_;
  Index m_;
  std::vector<double> g_, dg_, d2g_;
  double x_final_ = 0.0;
  bool have_final_ = false;
};

const char* ipopt_status_name(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "unknown Ipopt status";
}

}  // namespace

MaxMin1dResult maximise_min_ipopt(const MaxMin1dProblem& problem,
                                  const MaxMin1dOptions& options) {
  ValidateOrThrow(problem, "MaxMin1dProblem");
  ValidateOrThrow(options, "MaxMin1dOptions");

  MaxMin1dResult r;
  r.solver = "ipopt";
  const auto t0 = std::chrono::steady_clock::now();

  Ipopt::SmartPtr<EpigraphTnlp> nlp = new EpigraphTnlp(problem);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");  // no banner on stdout
  app->Options()->SetNumericValue("tol", options.tolerance);
  app->Options()->SetIntegerValue("max_iter", options.max_iterations);
  app->Options()->SetStringValue(
      "hessian_approximation",
      options.ipopt_hessian == IpoptHessian::kExact ? "exact" : "limited-memory");
  Ipopt::ApplicationReturnStatus st = app->Initialize();
  if (st != Ipopt::Solve_Succeeded) {
    r.status = SolveStatus::kFailed;
    r.message = std::string("Ipopt Initialize failed: ") + ipopt_status_name(st);
    return r;
  }
  st = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(Ipopt::GetRawPtr(nlp)));
  r.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                  .count();
  if (Ipopt::IsValid(app->Statistics())) r.iterations = app->Statistics()->IterationCount();
  r.message = std::string("Ipopt: ") + ipopt_status_name(st);
  r.x = nlp->have_final() ? nlp->x_final()
                          : (problem.x_start ? *problem.x_start
                                             : 0.5 * (problem.lower + problem.upper));
  r.x = std::clamp(r.x, problem.lower, problem.upper);
  r.value = min_of_functions(problem, r.x);
  if (st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level)
    r.status = SolveStatus::kConverged;
  else if (st == Ipopt::Maximum_Iterations_Exceeded)
    r.status = SolveStatus::kMaxIterations;
  else
    r.status = SolveStatus::kFailed;
  if (!std::isfinite(r.value)) {
    r.status = SolveStatus::kFailed;
    r.value = 0.0;
    r.message += " (objective not finite at the final iterate)";
  }
  return r;
}

}  // namespace ftmr
