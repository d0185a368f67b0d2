#pragma once
// The two hover NLPs (hover_model.hpp for the equations) with exact dense first and second
// derivatives, and the Ipopt / NLopt back-ends that solve them. Plain C++ interface: the solver
// headers stay in src/equilibrium/hover_nlp_ipopt.cpp and hover_nlp_nlopt.cpp.
//
// Relaxed (spinning) hover, maximise the saturation margin s over (n, Omega, F, s):
//   (E1)-(E3) equalities, (E4) R <= R_max, F_i - F_lo,i - s >= 0, F_hi,i - F_i - s >= 0,
//   Omega in [rate_lo, rate_hi] (one sense of rotation per problem: [0, cap] or [-cap, 0]).
// Still hover, maximise s over (F, s):
//   A_tau F = 0, |A_f F|^2 = (m g)^2, the same margin rows.
// Scaling (the solvers see O(1) numbers): variables n, w = Omega / rate_scale, y = F / T,
// sigma = s / T (T = max_i F_hi,i); rows (E1) / (m g arm), (E2) / (m g), (E4) and the sphere
// row / (m g)^2, margin rows in units of T.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ftmr/equilibrium/hover_model.hpp"

namespace ftmr::equilibrium {

/// maximise x[objective_index()]  s.t.  g_lo <= g(x) <= g_hi,  x_lo <= x <= x_hi. The first
/// num_equalities() rows have g_lo = g_hi; the others are one- or two-sided (+-kInfinity = none).
class HoverNlp {
 public:
  static constexpr double kInfinity = 1e19;  ///< Ipopt's "no bound"
  virtual ~HoverNlp() = default;
  int num_variables() const { return static_cast<int>(x_lo_.size()); }
  int num_constraints() const { return static_cast<int>(g_lo_.size()); }
  int num_equalities() const { return num_equalities_; }
  int objective_index() const { return num_variables() - 1; }
  const Eigen::VectorXd& x_lo() const { return x_lo_; }
  const Eigen::VectorXd& x_hi() const { return x_hi_; }
  const Eigen::VectorXd& g_lo() const { return g_lo_; }
  const Eigen::VectorXd& g_hi() const { return g_hi_; }
  /// g(x).
  virtual void constraints(const Eigen::VectorXd& x, Eigen::VectorXd& g) const = 0;
  /// dg/dx, num_constraints x num_variables.
  virtual void jacobian(const Eigen::VectorXd& x, Eigen::MatrixXd& J) const = 0;
  /// Hessian of sum_k lambda_k g_k(x) (the objective is linear), full symmetric matrix.
  virtual void hessian(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda, Eigen::MatrixXd& H) const = 0;

 protected:
  Eigen::VectorXd x_lo_, x_hi_, g_lo_, g_hi_;
  int num_equalities_ = 0;
};

/// Variables [n (3), w, y (m), sigma]; rows [E1 (3), E2, E3 | E4, F - F_lo - s (m), F_hi - F - s (m)].
class RelaxedHoverNlp final : public HoverNlp {
 public:
  /// Throws std::invalid_argument unless rate_lo <= rate_hi are finite and max_orbit_radius > 0.
  RelaxedHoverNlp(const HoverModel& model, double rate_lo, double rate_hi, double max_orbit_radius);
  Eigen::VectorXd pack(const Vec3& n, double Omega, const Eigen::VectorXd& F, double s) const;
  void unpack(const Eigen::VectorXd& x, Vec3* n, double* Omega, Eigen::VectorXd* F, double* s) const;
  void constraints(const Eigen::VectorXd& x, Eigen::VectorXd& g) const override;
  void jacobian(const Eigen::VectorXd& x, Eigen::MatrixXd& J) const override;
  void hessian(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda, Eigen::MatrixXd& H) const override;
  double rate_scale() const { return W_; }
  double thrust_scale() const { return T_; }

 private:
  const HoverModel& model_;
  double R_;          ///< max orbit radius, m
  double W_, T_;      ///< rate and thrust scales
  double r1_, r2_, r4_;  ///< row scales of E1, E2, E4
  Eigen::MatrixXd P_;    ///< A_f^T A_f
};

/// Variables [y (m), sigma]; rows [A_tau F = 0 (3), |A_f F|^2 = (m g)^2 | margins (2 m)].
class StillHoverNlp final : public HoverNlp {
 public:
  explicit StillHoverNlp(const HoverModel& model);
  Eigen::VectorXd pack(const Eigen::VectorXd& F, double s) const;
  void unpack(const Eigen::VectorXd& x, Eigen::VectorXd* F, double* s) const;
  void constraints(const Eigen::VectorXd& x, Eigen::VectorXd& g) const override;
  void jacobian(const Eigen::VectorXd& x, Eigen::MatrixXd& J) const override;
  void hessian(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda, Eigen::MatrixXd& H) const override;
  double thrust_scale() const { return T_; }

 private:
  const HoverModel& model_;
  double T_, r1_, r4_;
  Eigen::MatrixXd P_;
};

struct NlpSettings {
  double tolerance = 1e-10;  ///< Ipopt tol; NLopt xtol_abs per (scaled) variable. In (0, 1e-3].
  int max_iterations = 500;  ///< Ipopt max_iter; NLopt maxeval (evaluations). >= 1.
  /// The start is already an optimum of the same problem (the other solver's, re-checked): Ipopt
  /// starts its barrier at mu = tolerance and pushes the start off its bounds by only 1e-10
  /// instead of 1e-2 (a few iterations instead of the whole barrier path); NLopt ignores it.
  bool warm_start = false;
};

struct NlpRun {
  bool converged = false;  ///< the back-end reports success (feasibility is re-checked by the caller)
  std::string message;     ///< back-end status name
  Eigen::VectorXd x;       ///< final iterate (start point if nothing better was returned)
  int iterations = 0;      ///< Ipopt iterations; NLopt evaluations
  double time_ms = 0;
};

/// minimise f(x)  s.t.  g_lo <= g(x) <= g_hi,  x_lo <= x <= x_hi, with a fixed sparse pattern
/// (triplets; the Hessian pattern is the lower triangle, row >= col). For the larger problems of
/// this module (equilibrium/recovery.hpp: a few thousand variables) where a dense pattern would not do.
class SparseNlp {
 public:
  virtual ~SparseNlp() = default;
  int num_variables() const { return static_cast<int>(x_lo_.size()); }
  int num_constraints() const { return static_cast<int>(g_lo_.size()); }
  const Eigen::VectorXd& x_lo() const { return x_lo_; }
  const Eigen::VectorXd& x_hi() const { return x_hi_; }
  const Eigen::VectorXd& g_lo() const { return g_lo_; }
  const Eigen::VectorXd& g_hi() const { return g_hi_; }
  const std::vector<int>& jacobian_rows() const { return jr_; }
  const std::vector<int>& jacobian_cols() const { return jc_; }
  const std::vector<int>& hessian_rows() const { return hr_; }
  const std::vector<int>& hessian_cols() const { return hc_; }
  virtual double objective(const Eigen::VectorXd& x) const = 0;
  virtual void gradient(const Eigen::VectorXd& x, Eigen::VectorXd& grad) const = 0;
  virtual void constraints(const Eigen::VectorXd& x, Eigen::VectorXd& g) const = 0;
  /// dg/dx at the pattern's entries (values.size() == jacobian_rows().size()).
  virtual void jacobian(const Eigen::VectorXd& x, Eigen::VectorXd& values) const = 0;
  /// Hessian of obj_factor f + sum_k lambda_k g_k at the pattern's entries.
  virtual void hessian(const Eigen::VectorXd& x, double obj_factor, const Eigen::VectorXd& lambda,
                       Eigen::VectorXd& values) const = 0;

 protected:
  Eigen::VectorXd x_lo_, x_hi_, g_lo_, g_hi_;
  std::vector<int> jr_, jc_, hr_, hc_;
};

/// Ipopt (MUMPS, exact Hessian, adaptive barrier) on a SparseNlp; its own application per thread,
/// so the options of the hover solves are untouched. Never throws for solver outcomes.
NlpRun solve_sparse_with_ipopt(const SparseNlp& nlp, const Eigen::VectorXd& x0, const NlpSettings& settings);

/// Ipopt 3.11 (MUMPS, exact Hessian). Never throws for solver outcomes.
NlpRun solve_with_ipopt(const HoverNlp& nlp, const Eigen::VectorXd& x0, const NlpSettings& settings);
/// NLopt LD_SLSQP (equalities and inequalities as vector constraints). Never throws for solver outcomes.
NlpRun solve_with_nlopt(const HoverNlp& nlp, const Eigen::VectorXd& x0, const NlpSettings& settings);

}  // namespace ftmr::equilibrium
