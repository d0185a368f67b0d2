// Ipopt back-end of the hover NLPs (hover_nlp.hpp). Ipopt minimises, so f(x) = -x[objective];
// the constraint Jacobian and the Hessian of the Lagrangian are passed dense (the problems have at
// most 17 variables and 30 rows): Jacobian entries row-major, Hessian the lower triangle of
// sigma_f * 0 + sum_k lambda_k H_k. One IpoptApplication per thread is initialised once and reused
// (its start-up would dominate the cost of these small solves). Even so an Ipopt iteration costs
// ~0.3-1 ms here (timers, MUMPS), 10-100 x an SLSQP evaluation: the callers give Ipopt fewer starts.
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <vector>

#include "ftmr/equilibrium/hover_nlp.hpp"

namespace ftmr::equilibrium {
namespace {

using Ipopt::Index;
using Ipopt::Number;

/// What both TNLPs share: the bounds and start of `Nlp` (x_lo/x_hi, g_lo/g_hi), and the final x.
/// `reset` points the same TNLP object at another problem of the same dimensions (Ipopt's
/// ReOptimizeTNLP needs the same object and structure; the dense TNLP's structure is its size).
template <class Nlp>
class BoxedTnlp : public Ipopt::TNLP {
 public:
  BoxedTnlp(const Nlp& nlp, const Eigen::VectorXd& x0) : nlp_(&nlp), x0_(x0), x_final_(x0) {}

  void reset(const Nlp& nlp, const Eigen::VectorXd& x0) {
    nlp_ = &nlp;
    x0_ = x0;
    x_final_ = x0;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = nlp_->x_lo()[i];
      x_u[i] = nlp_->x_hi()[i];
    }
    for (Index j = 0; j < m; ++j) {
      g_l[j] = nlp_->g_lo()[j];
      g_u[j] = nlp_->g_hi()[j];
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index, bool init_lambda,
                          Number*) override {
    if (!init_x || init_z || init_lambda) return false;
    for (Index i = 0; i < n; ++i) x[i] = x0_[i];
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    x_final_ = Eigen::Map<const Eigen::VectorXd>(x, n);
  }

  const Eigen::VectorXd& x_final() const { return x_final_; }

 protected:
  const Nlp* nlp_;
  Eigen::VectorXd x0_, x_final_;
};

class DenseTnlp final : public BoxedTnlp<HoverNlp> {
 public:
  using BoxedTnlp::BoxedTnlp;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& style) override {
    n = nlp_->num_variables();
    m = nlp_->num_constraints();
    nnz_jac_g = n * m;
    nnz_h_lag = n * (n + 1) / 2;
    style = C_STYLE;
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& f) override {
    f = -x[nlp_->objective_index()];
    return true;
  }

  bool eval_grad_f(Index n, const Number*, bool, Number* grad) override {
    for (Index i = 0; i < n; ++i) grad[i] = 0;
    grad[nlp_->objective_index()] = -1;
    return true;
  }

  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    nlp_->constraints(Eigen::Map<const Eigen::VectorXd>(x, n), g_);
    for (Index j = 0; j < m; ++j) g[j] = g_[j];
    return g_.allFinite();
  }

  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* iRow, Index* jCol, Number* values) override {
    if (!values) {
      Index k = 0;
      for (Index r = 0; r < m; ++r)
        for (Index c = 0; c < n; ++c, ++k) {
          iRow[k] = r;
          jCol[k] = c;
        }
      return true;
    }
    nlp_->jacobian(Eigen::Map<const Eigen::VectorXd>(x, n), J_);
    Index k = 0;
    for (Index r = 0; r < m; ++r)
      for (Index c = 0; c < n; ++c, ++k) values[k] = J_(r, c);
    return J_.allFinite();
  }

  bool eval_h(Index n, const Number* x, bool, Number, Index m, const Number* lambda, bool, Index, Index* iRow,
              Index* jCol, Number* values) override {
    if (!values) {
      Index k = 0;
      for (Index r = 0; r < n; ++r)
        for (Index c = 0; c <= r; ++c, ++k) {
          iRow[k] = r;
          jCol[k] = c;
        }
      return true;
    }
    nlp_->hessian(Eigen::Map<const Eigen::VectorXd>(x, n), Eigen::Map<const Eigen::VectorXd>(lambda, m), H_);
    Index k = 0;
    for (Index r = 0; r < n; ++r)
      for (Index c = 0; c <= r; ++c, ++k) values[k] = H_(r, c);
    return H_.allFinite();
  }

 private:
  Eigen::VectorXd g_;
  Eigen::MatrixXd J_, H_;
};

/// Sparse TNLP over a SparseNlp (equilibrium/recovery.hpp's transcription).
class SparseTnlp final : public BoxedTnlp<SparseNlp> {
 public:
  using BoxedTnlp::BoxedTnlp;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& style) override {
    n = nlp_->num_variables();
    m = nlp_->num_constraints();
    nnz_jac_g = static_cast<Index>(nlp_->jacobian_rows().size());
    nnz_h_lag = static_cast<Index>(nlp_->hessian_rows().size());
    style = C_STYLE;
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    f = nlp_->objective(Eigen::Map<const Eigen::VectorXd>(x, n));
    return std::isfinite(f);
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    nlp_->gradient(Eigen::Map<const Eigen::VectorXd>(x, n), v_);
    for (Index i = 0; i < n; ++i) grad[i] = v_[i];
    return v_.allFinite();
  }

  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    nlp_->constraints(Eigen::Map<const Eigen::VectorXd>(x, n), v_);
    for (Index j = 0; j < m; ++j) g[j] = v_[j];
    return v_.allFinite();
  }

  bool eval_jac_g(Index n, const Number* x, bool, Index, Index nele, Index* iRow, Index* jCol,
                  Number* values) override {
    if (!values) {
      for (Index k = 0; k < nele; ++k) {
        iRow[k] = nlp_->jacobian_rows()[static_cast<size_t>(k)];
        jCol[k] = nlp_->jacobian_cols()[static_cast<size_t>(k)];
      }
      return true;
    }
    nlp_->jacobian(Eigen::Map<const Eigen::VectorXd>(x, n), v_);
    for (Index k = 0; k < nele; ++k) values[k] = v_[k];
    return v_.allFinite();
  }

  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index m, const Number* lambda, bool, Index nele,
              Index* iRow, Index* jCol, Number* values) override {
    if (!values) {
      for (Index k = 0; k < nele; ++k) {
        iRow[k] = nlp_->hessian_rows()[static_cast<size_t>(k)];
        jCol[k] = nlp_->hessian_cols()[static_cast<size_t>(k)];
      }
      return true;
    }
    nlp_->hessian(Eigen::Map<const Eigen::VectorXd>(x, n), obj_factor, Eigen::Map<const Eigen::VectorXd>(lambda, m),
                 v_);
    for (Index k = 0; k < nele; ++k) values[k] = v_[k];
    return v_.allFinite();
  }

 private:
  Eigen::VectorXd v_;
};

const char* status_name(Ipopt::ApplicationReturnStatus s) {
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

/// A new application with the options both problem kinds share, initialised (nullptr if
/// Initialize failed). `dense`: the dense hover NLPs' monotone barrier (3-4 x fewer iterations
/// than "adaptive" on them) and MUMPS workspace +100 % instead of +1000 % (the allocation per
/// factorisation dominated); otherwise the adaptive barrier (sparse recovery transcription).
Ipopt::SmartPtr<Ipopt::IpoptApplication> new_application(bool dense) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> a = IpoptApplicationFactory();
  const char* pl = std::getenv("FTMR_IPOPT_PRINT_LEVEL");  // debugging aid (0 = silent)
  a->Options()->SetIntegerValue("print_level", pl ? std::atoi(pl) : 0);
  a->Options()->SetStringValue("sb", "yes");
  a->Options()->SetStringValue("hessian_approximation", "exact");
  if (dense) {
    a->Options()->SetStringValue("mu_strategy", "monotone");
    a->Options()->SetIntegerValue("mumps_mem_percent", 100);
    // Iterative refinement only where the residual asks for it (residual_ratio_max, 1e-10), not
    // at least once per solve: each MUMPS call carries a fixed cost that dominates these tiny
    // systems (about a fifth fewer MUMPS calls; same optima, hover-after-failure outputs compared).
    a->Options()->SetIntegerValue("min_refinement_steps", 0);

  } else {
    a->Options()->SetStringValue("mu_strategy", "adaptive");
  }
  if (a->Initialize() != Ipopt::Solve_Succeeded) return nullptr;
  return a;
}

/// The thread's application of each kind, initialised once (nullptr if Initialize failed).
Ipopt::SmartPtr<Ipopt::IpoptApplication> application(bool dense) {
  thread_local Ipopt::SmartPtr<Ipopt::IpoptApplication> app[2];
  thread_local bool tried[2] = {false, false};
  if (!tried[dense]) {
    tried[dense] = true;
    app[dense] = new_application(dense);
  }
  return app[dense];
}

/// Solves `tnlp` (started at x0) with the thread's application of its kind: time, iterations,
/// status message, the final point (x0 if it is not finite) and convergence.
template <class Tnlp>
NlpRun run_ipopt(bool dense, Ipopt::SmartPtr<Tnlp> tnlp, const Eigen::VectorXd& x0, const NlpSettings& settings) {
  NlpRun r;
  r.x = x0;
  const auto t0 = std::chrono::steady_clock::now();
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = application(dense);
  if (!Ipopt::IsValid(app)) {
    r.message = "Ipopt: Initialize failed";
    return r;
  }
  app->Options()->SetNumericValue("tol", settings.tolerance);
  app->Options()->SetNumericValue("constr_viol_tol", settings.tolerance);
  app->Options()->SetIntegerValue("max_iter", settings.max_iterations);
  const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(Ipopt::GetRawPtr(tnlp)));
  r.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (Ipopt::IsValid(app->Statistics())) r.iterations = app->Statistics()->IterationCount();
  r.message = std::string("Ipopt: ") + status_name(st);
  r.x = tnlp->x_final();
  r.converged = (st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level) && r.x.allFinite();
  if (!r.x.allFinite()) r.x = x0;
  return r;
}

/// The thread's dense solves by problem size: an application and the one TNLP object it last
/// optimised. A later problem of the same size (n variables, m rows) re-uses both through
/// ReOptimizeTNLP, so the algorithm objects, the options and MUMPS's instance are set up once per
/// size instead of once per solve (the dense structure depends on n and m only; bounds and the
/// start are read again on every solve).
struct DenseSlot {
  Index n = -1, m = -1;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<DenseTnlp> tnlp;
};

NlpRun run_dense(const HoverNlp& nlp, const Eigen::VectorXd& x0, const NlpSettings& settings) {
  constexpr size_t kSlots = 4;
  thread_local std::vector<DenseSlot> slots;
  thread_local size_t next = 0;
  const Index n = nlp.num_variables(), m = nlp.num_constraints();
  DenseSlot* slot = nullptr;
  for (DenseSlot& s : slots)
    if (s.n == n && s.m == m) slot = &s;
  NlpRun r;
  r.x = x0;
  const auto t0 = std::chrono::steady_clock::now();
  bool reuse = slot != nullptr;
  if (!slot) {
    if (slots.size() < kSlots) {
      slots.emplace_back();
      slot = &slots.back();
    } else {
      slot = &slots[next];
      next = (next + 1) % kSlots;
    }
    *slot = DenseSlot{};
    slot->app = new_application(true);
    if (!Ipopt::IsValid(slot->app)) {
      r.message = "Ipopt: Initialize failed";
      return r;
    }
    slot->n = n;
    slot->m = m;
    slot->tnlp = new DenseTnlp(nlp, x0);
  } else {
    slot->tnlp->reset(nlp, x0);
  }
  Ipopt::IpoptApplication& app = *slot->app;
  app.Options()->SetNumericValue("tol", settings.tolerance);
  app.Options()->SetNumericValue("constr_viol_tol", settings.tolerance);
  app.Options()->SetIntegerValue("max_iter", settings.max_iterations);
  // Ipopt's defaults (mu_init 0.1, pushes 1e-2) for a cold start; a warm one (NlpSettings).
  const double mu0 = settings.warm_start ? std::max(settings.tolerance, 1e-11) : 0.1;
  const double push = settings.warm_start ? 1e-10 : 1e-2;
  app.Options()->SetNumericValue("mu_init", mu0);
  for (const char* o : {"bound_push", "bound_frac", "slack_bound_push", "slack_bound_frac"})
    app.Options()->SetNumericValue(o, push);
  const Ipopt::SmartPtr<Ipopt::TNLP> t(Ipopt::GetRawPtr(slot->tnlp));
  const Ipopt::ApplicationReturnStatus st = reuse ? app.ReOptimizeTNLP(t) : app.OptimizeTNLP(t);
  r.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (st <= Ipopt::Not_Enough_Degrees_Of_Freedom) slot->n = -1;  // a failed set-up: start afresh next time
  if (Ipopt::IsValid(app.Statistics())) r.iterations = app.Statistics()->IterationCount();
  r.message = std::string("Ipopt: ") + status_name(st);
  r.x = slot->tnlp->x_final();
  r.converged = (st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level) && r.x.allFinite();
  if (!r.x.allFinite()) r.x = x0;
  return r;
}

}  // namespace

NlpRun solve_with_ipopt(const HoverNlp& nlp, const Eigen::VectorXd& x0, const NlpSettings& settings) {
  return run_dense(nlp, x0, settings);
}

NlpRun solve_sparse_with_ipopt(const SparseNlp& nlp, const Eigen::VectorXd& x0, const NlpSettings& settings) {
  return run_ipopt(false, Ipopt::SmartPtr<SparseTnlp>(new SparseTnlp(nlp, x0)), x0, settings);
}

}  // namespace ftmr::equilibrium
