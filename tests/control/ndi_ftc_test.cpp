// Tests of the NDI FTC (Nam et al. eq. (5), (6), (10)-(13)). Every expected value names its source.
#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

#include "ftmr/control/ndi_ftc.hpp"
#include "ftmr/core/airframe_io.hpp"
#include "ftmr/core/effectiveness.hpp"
#include "ftmr/sim/dynamics.hpp"
#include "ftmr/sim/simulator.hpp"

using namespace ftmr;

namespace {

Airframe paper_quad() { return load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/quadrotor_paper.toml"); }

QuadFaultModel model_for(const Airframe& a, int failed) {
  const QuadFaultModelResult r = quad_fault_model(a, failed);
  REQUIRE(r.status == QuadFaultModelStatus::kOk);
  return r.model;
}

State make_state(double z, double vz, double phi, double theta, double psi, double p, double q, double r) {
  State x = State::Zero();
  x[kZ] = z;
  x[kVx] = 0.4;
  x[kVy] = -0.3;
  x[kVz] = vz;
  x[kPhi] = phi;
  x[kTheta] = theta;
  x[kPsi] = psi;
  x[kP] = p;
  x[kQ] = q;
  x[kR] = r;
  return x;
}

// Body wrench of paper-frame inputs through the airframe's own effectiveness matrix (sim path).
Vec6 wrench_of(const Airframe& a, const NdiOutput& out) {
  const WrenchMap W = effectiveness(a);
  RotorVec F(4);
  for (int i = 0; i < 4; ++i) F[i] = out.thrust_airframe[i];
  return W * F;
}

}  // namespace

TEST_CASE("eq. (5) inverse reproduces u from F, eq. (6) equals the yaw row of (4)", "[control][ndi]") {
  const QuadFaultModel q = model_for(paper_quad(), 3);
  // Hand derivation, eq. (5) with l = 0.1 (Table 1): F = (3.1, 4.2, 5.3) N gives
  //   u_f = 3.1 + 4.2 + 5.3 = 12.6 N, u_p = 0.1 * 4.2 = 0.42 N m, u_q = 0.1 * (5.3 - 3.1) = 0.22 N m.
  const Vec3 F(3.1, 4.2, 5.3);
  const Vec3 u = reduced_inputs(q, F);
  CHECK(u[0] == Approx(12.6).epsilon(1e-15));
  CHECK(u[1] == Approx(0.42).epsilon(1e-14));
  CHECK(u[2] == Approx(0.22).epsilon(1e-13));
  const Vec3 F_back = rotor_thrusts(q, u);
  CHECK((F_back - F).norm() < 1e-14);
  // Eq. (4) last row with F4 = 0: u_r = b (F1 - F2 + F3) = 6.6e-3 * 4.2 = 0.02772 N m = eq. (6).
  CHECK(yaw_torque(q, u) == Approx(6.6e-3 * 4.2).epsilon(1e-13));
  // The airframe's effectiveness matrix (core) must give the same wrench: tau_x = u_p,
  // tau_y = u_q, tau_z = u_r, f_z = u_f (paper frame = body frame for R4 failed, yaw_offset 0).
  const WrenchMap W = effectiveness(paper_quad());
  RotorVec Fa(4);
  Fa << F[0], F[1], F[2], 0.0;
  const Vec6 w = W * Fa;
  CHECK(w[0] == Approx(u[1]).epsilon(1e-13));
  CHECK(w[1] == Approx(u[2]).epsilon(1e-13));
  CHECK(w[2] == Approx(yaw_torque(q, u)).epsilon(1e-13));
  CHECK(w[5] == Approx(u[0]).epsilon(1e-13));
}

TEST_CASE("L(X) of eq. (10), corrected row 2, matches the plant's Euler-angle rates", "[control][ndi]") {
  const Airframe a = paper_quad();
  const QuadFaultModel q = model_for(a, 3);
  const PlantParams plant(a.body);
  // Independent computation: sim::derivative() (eq. (2) as E(phi, theta) w). The printed row 2
  // q cos(phi) - r sin(theta) would differ here by r (sin(phi) - sin(theta)) = 3 * (0.5646 - 0.1987).
  const State x = make_state(3.0, -0.2, 0.6, 0.2, 0.7, 0.5, -1.1, 3.0);
  const State xd = derivative(plant, x, Vec6::Zero());
  const Vec3 L = output_rates(to_paper_frame(q, x));
  CHECK(L[0] == Approx(xd[kPhi]).epsilon(1e-14));
  CHECK(L[1] == Approx(xd[kTheta]).epsilon(1e-14));
  CHECK(L[2] == Approx(xd[kZ]).epsilon(1e-14));
}

TEST_CASE("J f + J h u equals d/dt L(X) along the plant's vector field", "[control][ndi]") {
  // Independent computation: central difference of L along the plant derivative (sim::derivative,
  // full Euler equations) with the wrench produced by u through the airframe's effectiveness.
  const Airframe a = paper_quad();
  for (int failed : {3, 0}) {  // R4 lost (yaw_offset 0) and R1 lost (P rotated from B)
    const QuadFaultModel q = model_for(a, failed);
    NdiFtc ftc(q);
    const PlantParams plant(a.body);
    const State x = make_state(3.0, 0.3, 0.35, -0.25, 1.2, 0.4, 0.9, -2.5);
    AttitudeReference ref;
    ref.phi = 0.5;
    ref.theta = 0.1;
    ref.z = 3.2;
    const NdiOutput out = ftc.compute(x, ref, 1e-3);
    REQUIRE(out.status == NdiStatus::kOk);
    const Vec6 w = wrench_of(a, out);
    const State xd = derivative(plant, x, w);
    const double eps = 1e-6;
    const Vec3 Lp = output_rates(to_paper_frame(q, x + eps * xd));
    const Vec3 Lm = output_rates(to_paper_frame(q, x - eps * xd));
    const Vec3 y_ddot_fd = (Lp - Lm) / (2 * eps);
    const NdiTerms t = ndi_terms(q, to_paper_frame(q, x));
    const Vec3 y_ddot = t.jf + t.jh * out.u;
    INFO("failed rotor " << failed << ": fd " << y_ddot_fd.transpose() << " vs " << y_ddot.transpose());
    CHECK((y_ddot - y_ddot_fd).norm() < 1e-6 * (1 + y_ddot_fd.norm()));
    // And (12): y_ddot = nu.
    CHECK((y_ddot - out.nu).norm() < 1e-9 * (1 + out.nu.norm()));
  }
}

TEST_CASE("NDI exactness in simulation: simulated y_ddot equals nu (eq. (12) cancels (9))", "[control][ndi]") {
  // Zero tracking error -> nu = y_d_ddot (all three laws, Table A.6). Second derivative of the
  // simulated outputs by the forward formula y''(0) = (2 y0 - 5 y1 + 4 y2 - y3) / h^2 + O(h^2)
  // (cubic through 4 equally spaced samples), command held over the 3 RK4 steps.
  const Airframe a = paper_quad();
  const double h = 2e-4;
  for (int failed : {3, 1}) {
    const QuadFaultModel q = model_for(a, failed);
    for (VirtualControl law : {VirtualControl::kPD, VirtualControl::kSMC, VirtualControl::kBSC}) {
      NdiFtcOptions o;
      o.law = law;
      NdiFtc ftc(q, o);
      INFO("law " << to_string(law) << ", failed rotor " << failed);
      // State with rates (gyroscopic and Jacobian terms active); reference chosen with zero error.
      // For rotor index 1 lost, P is B turned by 180 deg about z (R4 := index 1 on -y_P), so the
      // B-frame roll, pitch and rates p, q are negated to give the same P-frame state.
      const double sg = failed == 1 ? -1.0 : 1.0;
      const State x0 = make_state(3.0, 0.1, sg * 0.30, sg * 0.08, 0.4, sg * 0.2, sg * 2.0, 4.5);
      const PaperFrameState X0 = to_paper_frame(q, x0);
      const Vec3 yd0 = output_rates(X0);
      AttitudeReference ref;
      ref.phi = X0.phi;
      ref.phi_dot = yd0[0];
      ref.phi_ddot = 1.5;
      ref.theta = X0.theta;
      ref.theta_dot = yd0[1];
      ref.theta_ddot = -0.8;
      ref.z = X0.z;
      ref.z_dot = yd0[2];
      ref.z_ddot = 0.3;
      const NdiOutput out = ftc.compute(x0, ref, h);
      REQUIRE(out.status == NdiStatus::kOk);
      CHECK(out.error.norm() < 1e-15);
      CHECK(out.error_rate.norm() < 1e-15);
      // nu = y_d_ddot at zero error (Table A.6, PD and SMC rows). BSC with the command filter on
      // its first call: alpha_c = alpha = y_d_dot, alpha_c_dot = 0, so nu = K (alpha_c - y_dot) + e = 0
      // (header: the first call lacks the feed-forward).
      const Vec3 nu_expected = law == VirtualControl::kBSC ? Vec3::Zero() : Vec3(1.5, -0.8, 0.3);
      CHECK((out.nu - nu_expected).norm() < 1e-12);
      // Unclipped: the commanded thrusts are inside [0, F_max] (precondition of the comparison).
      for (int i = 0; i < 3; ++i) {
        REQUIRE(out.thrust_paper[i] > 0.0);
        REQUIRE(out.thrust_paper[i] < q.Fmax);
      }
      SimOptions so;
      so.dt = h;
      Simulator sim(a, so);
      sim.inject_failure(rotor_bit(failed), 0.0);
      sim.reset(x0);
      RotorVec cmd(4);
      for (int i = 0; i < 4; ++i) cmd[i] = out.thrust_airframe[i];
      Vec3 y[4];
      for (int k = 0; k < 4; ++k) {
        const PaperFrameState X = to_paper_frame(q, sim.state());
        y[k] = Vec3(X.phi, X.theta, X.z);
        if (k < 3) REQUIRE(sim.step(cmd));
      }
      CHECK(sim.max_excess() == 0.0);
      const Vec3 y_ddot = (2 * y[0] - 5 * y[1] + 4 * y[2] - y[3]) / (h * h);
      INFO("law " << to_string(law) << ", failed " << failed << ": simulated " << y_ddot.transpose()
                  << " vs nu " << out.nu.transpose());
      CHECK((y_ddot - out.nu).norm() < 2e-4);
    }
  }
}

TEST_CASE("NDI exactness away from zero error: PD, SMC and BSC nu reproduced by the plant", "[control][ndi]") {
  const Airframe a = paper_quad();
  const QuadFaultModel q = model_for(a, 3);
  const PlantParams plant(a.body);
  const State x0 = make_state(2.9, -0.1, 0.32, 0.05, 0.0, 0.1, 0.5, 2.0);
  AttitudeReference ref;
  ref.phi = 0.34;
  ref.theta = 0.04;
  ref.z = 2.95;
  for (VirtualControl law : {VirtualControl::kPD, VirtualControl::kSMC, VirtualControl::kBSC}) {
    NdiFtcOptions o;
    o.law = law;
    NdiFtc ftc(q, o);
    const NdiOutput out = ftc.compute(x0, ref, 1e-3);
    REQUIRE(out.status == NdiStatus::kOk);
    // y_ddot of the plant (central difference of L along sim::derivative) = nu.
    const State xd = derivative(plant, x0, wrench_of(a, out));
    const double eps = 1e-6;
    const Vec3 fd = (output_rates(to_paper_frame(q, x0 + eps * xd)) - output_rates(to_paper_frame(q, x0 - eps * xd))) / (2 * eps);
    INFO(to_string(law) << ": " << fd.transpose() << " vs " << out.nu.transpose());
    CHECK((fd - out.nu).norm() < 1e-6 * (1 + out.nu.norm()));
  }
}

TEST_CASE("virtual controls follow Table A.6 by hand", "[control][ndi]") {
  const QuadFaultModel q = model_for(paper_quad(), 3);
  State x = State::Zero();
  x[kZ] = 3.0;
  // Rates zero, level: y_dot = 0. Reference: e = (0.1, -0.2, 0.5), e_dot = (0.3, 0.0, -0.4).
  AttitudeReference ref;
  ref.phi = 0.1;
  ref.phi_dot = 0.3;
  ref.theta = -0.2;
  ref.z = 3.5;
  ref.z_dot = -0.4;
  ref.z_ddot = 0.25;
  {
    NdiFtc ftc(q);  // PD, Table 2: nu = yd_ddot + K_D e_dot + K_P e
    const NdiOutput out = ftc.compute(x, ref, 1e-3);
    CHECK(out.nu[0] == Approx(10 * 0.3 + 10 * 0.1));
    CHECK(out.nu[1] == Approx(10 * -0.2));
    CHECK(out.nu[2] == Approx(0.25 + 1 * -0.4 + 10 * 0.5));
  }
  {
    NdiFtcOptions o;  // SMC paper: s = e_dot + lambda e, nu = yd_ddot + lambda e_dot + K sign(s)
    o.law = VirtualControl::kSMC;
    NdiFtc ftc(q, o);
    const NdiOutput out = ftc.compute(x, ref, 1e-3);
    CHECK(out.nu[0] == Approx(0.5 * 0.3 + 10 * 1));   // s = 0.3 + 0.05 > 0
    CHECK(out.nu[1] == Approx(10 * -1.0));            // s = -0.1 < 0
    CHECK(out.nu[2] == Approx(0.25 + 1 * -0.4 + 3 * 1));  // s = -0.4 + 0.5 > 0
    o.smc = SmcGains::reference_code();  // s = e + lambda e_dot, tanh(s)
    NdiFtc ftc2(q, o);
    const NdiOutput out2 = ftc2.compute(x, ref, 1e-3);
    CHECK(out2.nu[0] == Approx(0.5 * 0.3 + 10 * std::tanh(0.1 + 0.5 * 0.3)));
    CHECK(out2.nu[1] == Approx(10 * std::tanh(-0.2)));
    CHECK(out2.nu[2] == Approx(0.25 - 0.4 + 3 * std::tanh(0.5 - 0.4)));
  }
  {
    NdiFtcOptions o;  // BSC first call: filter initialised at alpha, so alpha_c_dot = 0 and
    o.law = VirtualControl::kBSC;  // nu = K (alpha - y_dot) + e, alpha = yd_dot + c1 e.
    NdiFtc ftc(q, o);
    const NdiOutput out = ftc.compute(x, ref, 1e-3);
    CHECK(out.nu[0] == Approx(4 * (0.3 + 22 * 0.1) + 0.1));
    CHECK(out.nu[1] == Approx(4 * (22 * -0.2) - 0.2));
    CHECK(out.nu[2] == Approx(1 * (-0.4 + 22 * 0.5) + 0.5));
    // Second call, same inputs: alpha_c moved toward alpha... alpha is unchanged, so the
    // filter state equals alpha and nu is unchanged (first-order filter at its fixed point).
    const NdiOutput out2 = ftc.compute(x, ref, 1e-3);
    CHECK((out2.nu - out.nu).norm() < 1e-12);
    // After a step of alpha (new reference), alpha_c_dot = omega (alpha_new - alpha_old).
    AttitudeReference ref2 = ref;
    ref2.phi = 0.2;  // alpha_phi grows by 22 * 0.1 = 2.2
    const NdiOutput out3 = ftc.compute(x, ref2, 1e-3);
    const double alpha_old = 0.3 + 22 * 0.1;
    const double alpha_new = 0.3 + 22 * 0.2;
    CHECK(out3.nu[0] == Approx(100 * (alpha_new - alpha_old) + 4 * alpha_old + 0.2));
    // Ideal backstepping (no filter): nu = y_d_ddot + c1 e_dot + K (alpha - y_dot) + e.
    o.bsc.use_command_filter = false;
    NdiFtc ideal(q, o);
    const NdiOutput oi = ideal.compute(x, ref, 1e-3);
    CHECK(oi.nu[0] == Approx(22 * 0.3 + 4 * (0.3 + 22 * 0.1) + 0.1));
    CHECK(oi.nu[2] == Approx(0.25 + 22 * -0.4 + 1 * (-0.4 + 22 * 0.5) + 0.5));
  }
}

TEST_CASE("singular decoupling matrix gives a status and a finite fallback, never NaN", "[control][ndi]") {
  const QuadFaultModel q = model_for(paper_quad(), 3);
  NdiFtc ftc(q);
  State x = State::Zero();
  x[kZ] = 3;
  x[kPhi] = 3.14159265358979323846 / 2;  // cos(phi) cos(theta) = 0: row 3 of J h vanishes
  const NdiOutput out = ftc.compute(x, AttitudeReference{}, 1e-3);
  CHECK(out.status == NdiStatus::kSingular);
  CHECK(out.u.allFinite());
  CHECK(out.u[0] == Approx(q.m * q.g));  // documented hover fallback [m g, 0, 0]
  State bad = x;
  bad[kPhi] = std::nan("");
  CHECK(ftc.compute(bad, AttitudeReference{}, 1e-3).status == NdiStatus::kInvalidInput);
  CHECK(ftc.compute(State::Zero(), AttitudeReference{}, 0.0).status == NdiStatus::kInvalidInput);
}

TEST_CASE("bad configuration throws invalid_argument naming the key", "[control][ndi]") {
  const QuadFaultModel q = model_for(paper_quad(), 3);
  NdiFtcOptions o;
  o.pd.kd_attitude = -1;
  try {
    NdiFtc ftc(q, o);
    FAIL("expected std::invalid_argument");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("pd.kd_attitude") != std::string::npos);
  }
  NdiFtcOptions o2;
  o2.bsc.filter_bandwidth = 0;
  CHECK_THROWS_WITH(NdiFtc(q, o2), Catch::Contains("bsc.filter_bandwidth"));
  QuadFaultModel qb = q;
  qb.airframe_rotor = {{0, 1, 1, 3}};
  CHECK_THROWS_WITH(NdiFtc(qb), Catch::Contains("airframe_rotor"));
  qb = q;
  qb.l = 0;
  CHECK_THROWS_WITH(NdiFtc(qb), Catch::Contains("QuadFaultModel.l"));
}

TEST_CASE("thrusts map to airframe rotor indices with the lost rotor at 0 N", "[control][ndi]") {
  const Airframe a = paper_quad();
  for (int failed = 0; failed < 4; ++failed) {
    const QuadFaultModel q = model_for(a, failed);
    NdiFtc ftc(q);
    State x = State::Zero();
    x[kZ] = 3;
    x[kPhi] = 0.1;
    x[kR] = 2.0;
    const NdiOutput out = ftc.compute(x, AttitudeReference{0.2, 0, 0, 0.05, 0, 0, 3.0, 0, 0}, 1e-3);
    REQUIRE(out.status == NdiStatus::kOk);
    CHECK(out.thrust_airframe[failed] == 0.0);
    for (int k = 0; k < 4; ++k) CHECK(out.thrust_airframe[q.airframe_rotor[static_cast<size_t>(k)]] == out.thrust_paper[k]);
    // Sum of thrusts = u_f (eq. (5) row 1).
    CHECK(out.thrust_airframe.sum() == Approx(out.u[0]).epsilon(1e-13));
  }
}
