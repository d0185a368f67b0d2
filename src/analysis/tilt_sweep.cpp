#include "ftmr/analysis/tilt_sweep.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "detail.hpp"
#include "ftmr/analysis/symmetric_hexagon.hpp"
#include "ftmr/core/effectiveness.hpp"
#include "ftmr/core/constants.hpp"
#include "ftmr/core/numerics.hpp"
#include "ftmr/core/validation.hpp"

namespace ftmr::analysis {
namespace {

double deg(double rad) { return rad * 180.0 / kPi; }

/// Everything evaluated at one angle, reused by the grid and the refinements.
struct Evaluator {
  const Airframe& airframe;
  const TiltSweepOptions& o;
  std::vector<int> rotors;
  MinThrustOptions mt;
  WorstCaseTorqueOptions wc;
  double weight;

  Evaluator(const Airframe& a, const TiltSweepOptions& opt) : airframe(a), o(opt), weight(a.weight()) {
    if (o.failed_rotor) rotors.push_back(*o.failed_rotor);
    else for (int j = 0; j < a.num_rotors(); ++j) rotors.push_back(j);
    mt = o.min_thrust;
    mt.q_max = o.q_max;
    wc = o.worst_case;
    wc.q_max = o.q_max;
    if (wc.variant == WorstCaseVariant::kTorqueAndThrust && !(wc.thrust > 0)) wc.thrust = weight;
  }

  WrenchMap map(double theta) const { return effectiveness(with_uniform_tilt(airframe, theta)); }

  static TorqueMap removed(const WrenchMap& W, int j) {
    TorqueMap A(3, W.cols() - 1);
    for (int i = 0, k = 0; i < W.cols(); ++i)
      if (i != j) A.col(k++) = W.col(i).head<3>();
    return A;
  }

  /// Worst (max) failure-case v_min over the analysed rotors; empty if any is not finite.
  std::optional<double> worst_v(double theta) const {
    const WrenchMap W = map(theta);
    double worst = 0;
    for (int j : rotors) {
      const MinThrustReport r = min_vertical_thrust(W, j, mt);
      if (r.status != MinThrustStatus::kFinite) return std::nullopt;
      worst = std::max(worst, *r.min_thrust);
    }
    return worst;
  }

  /// Worst (max) f over the analysed rotors; empty if any is not finite.
  std::optional<double> worst_f(double theta) const {
    const WrenchMap W = map(theta);
    double worst = 0;
    for (int j : rotors) {
      const WorstCaseTorqueReport r = worst_case_torque(W, j, wc);
      if (!r.f) return std::nullopt;
      worst = std::max(worst, *r.f);
    }
    return worst;
  }

  /// Every analysed failure passes the LP test; *min_margin = min t* (empty if some LP infeasible).
  bool all_ft(double theta, std::optional<double>* min_margin = nullptr) const {
    const WrenchMap W = map(theta);
    bool all = true;
    std::optional<double> mm;
    bool have_all = true;
    for (int j : rotors) {
      const PositiveKernelReport k = positive_kernel_test(removed(W, j), o.kernel);
      all = all && k.fault_tolerant();
      if (!k.margin) have_all = false;
      else mm = mm ? std::min(*mm, *k.margin) : *k.margin;
    }
    if (min_margin) *min_margin = have_all ? mm : std::nullopt;
    return all;
  }

  TiltSample sample(double theta) const {
    TiltSample s;
    s.theta = theta;
    s.thrust_loss = thrust_loss(theta);
    const WrenchMap W = map(theta);
    const MinThrustReport nom = min_vertical_thrust(W, -1, mt);
    s.nominal_status = nom.status;
    s.nominal_min_thrust = nom.min_thrust;
    s.nominal_fault_tolerant = positive_kernel_test(TorqueMap(W.topRows<3>()), o.kernel).fault_tolerant();
    s.all_fault_tolerant = true;
    bool margins = true, vs = true, fs = o.compute_worst_case_torque, hov = true;
    double min_margin = 0, worst_v = 0, worst_f = 0, worst_h = 0;
    for (size_t idx = 0; idx < rotors.size(); ++idx) {
      const int j = rotors[idx];
      FailureSample fsmp;
      fsmp.failed_rotor = j;
      const PositiveKernelReport k = positive_kernel_test(removed(W, j), o.kernel);
      fsmp.kernel_status = k.status;
      fsmp.kernel_margin = k.margin;
      fsmp.condition_number = k.condition_number;
      s.all_fault_tolerant = s.all_fault_tolerant && k.fault_tolerant();
      if (k.margin) min_margin = idx == 0 ? *k.margin : std::min(min_margin, *k.margin);
      else margins = false;

      const MinThrustReport r = min_vertical_thrust(W, j, mt);
      fsmp.min_thrust_status = r.status;
      fsmp.min_thrust = r.min_thrust;
      if (r.min_thrust) {
        worst_v = std::max(worst_v, *r.min_thrust);
      } else if (vs) {
        vs = false;
        s.worst_min_thrust_status = r.status;
      }
      if (r.status != MinThrustStatus::kRankDeficient) {
        double hi = -1e300, lo = 1e300;
        for (int i = 0; i < W.cols(); ++i) {
          if (i == j) continue;
          hi = std::max(hi, r.n(i) * weight + o.q_max * r.m_row_norms(i));
          lo = std::min(lo, r.n(i) * weight - o.q_max * r.m_row_norms(i));
        }
        fsmp.hover_max_command = hi;
        fsmp.hover_min_command = lo;
        worst_h = idx == 0 ? hi : std::max(worst_h, hi);
      } else {
        hov = false;
      }
      if (o.compute_worst_case_torque) {
        const WorstCaseTorqueReport f = worst_case_torque(W, j, wc);
        fsmp.worst_case_status = f.status;
        fsmp.worst_case_f = f.f;
        if (f.f) {
          worst_f = std::max(worst_f, *f.f);
        } else if (fs) {
          fs = false;
          s.worst_f_status = f.status;
        }
      }
      s.failures.push_back(fsmp);
    }
    if (margins) s.min_kernel_margin = min_margin;
    if (vs) s.worst_min_thrust = worst_v;
    if (fs) {
      s.worst_f = worst_f;
      s.worst_f_status = WorstCaseStatus::kFinite;
    }
    if (hov) s.worst_hover_max_command = worst_h;
    return s;
  }
};

/// Bisection of a predicate that differs at a and b: {last point with pred == pa, first with !pa}
/// (core/numerics.hpp).
std::pair<double, double> bisect(const std::function<bool(double)>& pred, double a, double b, bool pa, double tol) {
  const numerics::Bracket br = numerics::bisect(pred, a, b, pa, tol);
  return {br.keep, br.flip};
}

/// Golden-section minimisation of fn on [a, b]; fn returns empty for "not finite" (treated as +inf).
/// Returns {argmin, min} (core/numerics.hpp, on -fn).
std::pair<double, double> golden(const std::function<std::optional<double>(double)>& fn, double a, double b, double tol) {
  const numerics::GoldenResult g = numerics::golden_section_max(
      [&](double x) { const auto v = fn(x); return v ? -*v : -1e300; }, a, b, tol);
  return {g.x, -g.value};
}

bool is_symmetric_hexagon(const Airframe& a, HexagonParams* p) {
  if (a.num_rotors() != 6) return false;
  const Rotor& r0 = a.rotors[0];
  const double l = std::hypot(r0.position_B.x(), r0.position_B.y());
  if (!(l > 0)) return false;
  const double a0 = std::atan2(r0.position_B.y(), r0.position_B.x());
  for (int dir : {1, -1}) {
    bool ok = true;
    for (int i = 0; i < 6 && ok; ++i) {
      const Rotor& r = a.rotors[static_cast<size_t>(i)];
      const double al = a0 + dir * i * kPi / 3;
      ok = (r.position_B - Vec3(l * std::cos(al), l * std::sin(al), 0.0)).norm() <= 1e-9 * l &&
           std::abs(r.thrust_coefficient - r0.thrust_coefficient) <= 1e-12 * r0.thrust_coefficient &&
           std::abs(r.moment_ratio - r0.moment_ratio) <= 1e-12 * std::max(r0.moment_ratio, 1e-300) &&
           (r.spin == r0.spin) == (i % 2 == 0);
    }
    if (ok) {
      p->arm_length = l;
      p->k_f = r0.thrust_coefficient;
      p->k_t = r0.moment_ratio * r0.thrust_coefficient;
      return r0.moment_ratio > 0;
    }
  }
  return false;
}

}  // namespace

const char* to_string(SweepStatus s) {
  switch (s) {
    case SweepStatus::kOk: return "ok";
    case SweepStatus::kNoAngleWorks: return "no_angle_works";
    case SweepStatus::kExceedsCommandMax: return "exceeds_command_max";
  }
  return "unknown";
}

bool TiltSweepOptions::IsValid(std::string* why) const {
  const auto fail = [why](const char* key, const char* cond, double got) {
    return InvalidBecause(why, detail::bad(key, cond, got));
  };
  if (!std::isfinite(theta_min) || !(theta_min > 0 && theta_min < kPi))
    return fail("theta_min", "finite, in (0, pi) rad", theta_min);
  if (!std::isfinite(theta_max) || !(theta_max > 0 && theta_max < kPi))
    return fail("theta_max", "finite, in (0, pi) rad", theta_max);
  if (!(theta_max > theta_min))
    return fail("theta_max", "> theta_min (non-empty range)", theta_max);
  if (!std::isfinite(theta_step) || !(theta_step > 0) || theta_step > theta_max - theta_min)
    return fail("theta_step", "> 0 and <= theta_max - theta_min", theta_step);
  if ((theta_max - theta_min) / theta_step > 1e6)
    return fail("theta_step", "at most 1e6 grid points", theta_step);
  if (!std::isfinite(q_max) || !(q_max > 0)) return fail("q_max", "finite and > 0 [N m]", q_max);
  if (!std::isfinite(refine_tolerance) || !(refine_tolerance > 0))
    return fail("refine_tolerance", "finite and > 0 [rad]", refine_tolerance);
  std::string w;
  if (!kernel.IsValid(&w)) return InvalidBecause(why, "kernel." + w);
  MinThrustOptions m = min_thrust;
  m.q_max = q_max;
  if (!m.IsValid(&w)) return InvalidBecause(why, "min_thrust." + w);
  WorstCaseTorqueOptions c = worst_case;
  c.q_max = q_max;
  if (c.variant == WorstCaseVariant::kTorqueAndThrust && !(c.thrust > 0)) c.thrust = 1.0;  // m g used
  if (!c.IsValid(&w)) return InvalidBecause(why, "worst_case." + w);
  return true;
}

TiltSweepReport tilt_sweep(const Airframe& airframe, const TiltSweepOptions& o, const SweepProgressFn& progress) {
  ValidateOrThrow(o, "TiltSweepOptions");
  detail::check_airframe(airframe, "tilt_sweep");
  detail::checked_rotor(o.failed_rotor, airframe.num_rotors(), "tilt_sweep");
  for (const Rotor& r : airframe.rotors) arm_direction(r);  // throws if a rotor has no arm

  const Evaluator ev(airframe, o);
  TiltSweepReport rep;
  rep.weight = ev.weight;
  HexagonParams hp;
  rep.symmetric_hexagon = is_symmetric_hexagon(airframe, &hp);
  if (rep.symmetric_hexagon) rep.closed_form_singular_angle = singular_angle(hp);

  // ---- grid
  const int K = static_cast<int>(std::floor((o.theta_max - o.theta_min) / o.theta_step + 1e-9));
  std::vector<double> grid;
  for (int k = 0; k <= K; ++k) grid.push_back(o.theta_min + k * o.theta_step);
  if (grid.back() < o.theta_max - 1e-12) grid.push_back(o.theta_max);
  for (double t : grid) {
    rep.samples.push_back(ev.sample(t));
    if (progress) progress(static_cast<long>(rep.samples.size()), static_cast<long>(grid.size()));
  }
  const auto& S = rep.samples;
  const int G = static_cast<int>(S.size());
  const double tol = o.refine_tolerance;

  // ---- singular angles: loss of the positive kernel / rank for some analysed failure
  auto ft = [&](double t) { return ev.all_ft(t); };
  for (int k = 0; k < G;) {
    if (S[static_cast<size_t>(k)].all_fault_tolerant) { ++k; continue; }
    int e = k;
    while (e + 1 < G && !S[static_cast<size_t>(e + 1)].all_fault_tolerant) ++e;
    double lo = S[static_cast<size_t>(k)].theta, hi = S[static_cast<size_t>(e)].theta;
    const bool lo_refined = k > 0, hi_refined = e + 1 < G;
    if (lo_refined) lo = bisect(ft, S[static_cast<size_t>(k - 1)].theta, lo, true, tol).second;
    if (hi_refined) hi = bisect(ft, hi, S[static_cast<size_t>(e + 1)].theta, false, tol).first;
    if (hi - lo <= 1e-6) {
      rep.singular_angles.push_back(0.5 * (lo + hi));
    } else {  // a wide interval: only its refined ends are angles where tolerance is lost
      if (lo_refined) rep.singular_angles.push_back(lo);
      if (hi_refined) rep.singular_angles.push_back(hi);
    }
    k = e + 1;
  }
  // Isolated touch-downs of the margin between fault-tolerant grid points (|alpha| = 1 type):
  // golden section on the min margin; counted if the refined margin is <= 1e3 * margin_tolerance.
  auto margin_at = [&](double t) { std::optional<double> mm; ev.all_ft(t, &mm); return mm; };
  for (int k = 1; k + 1 < G; ++k) {
    const auto& a = S[static_cast<size_t>(k - 1)];
    const auto& b = S[static_cast<size_t>(k)];
    const auto& c = S[static_cast<size_t>(k + 1)];
    if (!(a.all_fault_tolerant && b.all_fault_tolerant && c.all_fault_tolerant)) continue;
    if (!a.min_kernel_margin || !b.min_kernel_margin || !c.min_kernel_margin) continue;
    if (!(*b.min_kernel_margin < *a.min_kernel_margin && *b.min_kernel_margin <= *c.min_kernel_margin)) continue;
    const auto [tm, vm] = golden(margin_at, a.theta, c.theta, tol);
    if (vm <= 1e3 * std::max(o.kernel.margin_tolerance, 1e-12)) rep.singular_angles.push_back(tm);
  }
  std::sort(rep.singular_angles.begin(), rep.singular_angles.end());

  // ---- branches of finite failure-case v_min, split at the singular angles found above
  auto vfinite = [&](double t) { return ev.worst_v(t).has_value(); };
  std::vector<std::pair<int, int>> runs;           // grid indices inside each branch (may be empty)
  for (int k = 0; k < G;) {
    if (!S[static_cast<size_t>(k)].worst_min_thrust) { ++k; continue; }
    int e = k;
    while (e + 1 < G && S[static_cast<size_t>(e + 1)].worst_min_thrust) ++e;
    const double lo = k > 0 ? bisect(vfinite, S[static_cast<size_t>(k - 1)].theta, S[static_cast<size_t>(k)].theta, false, tol).second
                            : S[static_cast<size_t>(k)].theta;
    const double hi = e + 1 < G ? bisect(vfinite, S[static_cast<size_t>(e)].theta, S[static_cast<size_t>(e + 1)].theta, true, tol).first
                                : S[static_cast<size_t>(e)].theta;
    std::vector<double> edges = {lo};
    for (double c : rep.singular_angles)
      if (c > lo + 10 * tol && c < hi - 10 * tol) edges.push_back(c);
    edges.push_back(hi);
    for (size_t q = 0; q + 1 < edges.size(); ++q) {
      Branch br;
      br.lower = edges[q];
      br.upper = edges[q + 1];
      int k0 = G, k1 = -1;
      for (int i = k; i <= e; ++i) {
        const double t = S[static_cast<size_t>(i)].theta;
        if (t >= br.lower && t <= br.upper) { k0 = std::min(k0, i); k1 = std::max(k1, i); }
      }
      runs.emplace_back(k0, k1);
      rep.branches.push_back(br);
    }
    k = e + 1;
  }
  // Adjacent to vertical: the branch contains pi/2, or it is the branch nearest to pi/2 on its
  // side (below / above) with no finite-v_min angle between it and pi/2 outside the sweep either
  // (checked on an extension grid of the same step). Branches farther out lie beyond a blow-up of
  // v_min (a singular angle): the degenerate branches of docs/papers.md H11.
  int contains = -1, below = -1, above = -1;
  for (int b = 0; b < static_cast<int>(rep.branches.size()); ++b) {
    const Branch& br = rep.branches[static_cast<size_t>(b)];
    if (br.lower <= kHalfPi && br.upper >= kHalfPi) contains = b;
    else if (br.upper < kHalfPi && (below < 0 || br.upper > rep.branches[static_cast<size_t>(below)].upper)) below = b;
    else if (br.lower > kHalfPi && (above < 0 || br.lower < rep.branches[static_cast<size_t>(above)].lower)) above = b;
  }
  bool closer_outside_below = false, closer_outside_above = false;
  if (contains < 0) {
    for (double t = o.theta_max + o.theta_step; below >= 0 && t < kHalfPi - 1e-6 && !closer_outside_below; t += o.theta_step)
      closer_outside_below = vfinite(t);
    for (double t = o.theta_min - o.theta_step; above >= 0 && t > kHalfPi + 1e-6 && !closer_outside_above; t -= o.theta_step)
      closer_outside_above = vfinite(t);
  }
  for (int b = 0; b < static_cast<int>(rep.branches.size()); ++b) {
    Branch& br = rep.branches[static_cast<size_t>(b)];
    const bool adjacent = contains >= 0 ? b == contains
                                        : (b == below && !closer_outside_below) || (b == above && !closer_outside_above);
    br.adjacent_to_vertical = adjacent;
    std::ostringstream l;
    l.precision(4);
    l << "(" << deg(br.lower) << " deg, " << deg(br.upper) << " deg): ";
    if (b == contains) l << "contains vertical (90 deg)";
    else if (adjacent) l << (br.upper < kHalfPi ? "between the singular angle and vertical, below 90 deg"
                                                : "between vertical and the mirrored singular angle, above 90 deg");
    else if ((b == below && closer_outside_below) || (b == above && closer_outside_above))
      l << "a branch closer to vertical exists outside the swept range";
    else l << "beyond a singular angle (degenerate branch toward flat rotors, docs/papers.md H11)";
    br.label = l.str();
  }

  // ---- recommendation 1: min failure-case v_min on a branch adjacent to vertical
  auto vmin_fn = [&](double t) { return ev.worst_v(t); };
  {
    Recommendation best;
    for (size_t b = 0; b < runs.size(); ++b) {
      const Branch& br = rep.branches[b];
      if (!br.adjacent_to_vertical) continue;
      if (runs[b].first > runs[b].second) continue;  // no grid point inside
      int kb = runs[b].first;
      for (int k = runs[b].first; k <= runs[b].second; ++k)
        if (*S[static_cast<size_t>(k)].worst_min_thrust < *S[static_cast<size_t>(kb)].worst_min_thrust) kb = k;
      const double a = std::max(br.lower, S[static_cast<size_t>(std::max(kb - 1, 0))].theta);
      const double c = std::min(br.upper, S[static_cast<size_t>(std::min(kb + 1, G - 1))].theta);
      double t = S[static_cast<size_t>(kb)].theta, v = *S[static_cast<size_t>(kb)].worst_min_thrust;
      if (c > a) {
        const auto [tg, vg] = golden(vmin_fn, a, c, tol);
        if (vg < v) { t = tg; v = vg; }
      }
      const bool better = !best.found || v < *best.value * (1 - 1e-9) ||
                          (v <= *best.value * (1 + 1e-9) && t < kHalfPi && best.theta > kHalfPi);
      if (better) {
        best.found = true;
        best.theta = t;
        best.value = v;
        best.branch = br;
      }
    }
    if (best.found) {
      std::ostringstream n;
      n << "argmin of the failure-case Lemma-4 thrust (max over analysed failures), golden-section refined; branch "
        << best.branch->label;
      if (std::abs(best.theta - o.theta_min) < o.theta_step || std::abs(best.theta - o.theta_max) < o.theta_step)
        n << "; at the edge of the swept range: the optimum may lie outside it";
      best.note = n.str();
    } else {
      best.note = "no branch of finite failure-case minimum thrust adjacent to vertical in the swept range";
    }
    rep.min_failure_thrust = best;
  }

  // ---- recommendation 2: min worst-case f, preferring branches adjacent to vertical; the grid
  // argmin is refined by golden section between its neighbours (f is ~1 ms per rotor, so the
  // refinement stops at max(refine_tolerance, 1e-5 rad)).
  if (o.compute_worst_case_torque) {
    Recommendation r;
    int kbest = -1;
    for (int pass = 0; pass < 2 && !r.found; ++pass) {
      for (size_t b = 0; b < runs.size() || (pass == 1 && b == 0); ++b) {
        if (pass == 0 && !rep.branches[b].adjacent_to_vertical) continue;
        const int k0 = pass == 0 ? runs[b].first : 0, k1 = pass == 0 ? runs[b].second : G - 1;
        for (int k = k0; k <= k1; ++k) {
          const auto& s = S[static_cast<size_t>(k)];
          if (s.worst_f && (!r.found || *s.worst_f < *r.value)) {
            r.found = true;
            r.theta = s.theta;
            r.value = s.worst_f;
            r.branch = pass == 0 ? std::optional<Branch>(rep.branches[b]) : std::nullopt;
            kbest = k;
          }
        }
        if (pass == 1) break;
      }
    }
    bool refined = false;
    if (r.found) {
      double a = S[static_cast<size_t>(std::max(kbest - 1, 0))].theta;
      double c = S[static_cast<size_t>(std::min(kbest + 1, G - 1))].theta;
      if (r.branch) { a = std::max(a, r.branch->lower); c = std::min(c, r.branch->upper); }
      if (c > a) {
        const auto [tg, vg] = golden([&](double t) { return ev.worst_f(t); }, a, c, std::max(tol, 1e-5));
        if (vg < *r.value) { r.theta = tg; r.value = vg; refined = true; }
      }
    }
    r.note = r.found ? std::string("argmin of the worst-case torque effort f (max over analysed failures, ") +
                           to_string(ev.wc.variant) + "), " + (refined ? "golden-section refined" : "grid point") +
                           "; differs from the min-thrust optimum (docs/papers.md H10)"
                     : "f is unbounded at every swept angle";
    rep.min_worst_case_torque = r;
  } else {
    rep.min_worst_case_torque.note = "not computed (compute_worst_case_torque = false)";
  }

  // ---- recommendation 3: design angle closest to vertical with failure-case v_min <= m g
  auto ok = [&](double t) { const auto v = ev.worst_v(t); return v && *v <= ev.weight; };
  {
    int kb = -1;
    for (int k = 0; k < G; ++k) {
      const auto& s = S[static_cast<size_t>(k)];
      if (s.worst_min_thrust && *s.worst_min_thrust <= ev.weight &&
          (kb < 0 || std::abs(s.theta - kHalfPi) < std::abs(S[static_cast<size_t>(kb)].theta - kHalfPi)))
        kb = k;
    }
    Recommendation d;
    if (kb >= 0) {
      double t = S[static_cast<size_t>(kb)].theta;
      const int kn = t < kHalfPi ? kb + 1 : kb - 1;  // neighbour toward vertical
      if (t != kHalfPi && kn >= 0 && kn < G && !ok(S[static_cast<size_t>(kn)].theta))
        t = bisect(ok, t, S[static_cast<size_t>(kn)].theta, true, tol).first;
      d.found = true;
      d.theta = t;
      d.value = ev.worst_v(t);
      for (const Branch& br : rep.branches)
        if (t >= br.lower - 1e-12 && t <= br.upper + 1e-12) d.branch = br;
      std::ostringstream n;
      n.precision(6);
      n << "angle closest to 90 deg with failure-case v_min <= m g = " << ev.weight << " N (bisection-refined)";
      if (d.branch && !d.branch->adjacent_to_vertical) n << "; WARNING: on a degenerate branch (docs/papers.md H11)";
      d.note = n.str();
      double umax = 0;
      bool within = true;
      for (int j : ev.rotors) {
        const HoverCheckReport h = hover_command_check(with_uniform_tilt(airframe, t), j, ev.mt);
        if (h.max_command) umax = std::max(umax, *h.max_command);
        within = within && h.status != HoverStatus::kExceedsCommandMax && h.status != HoverStatus::kRankDeficient;
      }
      rep.design_within_command_max = within;
      rep.design_max_command = umax;
      rep.status = within ? SweepStatus::kOk : SweepStatus::kExceedsCommandMax;
      std::ostringstream m;
      m.precision(6);
      m << "design angle " << deg(t) << " deg (thrust loss " << 100 * thrust_loss(t) << " %), hover commands "
        << (within ? "within" : "EXCEED") << " command_max (worst " << umax << ")";
      rep.message = m.str();
    } else {
      rep.status = SweepStatus::kNoAngleWorks;
      std::ostringstream m;
      m.precision(6);
      m << "no angle works: no swept angle gives a failure-case minimum thrust <= m g = " << ev.weight << " N";
      const Recommendation& mt = rep.min_failure_thrust;
      const bool any_finite = std::any_of(S.begin(), S.end(), [](const TiltSample& s) { return s.worst_min_thrust.has_value(); });
      const bool all_rank_deficient = std::all_of(S.begin(), S.end(), [](const TiltSample& s) {
        return s.worst_min_thrust_status == MinThrustStatus::kRankDeficient;
      });
      if (mt.found) {
        m << "; the smallest, on branch " << mt.branch->label << ", is " << *mt.value << " N at " << deg(mt.theta) << " deg";
        if (std::abs(mt.theta - o.theta_min) < o.theta_step || std::abs(mt.theta - o.theta_max) < o.theta_step)
          m << ", at the edge of the swept range: a wider range may contain an angle that works";
      } else if (any_finite) {
        m << "; it is finite only on branches not adjacent to vertical";
      } else if (all_rank_deficient) {
        m << "; rank(B~) < 4 at every swept angle after a failure: the " << airframe.num_rotors() - 1
          << " remaining rotors cannot allocate the three torques and the thrust independently";
      } else {
        m << "; the failure-case minimum thrust is unbounded at every swept angle";
      }
      if (mt.found || !all_rank_deficient)
        m << " (pseudo-inverse allocation cannot stay non-negative at hover for every ||q|| <= " << o.q_max
          << " N m; docs/papers.md H12)";
      rep.message = m.str();
      d.note = rep.message;
    }
    rep.design = d;
  }
  return rep;
}

}  // namespace ftmr::analysis
