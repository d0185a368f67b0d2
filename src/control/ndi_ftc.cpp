#include "ftmr/control/ndi_ftc.hpp"
#include "ftmr/core/validation.hpp"

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace ftmr {
namespace {

bool positive(double v) { return std::isfinite(v) && v > 0; }

bool fail(std::string* why, const char* key, const char* expected, double got) {
  if (why) {
    std::ostringstream s;
    s << key << ": expected " << expected << ", got " << got;
    *why = s.str();
  }
  return false;
}

inline double sgn(double s) noexcept { return s > 0 ? 1.0 : (s < 0 ? -1.0 : 0.0); }

}  // namespace

// ---------------------------------------------------------------- option validation

bool PdGains::IsValid(std::string* why) const {
  if (!positive(kp_attitude)) return fail(why, "kp_attitude", "> 0", kp_attitude);
  if (!positive(kd_attitude)) return fail(why, "kd_attitude", "> 0", kd_attitude);
  if (!positive(kp_altitude)) return fail(why, "kp_altitude", "> 0", kp_altitude);
  if (!positive(kd_altitude)) return fail(why, "kd_altitude", "> 0", kd_altitude);
  return true;
}

bool SmcGains::IsValid(std::string* why) const {
  if (!positive(k_attitude)) return fail(why, "k_attitude", "> 0", k_attitude);
  if (!positive(lambda_attitude)) return fail(why, "lambda_attitude", "> 0", lambda_attitude);
  if (!positive(k_altitude)) return fail(why, "k_altitude", "> 0", k_altitude);
  if (!positive(lambda_altitude)) return fail(why, "lambda_altitude", "> 0", lambda_altitude);
  if (!positive(boundary_layer)) return fail(why, "boundary_layer", "> 0", boundary_layer);
  return true;
}

bool BscGains::IsValid(std::string* why) const {
  if (!positive(k_attitude)) return fail(why, "k_attitude", "> 0", k_attitude);
  if (!positive(k_altitude)) return fail(why, "k_altitude", "> 0", k_altitude);
  if (!positive(c1_attitude)) return fail(why, "c1_attitude", "> 0", c1_attitude);
  if (!positive(c1_altitude)) return fail(why, "c1_altitude", "> 0", c1_altitude);
  if (!positive(filter_bandwidth)) return fail(why, "filter_bandwidth", "> 0", filter_bandwidth);
  return true;
}

bool NdiFtcOptions::IsValid(std::string* why) const {
  if (!IsMemberValid(pd, "pd", why) || !IsMemberValid(smc, "smc", why) || !IsMemberValid(bsc, "bsc", why)) return false;
  if (!(singular_tolerance > 0 && singular_tolerance < 1))
    return fail(why, "singular_tolerance", "in (0, 1)", singular_tolerance);
  if (!(altitude_weight > 0 && altitude_weight <= 1))
    return fail(why, "altitude_weight", "in (0, 1]", altitude_weight);
  return true;
}

const char* to_string(ThrustAllocation a) noexcept {
  return a == ThrustAllocation::kLimitAware ? "limit_aware" : "unclipped";
}

const char* to_string(VirtualControl law) noexcept {
  switch (law) {
    case VirtualControl::kPD: return "PD";
    case VirtualControl::kSMC: return "SMC";
    case VirtualControl::kBSC: return "BSC";
  }
  return "?";
}

const char* to_string(NdiStatus s) noexcept {
  switch (s) {
    case NdiStatus::kOk: return "ok";
    case NdiStatus::kSingular: return "singular";
    case NdiStatus::kInvalidInput: return "invalid_input";
  }
  return "?";
}

bool IsValid(const QuadFaultModel& q, std::string* why) {
  if (!positive(q.m)) return fail(why, "m", "> 0 (kg)", q.m);
  if (!positive(q.g)) return fail(why, "g", "> 0 (m/s^2)", q.g);
  if (!positive(q.l)) return fail(why, "l", "> 0 (m)", q.l);
  if (!positive(q.Ix)) return fail(why, "Ix", "> 0 (kg m^2)", q.Ix);
  if (!positive(q.Iy)) return fail(why, "Iy", "> 0 (kg m^2)", q.Iy);
  if (!positive(q.Iz)) return fail(why, "Iz", "> 0 (kg m^2)", q.Iz);
  if (!positive(q.Fmax)) return fail(why, "Fmax", "> 0 (N)", q.Fmax);
  if (!(std::isfinite(q.kt) && q.kt >= 0)) return fail(why, "kt", ">= 0 (N s/m)", q.kt);
  if (!(std::isfinite(q.kr) && q.kr >= 0)) return fail(why, "kr", ">= 0 (N m s/rad)", q.kr);
  if (!(std::isfinite(q.b) && q.b != 0)) return fail(why, "b", "finite and != 0 (m)", q.b);
  if (!std::isfinite(q.yaw_offset)) return fail(why, "yaw_offset", "finite (rad)", q.yaw_offset);
  int seen = 0;
  for (int k = 0; k < 4; ++k) {
    const int i = q.airframe_rotor[static_cast<size_t>(k)];
    if (i < 0 || i > 3 || (seen & (1 << i))) {
      std::ostringstream s;
      s << "airframe_rotor[" << k << "]: expected a permutation of 0..3, got " << i;
      return InvalidBecause(why, s.str());
    }
    seen |= 1 << i;
  }
  return true;
}

// ---------------------------------------------------------------- pure building blocks

PaperFrameState to_paper_frame(const QuadFaultModel& model, const State& x) noexcept {
  PaperFrameState X;
  X.z = x[kZ];
  X.v_z = x[kVz];
  if (model.yaw_offset == 0.0) {
    X.phi = x[kPhi];
    X.theta = x[kTheta];
    X.psi = x[kPsi];
    X.p = x[kP];
    X.q = x[kQ];
    X.r = x[kR];
    return X;
  }
  // R_WP = R_WB Rz(delta) (ZYX Euler, eq. (1)); w_P = Rz(delta)^T w_B.
  const double cf = std::cos(x[kPhi]), sf = std::sin(x[kPhi]);
  const double ct = std::cos(x[kTheta]), st = std::sin(x[kTheta]);
  const double cp = std::cos(x[kPsi]), sp = std::sin(x[kPsi]);
  Mat3 R;
  R << ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp,  //
      ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp,   //
      -st, sf * ct, cf * ct;
  const double cd = std::cos(model.yaw_offset), sd = std::sin(model.yaw_offset);
  Mat3 Rz;
  Rz << cd, -sd, 0, sd, cd, 0, 0, 0, 1;
  const Mat3 Rp = R * Rz;
  X.theta = -std::asin(std::fmax(-1.0, std::fmin(1.0, Rp(2, 0))));
  X.phi = std::atan2(Rp(2, 1), Rp(2, 2));
  X.psi = std::atan2(Rp(1, 0), Rp(0, 0));
  const Vec3 wB(x[kP], x[kQ], x[kR]);
  const Vec3 wP = Rz.transpose() * wB;
  X.p = wP.x();
  X.q = wP.y();
  X.r = wP.z();
  return X;
}

Vec3 output_rates(const PaperFrameState& X) noexcept {
  const double sf = std::sin(X.phi), cf = std::cos(X.phi), tt = std::tan(X.theta);
  return Vec3(X.p + X.q * sf * tt + X.r * cf * tt,  // eq. (10) row 1
              X.q * cf - X.r * sf,                  // row 2 (docs/papers.md Q1)
              X.v_z);                               // row 3
}

NdiTerms ndi_terms(const QuadFaultModel& q, const PaperFrameState& X) noexcept {
  const double sf = std::sin(X.phi), cf = std::cos(X.phi);
  const double ct = std::cos(X.theta), tt = std::tan(X.theta);
  const double p = X.p, qq = X.q, r = X.r;
  // Drift f(X) of (9) (with the exact Euler term (I_x - I_y) p q / I_z in r_dot).
  const Vec3 y_dot = output_rates(X);
  const double phi_dot = y_dot[0], theta_dot = y_dot[1];
  const double p_dot = -(q.Iz - q.Iy) * qq * r / q.Ix;
  const double q_dot = -(q.Ix - q.Iz) * p * r / q.Iy;
  const double r_dot = ((q.Ix - q.Iy) * p * qq - q.kr * r) / q.Iz;
  const double vz_dot = -q.kt * X.v_z / q.m - q.g;
  // Rows of J = dL/dX, X = [phi theta p q r z v_z].
  //   dL1/dphi   = (q cos(phi) - r sin(phi)) tan(theta)
  //   dL1/dtheta = (q sin(phi) + r cos(phi)) / cos^2(theta)
  //   dL1/d[p q r] = [1, sin(phi) tan(theta), cos(phi) tan(theta)]
  //   dL2/dphi   = -q sin(phi) - r cos(phi);   dL2/d[q r] = [cos(phi), -sin(phi)]
  //   dL3/dv_z   = 1
  const double j1_phi = (qq * cf - r * sf) * tt;
  const double j1_theta = (qq * sf + r * cf) / (ct * ct);
  const double j1_q = sf * tt, j1_r = cf * tt;
  const double j2_phi = -qq * sf - r * cf;
  NdiTerms t;
  t.jf[0] = j1_phi * phi_dot + j1_theta * theta_dot + p_dot + j1_q * q_dot + j1_r * r_dot;
  t.jf[1] = j2_phi * phi_dot + cf * q_dot - sf * r_dot;
  t.jf[2] = vz_dot;
  // h(X) columns: u_f -> r_dot += b/I_z, v_z_dot += cos(phi)cos(theta)/m;
  //               u_p -> p_dot += 1/I_x, r_dot += -2b/(l I_z);   u_q -> q_dot += 1/I_y.
  const double hr_f = q.b / q.Iz, hr_p = -2.0 * q.b / (q.l * q.Iz);
  t.jh << j1_r * hr_f, 1.0 / q.Ix + j1_r * hr_p, j1_q / q.Iy,  //
      -sf * hr_f, -sf * hr_p, cf / q.Iy,                        //
      cf * ct / q.m, 0.0, 0.0;
  return t;
}

Vec3 reduced_inputs(const QuadFaultModel& q, const Vec3& F) noexcept {
  return Vec3(F[0] + F[1] + F[2], q.l * F[1], q.l * (F[2] - F[0]));
}

Vec3 rotor_thrusts(const QuadFaultModel& q, const Vec3& u) noexcept {
  const double f2 = u[1] / q.l;
  const double dq = u[2] / q.l;
  return Vec3(0.5 * (u[0] - f2 - dq), f2, 0.5 * (u[0] - f2 + dq));
}

double yaw_torque(const QuadFaultModel& q, const Vec3& u) noexcept {
  return q.b * (u[0] - 2.0 * u[1] / q.l);
}

// ---------------------------------------------------------------- controller

NdiFtc::NdiFtc(const QuadFaultModel& model, const NdiFtcOptions& options)
    : model_(model), options_(options) {
  ValidateOrThrow(model_, "QuadFaultModel");
  ValidateOrThrow(options_, "NdiFtcOptions");
}

NdiOutput NdiFtc::compute(const State& x, const AttitudeReference& ref, double dt) noexcept {
  NdiOutput out;
  const QuadFaultModel& q = model_;
  const Vec3 hover(q.m * q.g, 0.0, 0.0);
  auto finish = [&](NdiStatus status, const Vec3& u) {
    out.status = status;
    out.u = u;
    out.u_r = yaw_torque(q, u);
    const Vec3 F = rotor_thrusts(q, u);
    out.thrust_paper << F[0], F[1], F[2], 0.0;
    for (int k = 0; k < 4; ++k) out.thrust_airframe[q.airframe_rotor[static_cast<size_t>(k)]] = out.thrust_paper[k];
    return out;
  };

  const double refs[9] = {ref.phi, ref.phi_dot, ref.phi_ddot, ref.theta, ref.theta_dot,
                          ref.theta_ddot, ref.z, ref.z_dot, ref.z_ddot};
  bool finite = x.allFinite() && std::isfinite(dt) && dt > 0;
  for (double v : refs) finite = finite && std::isfinite(v);
  if (!finite) return finish(NdiStatus::kInvalidInput, hover);

  const PaperFrameState X = to_paper_frame(q, x);
  const Vec3 y(X.phi, X.theta, X.z);
  const Vec3 y_dot = output_rates(X);
  const Vec3 yd(ref.phi, ref.theta, ref.z);
  const Vec3 yd_dot(ref.phi_dot, ref.theta_dot, ref.z_dot);
  const Vec3 yd_ddot(ref.phi_ddot, ref.theta_ddot, ref.z_ddot);
  const Vec3 e = yd - y;
  const Vec3 e_dot = yd_dot - y_dot;
  out.error = e;
  out.error_rate = e_dot;

  // Virtual control nu (eq. (13), Table A.6).
  Vec3 nu = Vec3::Zero();
  switch (options_.law) {
    case VirtualControl::kPD: {
      const PdGains& g = options_.pd;
      const Vec3 kp(g.kp_attitude, g.kp_attitude, g.kp_altitude);
      const Vec3 kd(g.kd_attitude, g.kd_attitude, g.kd_altitude);
      nu = yd_ddot + kd.cwiseProduct(e_dot) + kp.cwiseProduct(e);
      break;
    }
    case VirtualControl::kSMC: {
      const SmcGains& g = options_.smc;
      const Vec3 k(g.k_attitude, g.k_attitude, g.k_altitude);
      const Vec3 lam(g.lambda_attitude, g.lambda_attitude, g.lambda_altitude);
      for (int j = 0; j < 3; ++j) {
        const double s = g.surface == SmcSurface::kPaper ? e_dot[j] + lam[j] * e[j] : e[j] + lam[j] * e_dot[j];
        const double sw = g.switching == SmcSwitch::kSign ? sgn(s) : std::tanh(s / g.boundary_layer);
        nu[j] = yd_ddot[j] + lam[j] * e_dot[j] + k[j] * sw;
      }
      break;
    }
    case VirtualControl::kBSC: {
      const BscGains& g = options_.bsc;
      const Vec3 k(g.k_attitude, g.k_attitude, g.k_altitude);
      const Vec3 c1(g.c1_attitude, g.c1_attitude, g.c1_altitude);
      const Vec3 alpha = yd_dot + c1.cwiseProduct(e);  // virtual (rate) control
      if (!g.use_command_filter) {
        const Vec3 alpha_dot = yd_ddot + c1.cwiseProduct(e_dot);
        nu = alpha_dot + k.cwiseProduct(alpha - y_dot) + e;
        break;
      }
      if (!filter_initialised_) {
        filter_alpha_ = alpha;
        filter_initialised_ = true;
      }
      // alpha_c' = omega (alpha - alpha_c); exact ZOH update over dt afterwards.
      const double w = g.filter_bandwidth;
      const Vec3 alpha_c = filter_alpha_;
      const Vec3 alpha_c_dot = w * (alpha - alpha_c);
      nu = alpha_c_dot + k.cwiseProduct(alpha_c - y_dot) + e;
      filter_alpha_ = alpha + (alpha_c - alpha) * std::exp(-w * dt);
      break;
    }
  }
  out.nu = nu;

  // NDI (12): u = (J h)^-1 (nu - J f).
  const NdiTerms t = ndi_terms(q, X);
  const double det = t.jh.determinant();
  const double scale = t.jh.row(0).norm() * t.jh.row(1).norm() * t.jh.row(2).norm();
  if (!std::isfinite(det) || !(std::abs(det) > options_.singular_tolerance * scale))
    return finish(NdiStatus::kSingular, hover);
  const Vec3 u = t.jh.inverse() * (nu - t.jf);
  if (!u.allFinite()) return finish(NdiStatus::kSingular, hover);
  if (options_.allocation == ThrustAllocation::kLimitAware) {
    const Vec3 F0 = rotor_thrusts(q, u);
    if ((F0.array() < 0).any() || (F0.array() > q.Fmax).any()) {
      out.demand_excess = std::max((F0.array() - q.Fmax).maxCoeff(), (-F0.array()).maxCoeff());
      // min |W (M F - c)|^2 over 0 <= F <= F_max, M = J h A (A: eq. (5), u = A F), c = nu - J f,
      // W = diag(1, 1, altitude_weight). M is invertible (det A = 2 l^2, J h checked above), so
      // every reduced normal matrix is positive definite: each active set (F_i free, at 0 or at
      // F_max) has one candidate; the best feasible one is the global minimum (convex problem).
      Mat3 A;
      A << 1, 1, 1, 0, q.l, 0, -q.l, 0, q.l;
      const Vec3 w(1.0, 1.0, options_.altitude_weight);
      const Mat3 M = w.asDiagonal() * (t.jh * A);
      const Vec3 c = w.asDiagonal() * (nu - t.jf);
      const Mat3 N = M.transpose() * M;
      double best = std::numeric_limits<double>::infinity();
      Vec3 F_best = F0.cwiseMax(0.0).cwiseMin(q.Fmax);
      for (int set = 0; set < 27; ++set) {
        const int code[3] = {set % 3, (set / 3) % 3, set / 9};  // 0 free, 1 at 0, 2 at F_max
        Vec3 F = Vec3::Zero();
        for (int i = 0; i < 3; ++i) F[i] = code[i] == 2 ? q.Fmax : 0.0;
        // Normal equations of the free variables; fixed ones get identity rows.
        Mat3 K = Mat3::Identity();
        Vec3 rhs = F;
        const Vec3 g = M.transpose() * (c - M * F);
        for (int i = 0; i < 3; ++i) {
          if (code[i] != 0) continue;
          for (int k = 0; k < 3; ++k) K(i, k) = code[k] == 0 ? N(i, k) : 0.0;
          rhs[i] = g[i];
        }
        const Vec3 sol = K.partialPivLu().solve(rhs);
        bool ok = sol.allFinite();
        for (int i = 0; i < 3 && ok; ++i) ok = code[i] != 0 || (sol[i] >= 0 && sol[i] <= q.Fmax);
        if (!ok) continue;
        for (int i = 0; i < 3; ++i)
          if (code[i] == 0) F[i] = sol[i];
        const double cost = (M * F - c).squaredNorm();
        if (cost < best) {
          best = cost;
          F_best = F;
        }
      }
      return finish(NdiStatus::kOk, reduced_inputs(q, F_best));
    }
  }
  return finish(NdiStatus::kOk, u);
}

}  // namespace ftmr
