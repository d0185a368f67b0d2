#include "ftmr/analysis/min_thrust.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "ftmr/core/effectiveness.hpp"
#include "ftmr/core/validation.hpp"
#include "detail.hpp"

namespace ftmr::analysis {
namespace {

// Rows are Dynamic (always 4) with a fixed maximum: Eigen's JacobiSVD resizes internal vectors of
// the row count to min(rows, cols) when cols < rows (a quadrotor with one rotor lost: 4 x 3), which
// a fixed 4-row type cannot do (an Eigen assertion; silently wrong with NDEBUG). No heap use either way.
using BMap = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4, kMaxRotors>;
using PinvMap = Eigen::Matrix<double, Eigen::Dynamic, 4, 0, kMaxRotors, 4>;

std::string fmt_bad(const char* key, const char* cond, double got) {
  std::ostringstream s;
  s << key << ": expected " << cond << ", got " << got;
  return s.str();
}

void check_rotor_index(int failed_rotor, int n, const char* where) {
  if (failed_rotor < -1 || failed_rotor >= n) {
    std::ostringstream s;
    s << where << ": failed_rotor: expected -1 (none) or 0 <= index < " << n << ", got " << failed_rotor;
    throw std::invalid_argument(s.str());
  }
}

/// Pseudo-inverse of B~ (rows tau_x tau_y tau_z f_z of the healthy columns of W), scattered back to
/// n rows (failed rotor row = 0). Returns the numerical rank.
int thrust_pinv(const WrenchMap& W, int failed_rotor, double rank_tol, PinvMap& P) {
  const int n = static_cast<int>(W.cols());
  const int m = failed_rotor >= 0 ? n - 1 : n;
  BMap B(4, m);
  for (int i = 0, k = 0; i < n; ++i) {
    if (i == failed_rotor) continue;
    B.col(k).head<3>() = W.col(i).head<3>();
    B(3, k) = W(5, i);
    ++k;
  }
  // B = U S V^T (thin), B+ = V S^-1 U^T with singular values below rank_tol * s_max dropped.
  Eigen::JacobiSVD<BMap> svd(B, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& sv = svd.singularValues();
  const double smax = sv.size() > 0 ? sv(0) : 0.0;
  int rank = 0;
  PinvMap Pm = PinvMap::Zero(m, 4);
  for (int k = 0; k < sv.size(); ++k) {
    if (!(sv(k) > rank_tol * smax) || !(sv(k) > 0)) continue;
    ++rank;
    Pm.noalias() += (svd.matrixV().col(k) / sv(k)) * svd.matrixU().col(k).transpose();
  }
  P = PinvMap::Zero(n, 4);
  for (int i = 0, k = 0; i < n; ++i) {
    if (i == failed_rotor) continue;
    P.row(i) = Pm.row(k++);
  }
  return rank;
}

}  // namespace

const char* to_string(MinThrustStatus s) {
  switch (s) {
    case MinThrustStatus::kFinite: return "finite";
    case MinThrustStatus::kUnbounded: return "unbounded";
    case MinThrustStatus::kRankDeficient: return "rank_deficient";
  }
  return "unknown";
}

const char* to_string(HoverStatus s) {
  switch (s) {
    case HoverStatus::kWithinLimits: return "within_limits";
    case HoverStatus::kExceedsCommandMax: return "exceeds_command_max";
    case HoverStatus::kNegativeCommand: return "below_command_min";
    case HoverStatus::kRankDeficient: return "rank_deficient";
  }
  return "unknown";
}

bool MinThrustOptions::IsValid(std::string* why) const {
  if (!std::isfinite(q_max) || !(q_max > 0)) return InvalidBecause(why, fmt_bad("q_max", "finite and > 0 [N m]", q_max));
  if (!(rank_tolerance > 0 && rank_tolerance < 1))
    return InvalidBecause(why, fmt_bad("rank_tolerance", "in (0, 1)", rank_tolerance));
  if (!(n_tolerance >= 0 && n_tolerance < 1)) return InvalidBecause(why, fmt_bad("n_tolerance", "in [0, 1)", n_tolerance));
  return true;
}

MinThrustReport min_vertical_thrust(const WrenchMap& W, int failed_rotor, const MinThrustOptions& o) {
  ValidateOrThrow(o, "MinThrustOptions");
  const int n = static_cast<int>(W.cols());
  if (n < 1) throw std::invalid_argument("min_vertical_thrust: W: expected at least one column, got 0");
  check_rotor_index(failed_rotor, n, "min_vertical_thrust");
  if (!W.allFinite()) throw std::invalid_argument("min_vertical_thrust: W: expected finite entries");

  MinThrustReport r;
  r.failed_rotor = failed_rotor;
  PinvMap P;
  r.rank = thrust_pinv(W, failed_rotor, o.rank_tolerance, P);
  r.n = P.col(3);
  r.m_row_norms.resize(n);
  for (int i = 0; i < n; ++i) r.m_row_norms(i) = P.row(i).head<3>().norm();
  const int rows = failed_rotor >= 0 ? n - 1 : n;
  if (r.rank < 4) {
    r.status = MinThrustStatus::kRankDeficient;
    std::ostringstream s;
    s << "rank(B~) = " << r.rank << " < 4 (" << rows << " rotors): [q; v] is not reachable for every q";
    r.message = s.str();
    return r;
  }
  const double nmax = r.n.cwiseAbs().maxCoeff();
  const double mmax = r.m_row_norms.maxCoeff();
  double worst = 0.0;
  int worst_i = -1;
  for (int i = 0; i < n; ++i) {
    if (i == failed_rotor) continue;
    const double ni = r.n(i), mi = r.m_row_norms(i);
    const bool n_nonpos = !(ni > o.n_tolerance * nmax);
    const bool m_zero = !(mi > o.n_tolerance * mmax);
    if (n_nonpos) {
      if (m_zero && !(ni < -o.n_tolerance * nmax)) continue;  // row u_i == 0 for every (q, v)
      r.status = MinThrustStatus::kUnbounded;
      r.limiting_rotor = i;
      std::ostringstream s;
      s << "n_" << i << " = " << ni << " <= 0 with ||m_" << i << "|| = " << mi
        << ": no finite thrust keeps u_" << i << " >= 0 for every ||q|| <= q_max (eq. (10))";
      r.message = s.str();
      return r;
    }
    const double ratio = mi / ni;
    if (worst_i < 0 || ratio > worst) {
      worst = ratio;
      worst_i = i;
    }
  }
  r.status = MinThrustStatus::kFinite;
  r.min_thrust = o.q_max * worst;
  r.limiting_rotor = worst_i;
  r.message = "ok";
  return r;
}

MinThrustReport min_vertical_thrust(const Airframe& airframe, std::optional<int> failed_rotor,
                                    const MinThrustOptions& o) {
  detail::check_airframe(airframe, "min_vertical_thrust");
  const int j = detail::checked_rotor(failed_rotor, airframe.num_rotors(), "min_vertical_thrust");
  return min_vertical_thrust(effectiveness(airframe), j, o);
}

double thrust_loss(double theta) { return 1.0 - std::sin(theta); }

HoverCheckReport hover_command_check(const Airframe& airframe, std::optional<int> failed_rotor,
                                     const MinThrustOptions& o) {
  const MinThrustReport mt = min_vertical_thrust(airframe, failed_rotor, o);
  HoverCheckReport h;
  h.failed_rotor = mt.failed_rotor;
  h.weight = airframe.weight();
  if (mt.status == MinThrustStatus::kRankDeficient) {
    h.status = HoverStatus::kRankDeficient;
    h.message = mt.message;
    return h;
  }
  const int n = airframe.num_rotors();
  double umax = 0, umin = 0;
  bool over = false, under = false;
  for (int i = 0; i < n; ++i) {
    if (i == mt.failed_rotor) continue;
    const double hi = mt.n(i) * h.weight + o.q_max * mt.m_row_norms(i);
    const double lo = mt.n(i) * h.weight - o.q_max * mt.m_row_norms(i);
    const Rotor& rot = airframe.rotors[static_cast<size_t>(i)];
    if (h.max_rotor < 0 || hi > umax) { umax = hi; h.max_rotor = i; }
    if (h.min_rotor < 0 || lo < umin) { umin = lo; h.min_rotor = i; }
    over = over || hi > rot.command_max;
    under = under || lo < rot.command_min;
  }
  h.max_command = umax;
  h.min_command = umin;
  std::ostringstream s;
  if (under) {
    h.status = HoverStatus::kNegativeCommand;
    s << "worst-case command " << umin << " of rotor " << h.min_rotor << " below command_min";
  } else if (over) {
    h.status = HoverStatus::kExceedsCommandMax;
    s << "worst-case command " << umax << " of rotor " << h.max_rotor << " above command_max";
  } else {
    h.status = HoverStatus::kWithinLimits;
    s << "hover commands in [" << umin << ", " << umax << "] for every ||q|| <= " << o.q_max;
  }
  h.message = s.str();
  return h;
}

}  // namespace ftmr::analysis
