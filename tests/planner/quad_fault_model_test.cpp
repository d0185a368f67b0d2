// quad_fault_model: airframe -> paper frame of Nam et al. (R4 lost, eq. (4)).
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>

#include "ftmr/core/airframe_io.hpp"
#include "ftmr/core/effectiveness.hpp"
#include "ftmr/planner/periodic_equilibrium.hpp"
#include "ftmr/planner/quad_fault_model.hpp"
#include "test_fixtures.hpp"

using namespace ftmr;

namespace {

// Independent check of the mapping: apply thrusts F1..F3 to the paper rotors R1..R3 (R4 = 0),
// compute the body wrench with core's effectiveness() (geometry + spin convention), rotate the
// torque into P (R_BP = Rz(yaw_offset)) and compare with eq. (4):
//   u_f = F1 + F2 + F3, u_p = l F2, u_q = l (F3 - F1), u_r = b (F1 - F2 + F3).
void check_mapping(const Airframe& a, int failed) {
  const QuadFaultModelResult res = quad_fault_model(a, failed);
  INFO("failed rotor " << failed << ": " << res.message);
  REQUIRE(res);
  const QuadFaultModel& q = res.model;
  CHECK(q.airframe_rotor[3] == failed);
  const WrenchMap W = effectiveness(a);
  const double F[3] = {1.7, 2.9, 4.3};
  RotorVec u = RotorVec::Zero(4);
  for (int k = 0; k < 3; ++k) u(q.airframe_rotor[static_cast<size_t>(k)]) = F[k];
  const Vec6 w = W * u;
  const Mat3 R_BP = Eigen::AngleAxisd(q.yaw_offset, Vec3::UnitZ()).toRotationMatrix();
  const Vec3 tau_P = R_BP.transpose() * w.head<3>();
  CHECK(w(5) == Approx(F[0] + F[1] + F[2]).epsilon(1e-12));
  CHECK(tau_P.x() == Approx(q.l * F[1]).margin(1e-12));
  CHECK(tau_P.y() == Approx(q.l * (F[2] - F[0])).margin(1e-12));
  CHECK(tau_P.z() == Approx(q.b * (F[0] - F[1] + F[2])).margin(1e-12));
  // Table 1 values carried over (rotation about z keeps I_x = I_y = 4.856e-3, I_z).
  CHECK(q.l == Approx(0.1).epsilon(1e-12));
  CHECK(std::abs(q.b) == Approx(6.6e-3).epsilon(1e-12));
  CHECK(q.Ix == Approx(4.856e-3).epsilon(1e-9));
  CHECK(q.Iy == Approx(4.856e-3).epsilon(1e-9));
  CHECK(q.Iz == Approx(8.801e-3).epsilon(1e-9));
  CHECK(q.Fmax == Approx(1.282 * 9.81).epsilon(1e-12));
  CHECK(q.kr == 0.02);
  CHECK(q.kt == 0.5);
}

}  // namespace

TEST_CASE("quad_fault_model: '+' preset, every failed rotor", "[planner][qfm]") {
  const Airframe a = test::paper_quadrotor();
  for (int f = 0; f < 4; ++f) check_mapping(a, f);
  // Rotor 4 (index 3) lost: the paper frame is the body frame (Fig. 2), R1 CW so b = +6.6e-3.
  const QuadFaultModelResult r = quad_fault_model(a, 3);
  REQUIRE(r);
  CHECK(r.model.yaw_offset == Approx(0).margin(1e-15));
  CHECK(r.model.airframe_rotor == std::array<int, 4>{{0, 1, 2, 3}});
  CHECK(r.model.b == Approx(6.6e-3));
  // Rotor 1 (CW) lost: neighbours are the CCW rotors 2, 4 -> b < 0 (mirror image, hand derivation:
  // u_r = c (s2 F2 + s4 F4 + s3 F3) with s2 = s4 = -1).
  const QuadFaultModelResult r1 = quad_fault_model(a, 0);
  REQUIRE(r1);
  CHECK(r1.model.b == Approx(-6.6e-3));
}

TEST_CASE("quad_fault_model: X quadrotor, every failed rotor", "[planner][qfm]") {
  const Airframe a = test::x_quadrotor();
  for (int f = 0; f < 4; ++f) check_mapping(a, f);
  // Rotor 0 at 45 deg lost: y_P = -d = direction 225 deg, x_P = y_P x z = direction 135 deg.
  const QuadFaultModelResult r = quad_fault_model(a, 0);
  REQUIRE(r);
  CHECK(r.model.yaw_offset == Approx(3 * M_PI / 4).epsilon(1e-12));
}

TEST_CASE("quad_fault_model: rejects non-symmetric or unusable airframes", "[planner][qfm]") {
  using S = QuadFaultModelStatus;
  const Airframe a = test::paper_quadrotor();
  CHECK(quad_fault_model(a, 4).status == S::kNoSuchRotor);
  CHECK(quad_fault_model(a, -1).status == S::kNoSuchRotor);
  Airframe b = a;
  b.rotors[1].position_B.x() += 0.01;  // arm no longer at 90 deg
  CHECK(quad_fault_model(b, 3).status == S::kNotSymmetricQuadrotor);
  Airframe c = a;
  c.rotors[2].axis_B = Vec3(0.1, 0, 1).normalized();  // tilted rotor
  CHECK(quad_fault_model(c, 3).status == S::kNotSymmetricQuadrotor);
  Airframe d = a;
  d.rotors[0].spin = Spin::kCCW;  // spins no longer alternate
  CHECK(quad_fault_model(d, 3).status == S::kNotSymmetricQuadrotor);
  Airframe e = a;
  e.rotors.push_back(e.rotors[0]);  // five rotors
  CHECK(quad_fault_model(e, 3).status == S::kNotSymmetricQuadrotor);
  Airframe f = a;
  f.body.inertia(0, 1) = f.body.inertia(1, 0) = 1e-4;  // product of inertia
  CHECK(quad_fault_model(f, 3).status == S::kNotSymmetricQuadrotor);
  Airframe g = test::x_quadrotor();
  g.body.inertia(0, 0) = 5e-3;  // I_xx != I_yy in B -> products of inertia in the rotated P
  CHECK(quad_fault_model(g, 0).status == S::kNotSymmetricQuadrotor);
  // Cannot hover on three rotors: F1 = F3 = m g / 2 needed at phi_PE = 0 (hand derivation).
  Airframe h = a;
  for (Rotor& r : h.rotors) r.command_max = 0.49 * h.weight();
  const QuadFaultModelResult rh = quad_fault_model(h, 3);
  CHECK(rh.status == S::kCannotHover);
  CHECK_FALSE(rh.message.empty());
  for (Rotor& r : h.rotors) r.command_max = 0.51 * h.weight();
  CHECK(quad_fault_model(h, 3).status == S::kOk);
  Airframe k = a;
  k.body.drag_yaw = 0;  // no yaw drag: r never settles
  CHECK(quad_fault_model(k, 3).status == S::kCannotHover);
}

TEST_CASE("Presets '+' and X (data/airframes): same PE and range for every failed rotor", "[planner][qfm][pe]") {
  // Source: quadrotor_paper_x.toml is Table 1 with the arms rotated by 45 deg about z_B, so the
  // paper-frame model (and everything computed from it) must not depend on the layout; a lost
  // rotor whose neighbours spin CCW is the mirror image (b < 0, r_PE < 0, same |r_PE| and thrusts).
  const Airframe plus = load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/quadrotor_paper.toml");
  const Airframe xl = load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/quadrotor_paper_x.toml");
  const QuadFaultModel ref = quad_fault_model(plus, 3).model;
  for (int f = 0; f < 4; ++f) {
    for (const Airframe* a : {&plus, &xl}) {
      const QuadFaultModelResult r = quad_fault_model(*a, f);
      INFO(a->name << ", failed rotor index " << f << ": " << r.message);
      REQUIRE(r);
      check_mapping(*a, f);
      const QuadFaultModel& q = r.model;
      CHECK(std::abs(q.b) == Approx(ref.b).epsilon(1e-12));
      CHECK(q.Fmax == Approx(ref.Fmax).epsilon(1e-12));
      const PeRange rg = pe_phi_range(q), rg0 = pe_phi_range(ref);
      REQUIRE(rg);
      CHECK(rg.phi_max == Approx(rg0.phi_max).epsilon(1e-12));
      CHECK(rg.phi_max_paper == Approx(rg0.phi_max_paper).epsilon(1e-12));
      for (double phi : {0.0, 0.4, 0.9}) {
        const PeriodicEquilibrium pe = periodic_equilibrium(q, phi), pe0 = periodic_equilibrium(ref, phi);
        REQUIRE(pe);
        CHECK(std::abs(pe.r) == Approx(pe0.r).epsilon(1e-12));
        CHECK(pe.r * q.b > 0);  // r_PE has the sign of b (mirror image)
        for (int k = 0; k < 3; ++k) CHECK(pe.F[static_cast<size_t>(k)] == Approx(pe0.F[static_cast<size_t>(k)]).epsilon(1e-12));
        CHECK(pe.radius_drag == Approx(pe0.radius_drag).epsilon(1e-12));
      }
    }
  }
}
