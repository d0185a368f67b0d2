// Exact derivatives of the hover NLPs against central finite differences, at seeded random points.
#include <catch2/catch.hpp>

#include <random>

#include "equilibrium_test_util.hpp"
#include "ftmr/equilibrium/hover_nlp.hpp"

using namespace ftmr;
using namespace ftmr::equilibrium;

namespace {

/// Jacobian by central differences (h = 1e-6; truncation h^2 g''' ~ 1e-12, round-off eps g / h
/// ~ 1e-10) and the Hessian of lambda . g by central differences of the exact Jacobian.
void check_derivatives(const HoverNlp& nlp, const Eigen::VectorXd& x, const Eigen::VectorXd& lambda) {
  const int nv = nlp.num_variables(), nc = nlp.num_constraints();
  Eigen::MatrixXd J, Jp, Jm, H;
  Eigen::VectorXd gp, gm;
  nlp.jacobian(x, J);
  nlp.hessian(x, lambda, H);
  REQUIRE(J.rows() == nc);
  REQUIRE(J.cols() == nv);
  CHECK((H - H.transpose()).cwiseAbs().maxCoeff() < 1e-12);
  const double h = 1e-6;
  for (int i = 0; i < nv; ++i) {
    Eigen::VectorXd xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    nlp.constraints(xp, gp);
    nlp.constraints(xm, gm);
    const Eigen::VectorXd col = (gp - gm) / (2 * h);
    INFO("variable " << i);
    CHECK((J.col(i) - col).cwiseAbs().maxCoeff() < 1e-7 * (1 + J.col(i).cwiseAbs().maxCoeff()));
    nlp.jacobian(xp, Jp);
    nlp.jacobian(xm, Jm);
    const Eigen::VectorXd hcol = ((Jp - Jm) / (2 * h)).transpose() * lambda;
    CHECK((H.col(i) - hcol).cwiseAbs().maxCoeff() < 1e-6 * (1 + H.col(i).cwiseAbs().maxCoeff()));
  }
}

}  // namespace

TEST_CASE("RelaxedHoverNlp and StillHoverNlp: exact Jacobian and Hessian match finite differences",
          "[equilibrium][nlp]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  struct Case {
    Airframe a;
    std::vector<int> failed;
  };
  Airframe tilted = with_uniform_tilt(eq_test::preset("hexacopter_paper"), eq_test::rad(73));
  tilted.body.drag_yaw = 0.05;          // exercise the k_r terms
  tilted.body.drag_translational = 0.3; // and the k_t terms of (E4)
  tilted.body.inertia(0, 1) = tilted.body.inertia(1, 0) = 0.004;  // non-diagonal inertia
  const std::vector<Case> cases = {{eq_test::preset("quadrotor_paper"), {3}},
                                   {eq_test::preset("rotors_firefly"), {1}},
                                   {tilted, {0}},
                                   {tilted, {1, 4}}};
  for (const Case& c : cases) {
    const HoverModel m = make_hover_model(c.a, c.failed);
    const RelaxedHoverNlp relaxed(m, -30, 30, 0.7);
    const StillHoverNlp still(m);
    for (int trial = 0; trial < 3; ++trial) {
      INFO(c.a.name << " trial " << trial);
      Eigen::VectorXd x(relaxed.num_variables());
      for (int i = 0; i < x.size(); ++i) x[i] = U(rng);
      Eigen::VectorXd lambda(relaxed.num_constraints());
      for (int i = 0; i < lambda.size(); ++i) lambda[i] = U(rng);
      check_derivatives(relaxed, x, lambda);
      Eigen::VectorXd xs(still.num_variables());
      for (int i = 0; i < xs.size(); ++i) xs[i] = U(rng);
      Eigen::VectorXd ls(still.num_constraints());
      for (int i = 0; i < ls.size(); ++i) ls[i] = U(rng);
      check_derivatives(still, xs, ls);
    }
  }
}

TEST_CASE("RelaxedHoverNlp: pack/unpack round trip and the equality rows vanish at Nam et al.'s PE",
          "[equilibrium][nlp]") {
  const Airframe a = eq_test::preset("quadrotor_paper");
  const HoverModel m = make_hover_model(a, {3});
  const RelaxedHoverNlp nlp(m, 0, 50, 1.0);
  // PE tilt at phi_PE = 40 deg, theta_PE = 0: n = (0, sin phi, cos phi); Omega from the consistency
  // roots (psi_dot_PE among them, tests/equilibrium/hover_model_test.cpp), F from the LP.
  const double phi = eq_test::rad(40);
  const Vec3 n(0, std::sin(phi), std::cos(phi));
  const ConsistentRates cr = consistent_rates(m, n, 50);
  REQUIRE(cr.rates.size() >= 1);
  const double Om = cr.rates.back();
  const MarginLp at = relaxed_hover_lp(m, n, Om);
  REQUIRE(at.status == LpStatus::kOk);
  const Eigen::VectorXd x = nlp.pack(n, Om, at.F, at.margin);
  Vec3 n2;
  double Om2 = 0, s2 = 0;
  Eigen::VectorXd F2;
  nlp.unpack(x, &n2, &Om2, &F2, &s2);
  CHECK((n2 - n).norm() < 1e-15);
  CHECK(Om2 == Approx(Om).epsilon(1e-15));
  CHECK((F2 - at.F).norm() < 1e-13);
  Eigen::VectorXd g;
  nlp.constraints(x, g);
  CHECK(g.head(5).cwiseAbs().maxCoeff() < 1e-12);  // (E1)-(E3)
  CHECK(g[5] <= 0);                                // (E4): radius 0.2 m < 1 m
  CHECK(g.tail(6).minCoeff() == Approx(0).margin(1e-12));  // s = margin: one margin row active
}
