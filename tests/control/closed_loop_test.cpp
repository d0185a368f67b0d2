// Closed-loop tests: Table 1 quadrotor (data/airframes/quadrotor_paper.toml) with R4 lost,
// NDI FTC (PD/SMC/BSC) in the sim module's Simulator. Expected values name their source.
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "ftmr/control/closed_loop.hpp"
#include "ftmr/core/airframe_io.hpp"
#include "ftmr/planner/asmp.hpp"
#include "ftmr/planner/periodic_equilibrium.hpp"
#include "ftmr/sim/recorder.hpp"

#include <random>

using namespace ftmr;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

Airframe paper_quad() { return load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/quadrotor_paper.toml"); }

State fault_state(double phi0, double theta0, double z0 = 3.0) {
  State x = State::Zero();
  x[kZ] = z0;
  x[kPhi] = phi0;
  x[kTheta] = theta0;
  return x;
}

AttitudeReference level(double z) {
  AttitudeReference r;
  r.z = z;
  return r;
}

// Rest-to-rest quintic y0 -> y1 over [0, T]: s = 10 tau^3 - 15 tau^4 + 6 tau^5 (held after T).
void quintic(double y0, double y1, double T, double t, double* y, double* yd, double* ydd) {
  const double tau = std::fmin(std::fmax(t / T, 0.0), 1.0);
  const double s = tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
  const double sd = 30 * tau * tau * (1 - tau) * (1 - tau) / T;
  const double sdd = 60 * tau * (1 - tau) * (1 - 2 * tau) / (T * T);
  *y = y0 + (y1 - y0) * s;
  *yd = (t >= T) ? 0.0 : (y1 - y0) * sd;
  *ydd = (t >= T) ? 0.0 : (y1 - y0) * sdd;
}

// Closed form of e'' + kd e' + kp e = 0 with e(0) = e0, e'(0) = ed0 (both real and complex roots).
double second_order_response(double kp, double kd, double e0, double ed0, double t) {
  using C = std::complex<double>;
  const C disc = std::sqrt(C(kd * kd - 4 * kp, 0));
  const C l1 = (-kd + disc) / 2.0, l2 = (-kd - disc) / 2.0;
  // e = A exp(l1 t) + B exp(l2 t), A + B = e0, l1 A + l2 B = ed0.
  const C A = (ed0 - l2 * e0) / (l1 - l2);
  const C B = e0 - A;
  return (A * std::exp(l1 * t) + B * std::exp(l2 * t)).real();
}

}  // namespace

TEST_CASE("scenario I stand-alone: each FTC stabilises phi0 = 20 deg without crash", "[control][closed_loop]") {
  // Paper Section 5.1 / Table 3 scenario I: fault state phi0 ~ N(20 deg, 10 deg), theta0 = 0, level
  // reference phi_d = theta_d = 0, z_d = 3 m (docs/authors-code.md A11: 1 ms step, 10 s).
  // Paper Table 3 (mean over 100 MC runs, ~6 s window): PD 7.34 deg, SMC 6.80 deg, BSC 6.36 deg.
  // Here one run at the mean phi0 = 20 deg; RMSE over [0, 6] s is printed for comparison only.
  const Airframe a = paper_quad();
  struct Case {
    const char* name;
    NdiFtcOptions o;
  };
  std::vector<Case> cases;
  NdiFtcOptions pd;
  cases.push_back({"PD", pd});
  NdiFtcOptions smc;
  smc.law = VirtualControl::kSMC;
  cases.push_back({"SMC(paper sign)", smc});
  smc.smc = SmcGains::reference_code();
  cases.push_back({"SMC(code tanh)", smc});
  NdiFtcOptions bsc;
  bsc.law = VirtualControl::kBSC;
  cases.push_back({"BSC", bsc});
  for (const Case& c : cases) {
    ClosedLoopOptions lo;
    lo.duration = 10.0;
    lo.dt = 1e-3;
    lo.metrics_end = 6.0;
    const ClosedLoopReport r6 = run_closed_loop(a, c.o, fault_state(20 * kDeg, 0), constant_reference(level(3.0)), lo);
    lo.metrics_end = 5.0;
    const ClosedLoopReport r5 = run_closed_loop(a, c.o, fault_state(20 * kDeg, 0), constant_reference(level(3.0)), lo);
    lo.metrics_start = 9.0;
    lo.metrics_end = 10.0;
    const ClosedLoopReport tail = run_closed_loop(a, c.o, fault_state(20 * kDeg, 0), constant_reference(level(3.0)), lo);
    std::printf(
        "[scenario I, %-15s] RMSE [0,5] s %.3f deg, [0,6] s %.3f deg; max |e_phi|+|e_theta| %.2f deg; "
        "max |e_z| %.3f m; sat excess %.3f N, sat time (>1e-9 N) %.3f s over [0,6]; "
        "last-second max att err %.4f deg, max |e_z| %.4f m; status %s\n",
        c.name, r5.rmse_attitude_rad / kDeg, r6.rmse_attitude_rad / kDeg, r6.max_attitude_error_rad / kDeg,
        r6.max_altitude_error_m, r6.sat_excess_max_N, r6.sat_time_s, tail.max_attitude_error_rad / kDeg,
        tail.max_altitude_error_m, to_string(r6.status));
    INFO(c.name << ": " << r6.message);
    CHECK(r6.status == ClosedLoopStatus::kCompleted);  // no crash, no singular step in 10 s
    CHECK_FALSE(r6.crash_time_s.has_value());
    // Initial error included (upstream_grid.json definition): max >= |e_phi(0)| = 20 deg.
    CHECK(r6.max_attitude_error_rad >= 20 * kDeg - 1e-12);
    // Lemma 1 (asymptotic convergence once u stays in U): by the last second the attitude has
    // settled to within 1 deg of the level reference.
    CHECK(tail.max_attitude_error_rad < 1.0 * kDeg);
  }
}

TEST_CASE("tracking a smooth quintic reference (ASMP-like, 20 -> 40 deg in 1 s) converges", "[control][closed_loop]") {
  // Lemma 1: with a smooth reference and u in U the error converges. Reference: rest-to-rest
  // quintic phi 20 -> 40 deg (the released code's ASMP: phi_PE = 40 deg, T = 1 s), theta_d = 0, z_d = 3.
  const Airframe a = paper_quad();
  const ReferenceFn ref = [](double t, const State&) {
    AttitudeReference r;
    quintic(20 * kDeg, 40 * kDeg, 1.0, t, &r.phi, &r.phi_dot, &r.phi_ddot);
    r.z = 3.0;
    return r;
  };
  struct Case {
    const char* name;
    NdiFtcOptions o;
    double tail_bound_deg;
  };
  std::vector<Case> cases;
  NdiFtcOptions o;
  cases.push_back({"PD", o, 0.05});
  o.law = VirtualControl::kSMC;
  o.smc = SmcGains::reference_code();
  cases.push_back({"SMC code tanh", o, 0.05});
  // Paper SMC (sign) at dt = 1 ms settles into a period-2 chattering cycle +-K in which the
  // switching term averages out; the remaining dynamics e'' = -lambda e' have a zero eigenvalue in e,
  // so e stalls instead of converging (observed ~0.4 deg). Only boundedness is asserted.
  o.smc = SmcGains::paper();
  cases.push_back({"SMC paper sign", o, 1.0});
  o.law = VirtualControl::kBSC;
  cases.push_back({"BSC", o, 0.05});
  for (const Case& c : cases) {
    const NdiFtcOptions& o_case = c.o;
    ClosedLoopOptions lo;
    lo.duration = 8.0;
    lo.metrics_end = 6.0;
    const ClosedLoopReport all = run_closed_loop(a, o_case, fault_state(20 * kDeg, 0), ref, lo);
    lo.metrics_start = 7.0;
    lo.metrics_end = 8.0;
    const ClosedLoopReport tail = run_closed_loop(a, o_case, fault_state(20 * kDeg, 0), ref, lo);
    std::printf(
        "[quintic 20->40 deg, %-14s] RMSE [0,6] s %.3f deg; max att err %.3f deg; sat excess %.4f N, "
        "sat time %.3f s; last-second max att err %.2e deg, |e_z| %.2e m\n",
        c.name, all.rmse_attitude_rad / kDeg, all.max_attitude_error_rad / kDeg, all.sat_excess_max_N,
        all.sat_time_s, tail.max_attitude_error_rad / kDeg, tail.max_altitude_error_m);
    CHECK(all.status == ClosedLoopStatus::kCompleted);
    INFO(c.name);
    CHECK(tail.max_attitude_error_rad < c.tail_bound_deg * kDeg);
    CHECK(tail.max_altitude_error_m < 0.01);
  }
}

TEST_CASE("planner ASMP (eq. 25-27) to phi_PE = 40 deg reaches the periodic equilibrium", "[control][closed_loop]") {
  // Reference: planner make_asmp (rest-to-rest from the fault state, T = 1 s as in the authors'
  // code), theta_d = 0, z_d = z0. Oracle: the authors' stored PE yaw rate for phi_PE = 40 deg,
  // r_PE = 4.8944 rad/s (docs/authors-code.md A18, list for 0, 10, ..., 70 deg), and
  // q_PE = r_PE tan(phi_PE) (eq. (18)); cross-checked with the planner's eq. (21) root.
  const Airframe a = paper_quad();
  const AsmpTrajectory traj = make_asmp(0.0, 1.0, RollInitial{20 * kDeg, 0, 0}, 40 * kDeg);
  const ReferenceFn ref = [traj](double t, const State&) { return traj.reference(t, 3.0); };
  for (VirtualControl law : {VirtualControl::kPD, VirtualControl::kSMC, VirtualControl::kBSC}) {
    NdiFtcOptions o;
    o.law = law;
    if (law == VirtualControl::kSMC) o.smc = SmcGains::reference_code();
    ClosedLoopOptions lo;
    lo.duration = 8.0;
    const ClosedLoopReport r = run_closed_loop(a, o, fault_state(20 * kDeg, 0), ref, lo);
    REQUIRE(r.status == ClosedLoopStatus::kCompleted);
    const double r_end = r.final_state[kR], q_end = r.final_state[kQ];
    std::printf("[ASMP 20->40 deg, %s] RMSE %.3f deg, sat excess %.4f N; r(8 s) = %.5f rad/s (stored 4.8944, "
                "eq. (21) %.5f), q(8 s) = %.5f (4.8944 tan 40 deg = %.5f)\n",
                to_string(law), r.rmse_attitude_rad / kDeg, r.sat_excess_max_N, r_end,
                pe_yaw_rate(quad_fault_model(a, 3).model, 40 * kDeg), q_end, 4.8944 * std::tan(40 * kDeg));
    INFO(to_string(law));
    CHECK(r_end == Approx(4.8944).epsilon(2e-5));  // stored value has 5 significant digits
    CHECK(q_end == Approx(4.8944 * std::tan(40 * kDeg)).epsilon(2e-5));
    CHECK(r.final_state[kPhi] == Approx(40 * kDeg).epsilon(1e-4));
  }
}

TEST_CASE("PD and ideal-BSC error dynamics follow their linear closed forms when unsaturated", "[control][closed_loop]") {
  // Appendix A, (A.1): with u in U, e'' = -K_D e' - K_P e (Table 2: K_P = K_D = 10 attitude,
  // K_P,z = 10, K_D,z = 1). Start at the periodic equilibrium phi_PE = 40 deg (planner, eq. (18)-(21):
  // q = q_PE, r = r_PE), whose gyroscopic load keeps u_p > 0 (F2 ~ 0.8 N), then step the reference
  // by +2 deg roll, +1 deg pitch, +0.1 m altitude. No rotor leaves [0, F_max]: checked below.
  const Airframe a = paper_quad();
  const PeriodicEquilibrium pe = periodic_equilibrium(quad_fault_model(a, 3).model, 40 * kDeg);
  REQUIRE(pe);
  AttitudeReference target;
  target.phi = 42 * kDeg;
  target.theta = 1 * kDeg;
  target.z = 3.1;
  State x0 = fault_state(40 * kDeg, 0.0, 3.0);
  x0[kQ] = pe.q;
  x0[kR] = pe.r;
  ClosedLoopOptions lo;
  lo.duration = 3.0;
  lo.dt = 1e-4;
  std::vector<double> ts;
  std::vector<Vec3> es;
  ClosedLoopHooks hooks;
  hooks.on_step = [&](const ClosedLoopStep& s) {
    ts.push_back(s.t);
    es.push_back(s.control->error);
  };
  const double e0[3] = {2 * kDeg, 1 * kDeg, 0.1};
  for (int variant = 0; variant < 2; ++variant) {
    NdiFtcOptions o;
    double kp[3] = {10, 10, 10}, kd[3] = {10, 10, 1};  // PD, Table 2
    if (variant == 1) {
      // Ideal backstepping (no command filter): e'' + (c1 + K) e' + (1 + c1 K) e = 0 (header
      // derivation), c1 = 22, K = 4 attitude / 1 altitude.
      o.law = VirtualControl::kBSC;
      o.bsc.use_command_filter = false;
      kp[0] = kp[1] = 1 + 22 * 4;
      kd[0] = kd[1] = 22 + 4;
      kp[2] = 1 + 22 * 1;
      kd[2] = 22 + 1;
    }
    ts.clear();
    es.clear();
    const ClosedLoopReport rep = run_closed_loop(a, o, x0, constant_reference(target), lo, hooks);
    REQUIRE(rep.status == ClosedLoopStatus::kCompleted);
    REQUIRE(rep.sat_excess_max_N == 0.0);  // unsaturated: (A.1) applies
    double worst[3] = {0, 0, 0};
    for (size_t i = 0; i < ts.size(); ++i)
      for (int j = 0; j < 3; ++j)
        worst[j] = std::fmax(worst[j], std::abs(es[i][j] - second_order_response(kp[j], kd[j], e0[j], 0.0, ts[i])));
    std::printf("[%s error dynamics, dt 1e-4] max |e - closed form|: phi %.2e rad, theta %.2e rad, z %.2e m\n",
                variant == 0 ? "PD" : "BSC ideal", worst[0], worst[1], worst[2]);
    // Zero-order hold of u over dt = 1e-4 s: deviation O(dt) relative to e0.
    INFO("variant " << variant);
    CHECK(worst[0] < 1e-3 * e0[0]);
    CHECK(worst[1] < 1e-3 * e0[1]);
    CHECK(worst[2] < 1e-3 * e0[2]);
  }
  // Sanity of the PD comparison itself: at t = 1 s the closed form has decayed but is not ~0.
  CHECK(std::abs(second_order_response(10, 10, e0[0], 0, 1.0)) > 0.2 * e0[0]);
}

TEST_CASE("reported metrics equal an independent recomputation from the step hook", "[control][closed_loop]") {
  const Airframe a = paper_quad();
  NdiFtcOptions o;
  o.law = VirtualControl::kSMC;
  ClosedLoopOptions lo;
  lo.duration = 2.0;
  lo.dt = 2e-3;
  lo.metrics_start = 0.5;
  lo.metrics_end = 1.5;
  lo.excess_threshold = 1e-6;
  double sum = 0, max_att = 0, max_exc = 0, sat_time = 0;
  long n = 0;
  ClosedLoopHooks hooks;
  Recorder rec(4, 1001);
  hooks.recorder = &rec;
  hooks.on_step = [&](const ClosedLoopStep& s) {
    if (s.t < 0.5 - 1e-12 || s.t > 1.5 + 1e-12) return;
    const Vec3& e = s.control->error;
    sum += e[0] * e[0] + e[1] * e[1];
    max_att = std::fmax(max_att, std::abs(e[0]) + std::abs(e[1]));
    ++n;
    // Excess recomputed from the commanded thrusts: max over R1..R3 of max(0, F - F_max, -F).
    double ex = 0;
    for (int i = 0; i < 3; ++i)
      ex = std::fmax(ex, std::fmax(0.0, std::fmax(s.control->thrust_paper[i] - 12.57642, -s.control->thrust_paper[i])));
    CHECK(ex == Approx(s.excess_N).margin(1e-12));
    max_exc = std::fmax(max_exc, ex);
    if (ex > 1e-6) sat_time += 2e-3;
  };
  const ClosedLoopReport r = run_closed_loop(a, o, fault_state(25 * kDeg, -5 * kDeg), constant_reference(level(3.0)), lo, hooks);
  REQUIRE(r.status == ClosedLoopStatus::kCompleted);
  // Hook sees steps k = 0..N-1; the report also includes the final sample t = 2.0 only if in the
  // window (it is not: 2.0 > 1.5), so both use samples t_k in [0.5, 1.5]: 501 of them.
  CHECK(r.window_samples == 501);
  CHECK(n == 501);
  CHECK(r.rmse_attitude_rad == Approx(std::sqrt(sum / n)).epsilon(1e-12));
  CHECK(r.max_attitude_error_rad == Approx(max_att).epsilon(1e-12));
  CHECK(r.sat_excess_max_N == Approx(max_exc).margin(1e-12));
  CHECK(r.sat_time_s == Approx(sat_time).margin(1e-12));
  CHECK(r.steps == 1000);
  CHECK(rec.size() == 1000);
  const std::string tmp = "/tmp/ftmr_control_closed_loop_test.csv";
  rec.write_csv(tmp);
  std::ifstream in(tmp);
  long lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  CHECK(lines == 1001);  // header + one row per step
  std::remove(tmp.c_str());
}

TEST_CASE("crash detection: falling to the ground and options validation", "[control][closed_loop]") {
  const Airframe a = paper_quad();
  // From z = 0.2 m at v_z = -10 m/s the vehicle cannot stop: the largest upward acceleration is
  // (3 F_max - m g)/m = 2 g = 19.62 m/s^2 (F_max = m g), stopping distance 100 / (2 * 19.62) = 2.55 m
  // > 0.2 m. Even at that deceleration z = 0.2 - 10 t + 9.81 t^2 hits 0 at
  // t = (10 - sqrt(100 - 7.85)) / 19.62 = 0.0204 s (hand derivation): the crash is before 0.03 s.
  State x0 = fault_state(0, 0, 0.2);
  x0[kVz] = -10;
  ClosedLoopOptions lo;
  lo.duration = 1.0;
  const ClosedLoopReport r = run_closed_loop(a, NdiFtcOptions{}, x0, constant_reference(level(0.2)), lo);
  CHECK(r.status == ClosedLoopStatus::kCrashed);
  CHECK(r.crash_ground);
  CHECK_FALSE(r.crash_attitude);
  REQUIRE(r.crash_time_s.has_value());
  CHECK(*r.crash_time_s > 0.0);
  CHECK(*r.crash_time_s < 0.03);
  CHECK(r.t_end_s == *r.crash_time_s);

  ClosedLoopOptions bad;
  bad.dt = -1;
  CHECK_THROWS_WITH(run_closed_loop(a, NdiFtcOptions{}, x0, constant_reference(level(1)), bad), Catch::Contains("dt"));
  bad = ClosedLoopOptions{};
  bad.metrics_end = -1;
  CHECK_THROWS_WITH(run_closed_loop(a, NdiFtcOptions{}, x0, constant_reference(level(1)), bad),
                    Catch::Contains("metrics_end"));
  CHECK_THROWS_WITH(run_closed_loop(a, NdiFtcOptions{}, x0, ReferenceFn{}, ClosedLoopOptions{}),
                    Catch::Contains("reference"));
}

TEST_CASE("scenario I Monte Carlo (100 runs, phi0 ~ N(20 deg, 10 deg), seed 1) reproduces Table 3",
          "[control][closed_loop][mc]") {
  // Paper Table 3, scenario I, stand-alone FTC (docs/authors-code.md A20): mean attitude RMSE
  // PD 7.34 deg, SMC 6.80 deg, BSC 6.36 deg over a window of about 6 s (A12), 100 runs,
  // phi0 ~ N(20 deg, 10 deg), theta0 = 0, 1 ms, 10 s (A11). The SMC row is the authors' code
  // variant (s = e + lambda e_dot, tanh, A7); the paper's sign law is flown too but has no row.
  // Our draws (std::mt19937 seed 1) are not the authors', and the window is only "about" 6 s:
  // the means must agree within 15 %, about three standard errors of a 100-run mean (per-run sd
  // ~3 deg, printed below).
  const Airframe a = paper_quad();
  struct Case {
    const char* name;
    NdiFtcOptions o;
    double table3_deg;  ///< < 0: no Table 3 row
  };
  std::vector<Case> cases;
  NdiFtcOptions o;
  cases.push_back({"PD", o, 7.34});
  o.law = VirtualControl::kSMC;
  cases.push_back({"SMC paper sign", o, -1});
  o.smc = SmcGains::reference_code();
  cases.push_back({"SMC code tanh", o, 6.80});
  o.law = VirtualControl::kBSC;
  cases.push_back({"BSC", o, 6.36});
  for (const Case& c : cases) {
    std::mt19937 rng(1);
    std::normal_distribution<double> phi0(20.0, 10.0);
    double sum = 0, sum2 = 0, sum_sat = 0, sum_exc = 0;
    int crashes = 0;
    for (int run = 0; run < 100; ++run) {
      ClosedLoopOptions lo;
      lo.duration = 10.0;
      lo.metrics_end = 6.0;
      const ClosedLoopReport r = run_closed_loop(a, c.o, fault_state(phi0(rng) * kDeg, 0), constant_reference(level(3.0)), lo);
      const double rmse = r.rmse_attitude_rad / kDeg;
      sum += rmse;
      sum2 += rmse * rmse;
      sum_sat += r.sat_time_s;
      sum_exc += r.sat_excess_max_N;
      crashes += r.crash_time_s ? 1 : 0;
    }
    const double mean = sum / 100, sd = std::sqrt(std::fmax(0.0, (sum2 - 100 * mean * mean) / 99));
    std::printf("[MC scenario I, %-14s] mean RMSE [0,6] s %.3f deg (sd %.3f, std. error %.3f), mean sat time "
                "%.3f s, mean max excess %.3f N, crashes %d/100\n",
                c.name, mean, sd, sd / 10, sum_sat / 100, sum_exc / 100, crashes);
    INFO(c.name << ": mean RMSE " << mean << " deg, Table 3 " << c.table3_deg << " deg");
    CHECK(crashes == 0);  // every run is counted in Table 3's mean
    if (c.table3_deg > 0) CHECK(mean == Approx(c.table3_deg).epsilon(0.15));
  }
}

TEST_CASE("symmetry: losing rotor index 1 instead of R4 gives the same paper-frame run", "[control][closed_loop]") {
  // Index 1 (R2, ccw like R4) lost: quad_fault_model puts P at 180 deg yaw from B, and the "+"
  // airframe is symmetric under that rotation with spins preserved, so the same P-frame initial
  // state must give the same P-frame trajectory (independent computation: the R4 run), up to
  // round-off of the frame conversion. B-frame roll/pitch of the same P state are negated.
  const Airframe a = paper_quad();
  for (VirtualControl law : {VirtualControl::kPD, VirtualControl::kBSC}) {
    NdiFtcOptions o;
    o.law = law;
    ClosedLoopOptions lo;
    lo.duration = 3.0;
    const ClosedLoopReport r4 = run_closed_loop(a, o, fault_state(20 * kDeg, 5 * kDeg), constant_reference(level(3.0)), lo);
    lo.failed_rotor = 1;
    const ClosedLoopReport r2 = run_closed_loop(a, o, fault_state(-20 * kDeg, -5 * kDeg), constant_reference(level(3.0)), lo);
    INFO(to_string(law));
    REQUIRE(r4.status == ClosedLoopStatus::kCompleted);
    REQUIRE(r2.status == ClosedLoopStatus::kCompleted);
    CHECK(r2.rmse_attitude_rad == Approx(r4.rmse_attitude_rad).epsilon(1e-9));
    CHECK(r2.sat_excess_max_N == Approx(r4.sat_excess_max_N).epsilon(1e-9));
    CHECK(r2.final_state[kPhi] == Approx(-r4.final_state[kPhi]).margin(1e-9));
    CHECK(r2.final_state[kR] == Approx(r4.final_state[kR]).epsilon(1e-9));
  }
}

TEST_CASE("robustness smoke test: +10 % mass and inertia error in the controller model", "[control][closed_loop]") {
  // Not from the paper: a model-mismatch smoke test. The NDI no longer cancels (9) exactly, so only
  // "no crash and the attitude settles near the level reference" is asserted (scenario I set-up).
  const Airframe a = paper_quad();
  QuadFaultModel wrong = quad_fault_model(a, 3).model;
  wrong.m *= 1.1;
  wrong.Ix *= 1.1;
  wrong.Iy *= 1.1;
  wrong.Iz *= 0.9;
  for (VirtualControl law : {VirtualControl::kPD, VirtualControl::kSMC, VirtualControl::kBSC}) {
    NdiFtcOptions o;
    o.law = law;
    if (law == VirtualControl::kSMC) o.smc = SmcGains::reference_code();
    ClosedLoopOptions lo;
    lo.duration = 10.0;
    lo.controller_model = wrong;
    lo.metrics_start = 9.0;
    const ClosedLoopReport r = run_closed_loop(a, o, fault_state(20 * kDeg, 0), constant_reference(level(3.0)), lo);
    std::printf("[mismatch +10 %%, %s] status %s, last-second max att err %.3f deg, max |e_z| %.3f m\n",
                to_string(law), to_string(r.status), r.max_attitude_error_rad / kDeg, r.max_altitude_error_m);
    INFO(to_string(law) << ": " << r.message);
    CHECK(r.status == ClosedLoopStatus::kCompleted);
    CHECK(r.max_attitude_error_rad < 2 * kDeg);
  }
  ClosedLoopOptions bad;
  QuadFaultModel other = quad_fault_model(a, 0).model;
  bad.controller_model = other;
  CHECK_THROWS_WITH(run_closed_loop(a, NdiFtcOptions{}, fault_state(0, 0), constant_reference(level(3.0)), bad),
                    Catch::Contains("controller_model"));
}

TEST_CASE("hooks.stop ends the run at the sample exactly like a shorter duration", "[control][closed_loop]") {
  // Independent computation: the same loop with duration = the stop sample's time. The step
  // sequence up to t_k does not depend on what happens after it, so every figure must be equal
  // bit for bit (samples 0..k in both; no step from t_k).
  const Airframe a = paper_quad();
  NdiFtcOptions o;
  o.law = VirtualControl::kBSC;  // stateful (command filter): the strictest case
  ClosedLoopOptions lo;
  lo.duration = 3.0;
  lo.dt = 2e-3;
  Recorder rec_stop(4, 2000), rec_short(4, 2000);
  ClosedLoopHooks stop;
  stop.recorder = &rec_stop;
  long calls = 0;
  stop.stop = [&](double t, const State& x) {
    ++calls;
    return t >= 1.2 - 1e-9 && x[kZ] > 0;  // first sample at t = 1.2 s (k = 600)
  };
  const ClosedLoopReport rs =
      run_closed_loop(a, o, fault_state(25 * kDeg, -5 * kDeg), constant_reference(level(3.0)), lo, stop);
  ClosedLoopOptions ls = lo;
  ls.duration = 1.2;
  ClosedLoopHooks short_hooks;
  short_hooks.recorder = &rec_short;
  const ClosedLoopReport rr =
      run_closed_loop(a, o, fault_state(25 * kDeg, -5 * kDeg), constant_reference(level(3.0)), ls, short_hooks);
  CHECK(rs.stopped_early);
  CHECK_FALSE(rr.stopped_early);
  CHECK(rs.status == ClosedLoopStatus::kCompleted);
  CHECK(calls == 601);  // samples k = 0..600
  CHECK(rs.steps == 600);
  CHECK(rs.steps == rr.steps);
  CHECK(rs.t_end_s == rr.t_end_s);
  CHECK(rs.window_samples == rr.window_samples);
  CHECK(rs.rmse_attitude_rad == rr.rmse_attitude_rad);
  CHECK(rs.max_attitude_error_rad == rr.max_attitude_error_rad);
  CHECK(rs.sat_excess_max_N == rr.sat_excess_max_N);
  CHECK(rs.final_state == rr.final_state);
  CHECK(rec_stop.size() == rec_short.size());
  // A predicate that never fires changes nothing against a run without one.
  ClosedLoopHooks never;
  never.stop = [](double, const State&) { return false; };
  const ClosedLoopReport rn = run_closed_loop(a, o, fault_state(25 * kDeg, -5 * kDeg), constant_reference(level(3.0)), lo, never);
  const ClosedLoopReport rf = run_closed_loop(a, o, fault_state(25 * kDeg, -5 * kDeg), constant_reference(level(3.0)), lo);
  CHECK_FALSE(rn.stopped_early);
  CHECK(rn.final_state == rf.final_state);
  CHECK(rn.steps == 1500);
}
