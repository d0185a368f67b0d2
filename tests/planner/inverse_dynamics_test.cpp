// Reference inverse dynamics (planner/inverse_dynamics.hpp): NDI inversion with zero error.
#include <catch2/catch.hpp>
#include <cmath>

#include "ftmr/control/ndi_ftc.hpp"
#include "ftmr/planner/asmp.hpp"
#include "ftmr/planner/inverse_dynamics.hpp"
#include "ftmr/sim/dynamics.hpp"
#include "test_fixtures.hpp"

using namespace ftmr;

namespace {

Vec3 outputs_rate(const State& x) {  // (phi_dot, theta_dot, z_dot), eq. (2)
  const Vec3 e = euler_rate_matrix(x(kPhi), x(kTheta)) * x.segment<3>(kP);
  return Vec3(e(0), e(1), x(kVz));
}

/// State (frame B = P for the Table 1 model with R4 lost) consistent with the reference and r.
State state_of(const AttitudeReference& y, const ReferenceInverse& id, double r) {
  State x = State::Zero();
  x(kZ) = y.z;
  x(kVz) = y.z_dot;
  x(kPhi) = y.phi;
  x(kTheta) = y.theta;
  x(kP) = id.p;
  x(kQ) = id.q;
  x(kR) = r;
  return x;
}

}  // namespace

TEST_CASE("reference_inverse_dynamics: the simulator plant reproduces the reference", "[planner][invdyn]") {
  // Source: independent computation. The thrusts are applied to ftmr::sim's plant (eq. (3),
  // wrench from eqs. (4)-(5) with F4 = 0); the output second derivatives (phi'', theta'', z'')
  // are central differences of eq. (2)'s (phi', theta', z') along the plant derivative, and must
  // equal the reference's; r' must equal the plant's. Also theta != 0 (general case).
  const Airframe a = test::paper_quadrotor();
  const QuadFaultModelResult qm = quad_fault_model(a, 3);
  REQUIRE(qm);
  const QuadFaultModel& q = qm.model;
  const PlantParams pl(a.body);
  for (double phi : {0.1, 0.5, 0.9})
    for (double theta : {0.0, -0.3, 0.2})
      for (double phid : {-0.7, 0.4})
        for (double phidd : {-3.0, 2.0}) {
          AttitudeReference y;
          y.phi = phi;
          y.phi_dot = phid;
          y.phi_ddot = phidd;
          y.theta = theta;
          y.theta_dot = theta == 0 ? 0.0 : 0.6;
          y.theta_ddot = theta == 0 ? 0.0 : -1.1;
          y.z = 5;
          y.z_dot = theta == 0 ? 0.0 : 0.3;
          y.z_ddot = theta == 0 ? 0.0 : -0.4;
          const double r = 1.3 * pe_yaw_rate(q, phi);
          const ReferenceInverse id = reference_inverse_dynamics(q, y, r);
          REQUIRE(id);
          const double F1 = id.F[0], F2 = id.F[1], F3 = id.F[2];
          Vec6 w;
          w << q.l * F2, q.l * (F3 - F1), q.b * (F1 - F2 + F3), 0, 0, F1 + F2 + F3;
          const State x = state_of(y, id, r);
          CHECK(outputs_rate(x)(0) == Approx(y.phi_dot).margin(1e-12));
          CHECK(outputs_rate(x)(1) == Approx(y.theta_dot).margin(1e-12));
          const State xd = derivative(pl, x, w);
          const double h = 1e-6;
          const Vec3 ydd = (outputs_rate(x + h * xd) - outputs_rate(x - h * xd)) / (2 * h);
          INFO("phi " << phi << " theta " << theta << " phi' " << phid << " phi'' " << phidd);
          CHECK(ydd(0) == Approx(y.phi_ddot).margin(1e-6));
          CHECK(ydd(1) == Approx(y.theta_ddot).margin(1e-6));
          CHECK(ydd(2) == Approx(y.z_ddot).margin(1e-6));
          CHECK(xd(kR) == Approx(id.r_dot).margin(1e-9));
        }
}

TEST_CASE("reference_inverse_dynamics equals the NDI FTC input at zero tracking error", "[planner][invdyn]") {
  // Source: independent computation, ftmr::control's NdiFtc (eq. (12) via J f, J h): with the
  // state on the reference (e = e_dot = 0) the PD law gives nu = y_d'' and u = (J h)^-1 (nu - J f).
  // Models: Table 1; its mirror image (b < 0, lost rotor CW); I_x != I_y (Euler term in r').
  QuadFaultModel mirror = test::table1_model(), skew = test::table1_model();
  mirror.b = -mirror.b;
  skew.Iy = 6.1e-3;
  for (const QuadFaultModel& q : {test::table1_model(), mirror, skew})
  for (double theta : {0.0, 0.25})
    for (double phi : {0.2, 0.7}) {
      AttitudeReference y;
      y.phi = phi;
      y.phi_dot = 0.8;
      y.phi_ddot = -2.0;
      y.theta = theta;
      y.theta_dot = theta == 0 ? 0 : -0.5;
      y.theta_ddot = theta == 0 ? 0 : 1.5;
      y.z = 3;
      y.z_dot = 0.2;
      y.z_ddot = 0.1;
      const double r = q.b > 0 ? 4.0 : -4.0;
      const ReferenceInverse id = reference_inverse_dynamics(q, y, r);
      REQUIRE(id);
      NdiFtc ftc(q);
      const NdiOutput u = ftc.compute(state_of(y, id, r), y, 1e-3);
      REQUIRE(u);
      for (int i = 0; i < 3; ++i) CHECK(u.u(i) == Approx(id.u[static_cast<size_t>(i)]).margin(1e-10));
      for (int i = 0; i < 3; ++i) CHECK(u.thrust_paper(i) == Approx(id.F[static_cast<size_t>(i)]).margin(1e-9));
    }
}

TEST_CASE("reference_inverse_dynamics: PE reference gives the PE thrusts, bad input is a status", "[planner][invdyn]") {
  // Source: eqs. (18)-(21) (periodic_equilibrium): phi = phi_PE constant, r = r_PE -> F = F_PE,
  // r' = 0.
  const QuadFaultModel q = test::table1_model();
  const PeriodicEquilibrium pe = periodic_equilibrium(q, 0.7);
  REQUIRE(pe);
  AttitudeReference y;
  y.phi = pe.phi;
  const ReferenceInverse id = reference_inverse_dynamics(q, y, pe.r);
  REQUIRE(id);
  for (int i = 0; i < 3; ++i) CHECK(id.F[static_cast<size_t>(i)] == Approx(pe.F[static_cast<size_t>(i)]).epsilon(1e-12));
  CHECK(id.r_dot == Approx(0).margin(1e-12));
  CHECK(id.q == Approx(pe.q).epsilon(1e-14));
  y.phi = M_PI / 2;
  CHECK(reference_inverse_dynamics(q, y, 1.0).status == PlanStatus::kInvalidInput);
  y.phi = 0.1;
  y.phi_ddot = NAN;
  CHECK(reference_inverse_dynamics(q, y, 1.0).status == PlanStatus::kInvalidInput);
  // Singular: cos(phi) / I_x = 2 b tan(theta) / (l I_z) (same as det(J h) = 0), phi = 0.
  y = AttitudeReference{};
  y.theta = std::atan(q.l * q.Iz / (2 * q.b * q.Ix));
  CHECK(reference_inverse_dynamics(q, y, 1.0).status == PlanStatus::kInfeasible);
}
