// Classification of a failure set (hover_after_failure.hpp): positive-kernel LP, still hover,
// spinning (relaxed) hover with multi-start Ipopt + NLopt, theta_PE = 0 comparison.
#include "ftmr/equilibrium/hover_after_failure.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "ftmr/core/constants.hpp"
#include "ftmr/core/effectiveness.hpp"
#include "ftmr/core/format.hpp"
#include "ftmr/equilibrium/drag_hover.hpp"
#include "ftmr/equilibrium/hover_nlp.hpp"
#include "scan_lp.hpp"
#include "search_detail.hpp"
#include "ftmr/optim/phi_pe_optimiser.hpp"
#include "ftmr/planner/quad_fault_model.hpp"
#include "ftmr/core/validation.hpp"

namespace ftmr::equilibrium {
namespace {

using detail::binding_rotor;
using detail::DirectionLp;
using detail::ScanLpCache;
using detail::num;
using detail::pick_diverse;


std::string deg(double rad) { return num(rad_to_deg(rad)); }

/// Cap on LP vertex candidates in the seed scan (beyond it: min-norm heuristic seed).
constexpr long kScanCandidates = 5000;

/// A start point of the NLPs: up direction, yaw rate, thrusts and their score (LP margin).
struct Seed {
  Vec3 n = Vec3::UnitZ();
  double Omega = 0;
  Eigen::VectorXd F;
  double score = 0;
};

/// One re-checked NLP outcome.
struct Point {
  bool ok = false;  ///< converged and passed the feasibility re-check
  Vec3 n = Vec3::UnitZ();
  double Omega = 0;
  Eigen::VectorXd F;
  double margin = -1e300;
};

/// Min-norm thrusts around the middle of the limits solving E F = d (heuristic seed).
Eigen::VectorXd min_norm_around_mid(const Eigen::MatrixXd& E, const Eigen::VectorXd& d, const HoverModel& m) {
  const Eigen::VectorXd mid = 0.5 * (m.F_lo + m.F_hi);
  return mid + E.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(d - E * mid);
}

Eigen::VectorXd all_rotors(const HoverModel& m, const Eigen::VectorXd& F) {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(m.num_rotors);
  for (int i = 0; i < m.m(); ++i) out[m.healthy[static_cast<size_t>(i)]] = F[i];
  return out;
}

void add_run(SolverSummary& s, const NlpRun& r) {
  ++s.starts;
  s.iterations += r.iterations;
  s.time_ms += r.time_ms;
}

// ---------------------------------------------------------------------------------------------
// Relaxed hover: re-check and polish one NLP outcome. The polished point must stay in the NLP's
// own rate interval [rate_lo, rate_hi] (one sense of rotation): the min-norm Newton steps are
// unconstrained and can carry a solve that stopped at the bound Omega = 0 (E1 cannot hold there
// for 3 healthy rotors) across it, onto an equilibrium of the other sense that no solver optimised
// (seen on quadrotor_paper, R4 lost: 0.381 N reported "clockwise" for a point at +5.56 rad/s).
Point recheck_relaxed(const HoverModel& m, const RelaxedHoverNlp& nlp, const NlpRun& run, double max_rate,
                      double R_max) {
  Point p;
  if (!run.converged) return p;
  Eigen::VectorXd x = run.x;
  // Newton polish of the equalities (E1)-(E3) in the scaled variables (n, w, y), min-norm steps:
  // the solvers stop at ~1e-10; the simulation re-check wants the equilibrium to round-off.
  const int h = m.m(), ne = nlp.num_equalities();
  Eigen::VectorXd g;
  Eigen::MatrixXd J;
  for (int it = 0; it < 6; ++it) {
    nlp.constraints(x, g);
    if (g.head(ne).cwiseAbs().maxCoeff() < 1e-15) break;
    nlp.jacobian(x, J);
    const Eigen::MatrixXd Je = J.block(0, 0, ne, 4 + h);
    x.head(4 + h) -= Je.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(g.head(ne));
  }
  nlp.constraints(x, g);
  const double eq = g.head(ne).cwiseAbs().maxCoeff();
  nlp.unpack(x, &p.n, &p.Omega, &p.F, nullptr);
  if (!(eq <= 1e-9) || !p.F.allFinite()) return p;
  if (std::abs(p.Omega) > max_rate * (1 + 1e-9)) return p;
  const double rate_tol = 1e-9 * max_rate;
  if (p.Omega < nlp.x_lo()[3] * nlp.rate_scale() - rate_tol || p.Omega > nlp.x_hi()[3] * nlp.rate_scale() + rate_tol)
    return p;  // left the NLP's sense of rotation
  const double R = orbit_radius(m, p.n, p.Omega, p.F);
  // E4 re-check: radius within its cap (or a vanishing lateral force at Omega = 0).
  const double fh = horizontal_force(m, p.n, p.F);
  if (!(R <= R_max * (1 + 1e-6) || fh <= 1e-9 * m.weight())) return p;
  p.margin = saturation_margin(m, p.F);
  p.ok = true;
  return p;
}

// Still hover: re-check one NLP outcome.
Point recheck_still(const HoverModel& m, const StillHoverNlp& nlp, const NlpRun& run) {
  Point p;
  if (!run.converged) return p;
  nlp.unpack(run.x, &p.F, nullptr);
  const double mg = m.weight();
  const Vec3 f = m.A_f * p.F;
  if (!((m.A_tau * p.F).cwiseAbs().maxCoeff() <= 1e-8 * mg * m.arm) || !(std::abs(f.norm() - mg) <= 1e-8 * mg))
    return p;
  p.n = f.normalized();
  p.margin = saturation_margin(m, p.F);
  p.ok = true;
  return p;
}

// ---------------------------------------------------------------------------------------------
StillHover solve_still(const HoverModel& m, const HoverAfterFailureOptions& o, const ScanLpCache& cache) {
  StillHover out;
  out.ipopt.solver = "ipopt";
  out.nlopt.solver = "nlopt-slsqp";
  const double mg = m.weight();
  const double T = m.F_hi.cwiseAbs().maxCoeff();
  const ZeroTorqueReach reach = zero_torque_reach(m);
  out.max_zero_torque_force = reach.max_force;
  if (reach.status == LpStatus::kOk && reach.kernel_dimension == 0) {
    out.reason = "zero torque needs every thrust at 0: the torque map of the " + std::to_string(m.m()) +
                 " healthy rotors has full column rank";
    return out;
  }
  if (reach.status == LpStatus::kOk && (!reach.nonempty || reach.max_force < mg * (1 - 1e-12))) {
    out.reason = "with zero torque the healthy rotors reach at most |f| = " + num(reach.max_force) +
                 " N within their limits, less than m g = " + num(mg) + " N";
    return out;
  }
  // Seeds. Parallel rotor axes: the thrust is along the common axis, |f| = m g is linear and the
  // exact LP at that direction is the whole problem (one start). Otherwise: the relaxation
  // "zero torque, f . d = m g" at scan directions d (relaxed_hover_lp at Omega = 0).
  std::vector<Seed> seeds;
  bool parallel = true;
  for (int i = 1; i < m.m(); ++i)
    if ((m.A_f.col(i) - m.A_f.col(0)).norm() > 1e-12) parallel = false;
  if (parallel) {
    const MarginLp lp = still_hover_lp(m, m.A_f.col(0));
    if (lp.status == LpStatus::kOk) seeds.push_back({m.A_f.col(0), 0.0, lp.F, lp.margin});
  } else {
    std::vector<Seed> all;
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(4);  // [torque_demand(n, 0) = 0; m g]
    rhs[3] = mg;
    for (const DirectionLp& dl : cache.coarse()) {
      const MarginLp lp = dl.solve(rhs);
      if (lp.status == LpStatus::kOk) all.push_back({dl.raw(), 0.0, lp.F, lp.margin});
    }
    seeds = pick_diverse(all, o.starts, 1.0);
  }
  if (seeds.empty() && reach.nonempty && reach.max_force > 0)  // zero-torque vertex scaled to |f| = m g
    seeds.push_back({(m.A_f * reach.F).normalized(), 0.0, reach.F * (mg / reach.max_force), 0.0});
  if (seeds.empty()) {
    out.reason = "no start point: the zero-torque thrusts were not enumerated (too many rotors)";
    return out;
  }
  const StillHoverNlp nlp(m);
  const NlpSettings settings{o.solver_tolerance, o.max_iterations};
  Point best_i, best_n;
  NlpSettings warm = settings;
  warm.warm_start = true;
  auto run = [&](int solver, const Eigen::VectorXd& x0, bool from_optimum = false) {
    const NlpRun r = solver == 0 ? solve_with_ipopt(nlp, x0, from_optimum ? warm : settings)
                                 : solve_with_nlopt(nlp, x0, settings);
    SolverSummary& sum = solver == 0 ? out.ipopt : out.nlopt;
    Point& best = solver == 0 ? best_i : best_n;
    add_run(sum, r);
    const Point p = recheck_still(m, nlp, r);
    if (p.ok) ++sum.converged;
    if (p.ok && p.margin > best.margin) {
      best = p;
      sum.message = r.message;
    }
    if (sum.message.empty()) sum.message = r.message;
  };
  for (size_t k = 0; k < seeds.size(); ++k) {
    const Eigen::VectorXd x0 = nlp.pack(seeds[k].F, saturation_margin(m, seeds[k].F));
    if (static_cast<int>(k) < o.ipopt_starts) run(0, x0);
    run(1, x0);
  }
  if (best_i.ok) out.ipopt.margin_from_seeds = best_i.margin;
  if (best_n.ok) out.nlopt.margin_from_seeds = best_n.margin;
  // Exchange: each solver restarted from the other's better point.
  const double xtol = 0.1 * o.agreement_tolerance;
  if (best_n.ok && (!best_i.ok || best_n.margin > best_i.margin + xtol)) run(0, nlp.pack(best_n.F, best_n.margin), true);
  if (best_i.ok && (!best_n.ok || best_i.margin > best_n.margin + xtol)) run(1, nlp.pack(best_i.F, best_i.margin), true);
  if (best_i.ok) out.ipopt.margin = best_i.margin;
  if (best_n.ok) out.nlopt.margin = best_n.margin;
  if (best_i.ok && best_n.ok) {
    out.disagreement = std::abs(best_i.margin - best_n.margin);
    out.solvers_agree = out.disagreement <= o.agreement_tolerance;
  }
  const Point* best = best_i.ok && (!best_n.ok || best_i.margin >= best_n.margin) ? &best_i : (best_n.ok ? &best_n : nullptr);
  if (!best) {
    out.reason = "no solver found a still hover (" + out.ipopt.message + "; " + out.nlopt.message + ")";
    return out;
  }
  // Polish: the exact LP at the optimum's thrust direction (a feasible point with the same
  // |f| = m g; its margin is >= the NLP's up to round-off).
  Point p = *best;
  const MarginLp lp = still_hover_lp(m, p.n);
  if (lp.status == LpStatus::kOk && lp.margin >= p.margin - 1e-9 * T) {
    p.F = lp.F;
    p.margin = lp.margin;
  }
  const double tol = 1e-9 * T;
  if (p.margin < -tol) {
    out.reason = "best still hover found has margin " + num(p.margin) + " N < 0: " + binding_rotor(m, p.F);
    return out;
  }
  if (std::abs(p.margin) <= tol) p.margin = 0;  // round-off on a boundary optimum (a rotor at 0 N)
  out.exists = true;
  out.margin = p.margin;
  out.thrusts = all_rotors(m, p.F);
  const Vec3 f = m.A_f * p.F;
  out.up = f.normalized();
  out.tilt = std::acos(std::clamp(out.up.z(), -1.0, 1.0));
  if (!out.solvers_agree)
    out.reason = best_i.ok && best_n.ok ? "solvers disagree by " + num(out.disagreement) + " N; the better is reported"
                                        : "only one solver converged";
  return out;
}

// ---------------------------------------------------------------------------------------------
SpinningHover solve_spinning(const HoverModel& m, const HoverAfterFailureOptions& o, const ScanLpCache& cache) {
  SpinningHover out;
  out.ipopt.solver = "ipopt";
  out.nlopt.solver = "nlopt-slsqp";
  const double cap = o.max_rate, T = m.F_hi.cwiseAbs().maxCoeff();
  // Seed scan: exact LP at fixed (n, Omega); Omega from the consistency roots when [A_tau; n^T A_f]
  // is rank deficient (e.g. 3 healthy rotors), else sampled per sense. A sense without any seed
  // is scanned again on a 3 x finer direction grid (the reverse spin of a quadrotor lives in a
  // narrow band of tilts).
  std::vector<Seed> pos, neg;
  // The LPs' set-up per direction comes from `cache` (built once per failure set); a full-rank
  // [A_tau; n^T A_f] admits every rate (consistent_rates' any_rate) without another SVD.
  Eigen::VectorXd rhs(4);
  rhs[3] = m.weight();
  auto scan = [&](const std::vector<DirectionLp>& dirs, int want_sense) {
    for (const DirectionLp& dl : dirs) {
      const Vec3& n = dl.raw();
      ConsistentRates cr;
      if (dl.rank() == 4)
        cr.any_rate = true;
      else
        cr = consistent_rates(m, n, cap);
      std::vector<double> rates = cr.rates;
      if (cr.any_rate)
        for (int j = 1; j <= o.scan_rates; ++j) {
          rates.push_back(cap * j / o.scan_rates);
          rates.push_back(-cap * j / o.scan_rates);
        }
      for (double Om : rates) {
        if (Om == 0 || (want_sense > 0 && Om < 0) || (want_sense < 0 && Om > 0)) continue;
        rhs.head<3>() = torque_demand(m, dl.n(), Om);
        const MarginLp lp = dl.solve(rhs);
        Seed s{n, Om, {}, 0};
        if (lp.status == LpStatus::kOk) {
          s.F = lp.F;
          s.score = lp.margin;
        } else if (lp.status == LpStatus::kTooLarge) {
          Eigen::MatrixXd E(4, m.m());
          E.topRows<3>() = m.A_tau;
          E.row(3) = n.transpose() * m.A_f;
          Eigen::VectorXd d(4);
          d.head<3>() = torque_demand(m, n, Om);
          d[3] = m.weight();
          s.F = min_norm_around_mid(E, d, m);
          s.score = saturation_margin(m, s.F);
        } else {
          continue;
        }
        (Om > 0 ? pos : neg).push_back(s);
      }
    }
  };
  scan(cache.coarse(), 0);
  if (pos.empty()) scan(cache.fine(), +1);
  if (neg.empty()) scan(cache.fine(), -1);
  const NlpSettings settings{o.solver_tolerance, o.max_iterations};
  const RelaxedHoverNlp nlp_ccw(m, 0.0, cap, o.max_orbit_radius), nlp_cw(m, -cap, 0.0, o.max_orbit_radius);
  Point best_i, best_n;
  Point best_sense[2];  // [0] ccw, [1] cw
  NlpSettings warm = settings;
  warm.warm_start = true;
  auto run = [&](int solver, int sense, const Vec3& n, double Om, const Eigen::VectorXd& F, bool from_optimum = false) {
    const RelaxedHoverNlp& nlp = sense > 0 ? nlp_ccw : nlp_cw;
    const Eigen::VectorXd x0 = nlp.pack(n, Om, F, saturation_margin(m, F));
    const NlpRun r = solver == 0 ? solve_with_ipopt(nlp, x0, from_optimum ? warm : settings)
                                 : solve_with_nlopt(nlp, x0, settings);
    SolverSummary& sum = solver == 0 ? out.ipopt : out.nlopt;
    Point& best = solver == 0 ? best_i : best_n;
    add_run(sum, r);
    const Point p = recheck_relaxed(m, nlp, r, cap, o.max_orbit_radius);
    if (p.ok) ++sum.converged;
    if (p.ok && p.margin > best.margin) {
      best = p;
      sum.message = r.message;
    }
    if (sum.message.empty()) sum.message = r.message;
    // The solver's sense is the point's: recheck_relaxed keeps Omega in the NLP's interval.
    Point& bs = best_sense[sense > 0 ? 0 : 1];
    if (p.ok && p.margin > bs.margin) bs = p;
  };
  for (int sense : {+1, -1}) {
    std::vector<Seed> seeds = pick_diverse(sense > 0 ? pos : neg, o.starts, cap);
    const bool scanned = !seeds.empty();
    if (seeds.empty()) {  // fallback: upright, half the cap, thrusts around the middle (NLopt only)
      Seed s;
      s.Omega = 0.5 * cap * sense;
      Eigen::MatrixXd E(4, m.m());
      E.topRows<3>() = m.A_tau;
      E.row(3) = s.n.transpose() * m.A_f;
      Eigen::VectorXd d(4);
      d.head<3>() = torque_demand(m, s.n, s.Omega);
      d[3] = m.weight();
      s.F = min_norm_around_mid(E, d, m);
      seeds.push_back(s);
    }
    for (size_t k = 0; k < seeds.size(); ++k) {
      if (scanned && static_cast<int>(k) < o.ipopt_starts) run(0, sense, seeds[k].n, seeds[k].Omega, seeds[k].F);
      run(1, sense, seeds[k].n, seeds[k].Omega, seeds[k].F);
    }
  }
  if (best_i.ok) out.ipopt.margin_from_seeds = best_i.margin;
  if (best_n.ok) out.nlopt.margin_from_seeds = best_n.margin;
  // Exchange: each solver restarted from the other's better point (in that point's sense).
  const double xtol = 0.1 * o.agreement_tolerance;
  auto sense_of = [](const Point& p) { return p.Omega >= 0 ? +1 : -1; };
  if (best_n.ok && (!best_i.ok || best_n.margin > best_i.margin + xtol))
    run(0, sense_of(best_n), best_n.n, best_n.Omega, best_n.F, true);
  if (best_i.ok && (!best_n.ok || best_i.margin > best_n.margin + xtol))
    run(1, sense_of(best_i), best_i.n, best_i.Omega, best_i.F, true);
  if (best_i.ok) out.ipopt.margin = best_i.margin;
  if (best_n.ok) out.nlopt.margin = best_n.margin;
  if (best_sense[0].ok) out.margin_ccw = best_sense[0].margin;
  if (best_sense[1].ok) out.margin_cw = best_sense[1].margin;
  for (int k = 0; k < 2; ++k)
    if (!best_sense[k].ok)
      (k == 0 ? out.reason_ccw : out.reason_cw) =
          std::string("no ") + (k == 0 ? "counter-clockwise" : "clockwise") + " start converged to a re-checked equilibrium with " +
          (k == 0 ? "0 <= Omega <= " : "-") + num(cap) + (k == 0 ? "" : " <= Omega <= 0") + " rad/s" +
          ((k == 0 ? pos : neg).empty() ? " (the LP scan of tilts up to " + deg(o.scan_max_tilt) +
                                              " deg found no (n, Omega) of this sense whose balances have a solution; "
                                              "one upright fallback start was tried)"
                                        : "");
  if (best_i.ok && best_n.ok) {
    out.disagreement = std::abs(best_i.margin - best_n.margin);
    out.solvers_agree = out.disagreement <= o.agreement_tolerance;
  }
  const Point* best = best_i.ok && (!best_n.ok || best_i.margin >= best_n.margin) ? &best_i : (best_n.ok ? &best_n : nullptr);
  if (!best) {
    out.reason = "no solver converged to a relaxed hover (" + out.ipopt.message + "; " + out.nlopt.message + ")";
    return out;
  }
  const Point& p = *best;
  out.up = p.n.normalized();
  out.yaw_rate = p.Omega;
  out.body_rate = p.Omega * out.up;
  out.tilt = std::acos(std::clamp(out.up.z(), -1.0, 1.0));
  out.thrusts = all_rotors(m, p.F);
  const double fh = horizontal_force(m, out.up, p.F);
  const double den = std::hypot(m.k_t, m.mass * p.Omega);
  out.orbit_speed = den > 0 ? fh / den : 0.0;
  out.orbit_radius = std::abs(p.Omega) > 0 && den > 0 ? fh / (std::abs(p.Omega) * den) : 0.0;
  out.sense = std::abs(p.Omega) <= 1e-9 * cap ? 0 : (p.Omega > 0 ? +1 : -1);
  out.rate_at_cap = std::abs(p.Omega) >= cap * (1 - 1e-6);
  out.radius_at_cap = out.orbit_radius >= o.max_orbit_radius * (1 - 1e-6);
  const double tol = 1e-9 * T;
  std::string caps;
  if (out.rate_at_cap)
    caps += "; the yaw rate sits on the cap max_rate = " + num(cap) + " rad/s" +
            (m.k_r == 0 ? " (no yaw drag in the airframe: nothing else limits the spin)" : "");
  if (out.radius_at_cap) caps += "; the orbit radius sits on the cap max_orbit_radius = " + num(o.max_orbit_radius) + " m";
  if (p.margin < -tol) {
    out.thrusts.resize(0);
    out.reason = "no relaxed hover with |Omega| <= " + num(cap) + " rad/s and orbit radius <= " +
                 num(o.max_orbit_radius) + " m keeps every rotor within its limits: the best found has margin " +
                 num(p.margin) + " N, " + binding_rotor(m, p.F) + caps;
    return out;
  }
  out.exists = true;
  out.margin = std::abs(p.margin) <= tol ? 0.0 : p.margin;
  if (out.sense == 0) out.reason = "the best member of the family does not spin: it is the still hover";
  if (!caps.empty()) out.reason += (out.reason.empty() ? caps.substr(2) : caps);
  if (!out.solvers_agree)
    out.reason += std::string(out.reason.empty() ? "" : "; ") +
                  (best_i.ok && best_n.ok ? "solvers disagree by " + num(out.disagreement) + " N; the better is reported"
                                          : "only one solver converged");
  return out;
}

ThetaPeZero theta_pe_zero(const Airframe& a, int failed) {
  ThetaPeZero t;
  const QuadFaultModelResult qm = quad_fault_model(a, failed);
  if (qm.status == QuadFaultModelStatus::kNotSymmetricQuadrotor || qm.status == QuadFaultModelStatus::kNoSuchRotor) {
    t.reason = "not Nam et al.'s symmetric quadrotor: " + qm.message;
    return t;
  }
  t.applies = true;
  if (!qm) {
    t.reason = qm.message;
    return t;
  }
  const PhiPeOptimum opt = optimise_phi_pe(qm.model);
  if (opt.status == PhiPeStatus::kInfeasible) {
    t.reason = opt.message;
    return t;
  }
  t.margin = opt.margin;
  t.phi_pe = opt.phi_opt;
  if (opt.status != PhiPeStatus::kOk) t.reason = std::string(to_string(opt.status)) + ": " + opt.message;
  // With rotor drag the theta_PE = 0 family is the paper's model with the linearised drag
  // (docs/papers.md Q14), not the full balances of the spinning search.
  if (!qm.drag_note.empty())
    t.reason += std::string(t.reason.empty() ? "" : "; ") + "paper model with " + qm.drag_note;
  return t;
}

// ---------------------------------------------------------------------------------------------
// What decides a spinning result, and the yaw-damping study.

/// Best re-checked margin of either solver (the reported hover's, or the best point's when none
/// exists); empty if no solver converged.
std::optional<double> best_found(const SpinningHover& s) {
  std::optional<double> b = s.ipopt.margin;
  if (s.nlopt.margin && (!b || *s.nlopt.margin > *b)) b = s.nlopt.margin;
  return b;
}

/// SpinningHover::decided_by. `yaw_damped`: the balances have a yaw-rate term besides the
/// gyroscopic one (k_r > 0 or rotor drag). Without it, a rate on the cap decides only if the
/// gyroscopic torque Omega^2 n x (I n) is nonzero there: else (E1)-(E3) do not depend on Omega
/// and (E4) only relaxes as |Omega| grows, so any rate gives the same margin.
SpinLimit spin_limit(const HoverModel& m, bool yaw_damped, const SpinningHover& s) {
  if (!best_found(s)) return SpinLimit::kNotFound;
  bool rate = s.rate_at_cap;
  if (rate && !yaw_damped && s.up.cross(m.inertia * s.up).norm() <= 1e-9 * m.inertia.norm()) rate = false;
  if (rate && s.radius_at_cap) return SpinLimit::kRateAndRadiusCaps;
  if (rate) return SpinLimit::kRateCap;
  if (s.radius_at_cap) return SpinLimit::kRadiusCap;
  return SpinLimit::kVehicle;
}

/// "" for the vehicle; else a clause saying which cap the figure is the value of.
std::string cap_clause(const SpinningHover& s, const HoverAfterFailureOptions& o, bool yaw_damped) {
  std::string caps;
  if (s.decided_by == SpinLimit::kRateCap || s.decided_by == SpinLimit::kRateAndRadiusCaps)
    caps = "the yaw rate sits on the cap max_rate = " + num(o.max_rate) + " rad/s (--max-rate)";
  if (s.decided_by == SpinLimit::kRadiusCap || s.decided_by == SpinLimit::kRateAndRadiusCaps)
    caps += (caps.empty() ? "" : " and ") + std::string("the orbit radius sits on the cap max_orbit_radius = ") +
            num(o.max_orbit_radius) + " m (--max-orbit-radius)";
  if (caps.empty()) return "";
  return "decided by " + std::string(s.decided_by == SpinLimit::kRadiusCap ? "the radius cap" :
                                     s.decided_by == SpinLimit::kRateCap ? "the rate cap" : "both caps") +
         ": " + caps + ", so the margin is the value at the cap, not of the vehicle; a higher cap may change it" +
         (!yaw_damped && s.decided_by != SpinLimit::kRadiusCap
              ? " (no yaw damping in the airframe: nothing else bounds the spin)"
              : "");
}

/// The spinning search of `a` minus `failed` with the body yaw damping set to k_r (rotor drag kept).
SpinningHover spinning_with_yaw_damping(const Airframe& a, const std::vector<int>& failed, double k_r,
                                        const HoverAfterFailureOptions& o, const ScanLpCache& cache) {
  Airframe b = a;
  b.body.drag_yaw = k_r;
  const HoverModel m = make_hover_model(b, failed);
  const HoverDrag drag = make_hover_drag(b, m);
  return drag.any ? solve_spinning_with_drag(m, drag, o) : solve_spinning(m, o, cache);
}

YawDampingPoint damping_point(double k_r, const SpinningHover& s, double cap) {
  YawDampingPoint p;
  p.yaw_damping = k_r;
  p.margin = best_found(s);
  if (p.margin) {
    p.yaw_rate = s.yaw_rate;
    p.rate_at_cap = std::abs(s.yaw_rate) >= cap * (1 - 1e-6);
  }
  p.exists = s.exists;
  return p;
}

/// The study; `at_zero`, if given, is the spinning result of the same failure set at k_r = 0
/// (reused for the first sweep point).
YawDampingStudy run_yaw_damping_study(const Airframe& a, const std::vector<int>& failed, const HoverModel& m,
                                      const HoverAfterFailureOptions& o, const SpinningHover* at_zero,
                                      const ScanLpCache& cache) {
  YawDampingStudy st;
  if (o.yaw_damping_points == 0) {
    st.reason = "not computed: yaw_damping_points = 0";
    return st;
  }
  double yaw_per_newton = 0;
  for (int i = 0; i < m.m(); ++i) yaw_per_newton = std::max(yaw_per_newton, std::abs(m.A_tau(2, i)));
  st.reference = m.weight() * yaw_per_newton / o.max_rate;
  if (!(st.reference > 0)) {
    st.reason = "not computed: no healthy rotor makes yaw torque (k_ref = 0)";
    return st;
  }
  st.computed = true;
  st.range_max = o.yaw_damping_range * st.reference;
  const int p = o.yaw_damping_points;
  // The study's searches: the classification's options with the study's (smaller) multi-start.
  HoverAfterFailureOptions so = o;
  so.starts = o.yaw_damping_starts;
  so.ipopt_starts = o.yaw_damping_ipopt_starts;
  const double margin_tolerance = kYawDampingMarginTolerance * m.F_hi.cwiseAbs().maxCoeff();
  auto point = [&](double k_r) { return damping_point(k_r, spinning_with_yaw_damping(a, failed, k_r, so, cache), o.max_rate); };
  for (int j = 0; j < p; ++j) {
    const double k_r = st.range_max * j / (p - 1);
    st.sweep.push_back(j == 0 && at_zero ? damping_point(0.0, *at_zero, o.max_rate) : point(k_r));
  }
  st.margin_tolerance = margin_tolerance;
  int first = -1, count = 0;
  for (int j = 0; j < p; ++j)
    if (st.sweep[static_cast<size_t>(j)].exists) {
      if (first < 0) first = j;
      ++count;
    }
  const std::string range = "k_r in [0, " + num(st.range_max) + "] N m s/rad (" + num(o.yaw_damping_range) +
                            " x k_ref = " + num(st.reference) + ")";
  if (first < 0) {
    double best = -1e300, at = 0;
    for (const YawDampingPoint& q : st.sweep)
      if (q.margin && *q.margin > best) {
        best = *q.margin;
        at = q.yaw_damping;
      }
    st.min_reason = "no spinning hover with margin >= 0 at any of the " + std::to_string(p) + " sweep points, " + range +
                    (best > -1e300 ? "; the best margin is " + num(best) + " N at k_r = " + num(at) + " N m s/rad" : "");
    return st;
  }
  if (first == 0) {
    st.min_yaw_damping = 0.0;
    st.margin_at_min = st.sweep[0].margin;
  } else {
    // Bracket [lo, hi] = [k_{first-1}, k_first]: no hover at lo (margin f_lo < 0, or no point), a
    // hover at hi (f_hi >= 0). Safeguarded false position (Illinois: a retained end's value is
    // halved when the same end is kept twice; the new point stays in the middle 90 % of the
    // bracket; bisection when f_lo is unknown) until f_hi <= margin_tolerance or the bracket is
    // narrower than yaw_damping_tolerance * K.
    const YawDampingPoint& below = st.sweep[static_cast<size_t>(first - 1)];
    const YawDampingPoint& above = st.sweep[static_cast<size_t>(first)];
    double lo = below.yaw_damping, hi = above.yaw_damping;
    std::optional<double> f_lo = below.margin;
    double f_hi = *above.margin;
    const double tol = o.yaw_damping_tolerance * st.range_max;
    int kept = 0;  // > 0: lo kept that many times in a row, < 0: hi
    for (int it = 0; it < 100 && hi - lo > tol && f_hi > margin_tolerance; ++it) {
      double x = 0.5 * (lo + hi);
      if (f_lo && *f_lo < 0) {
        const double fl = kept >= 2 ? 0.5 * *f_lo : *f_lo, fh = kept <= -2 ? 0.5 * f_hi : f_hi;
        x = std::clamp(hi - fh * (hi - lo) / (fh - fl), lo + 0.05 * (hi - lo), hi - 0.05 * (hi - lo));
      }
      const YawDampingPoint q = point(x);
      if (q.exists) {
        hi = x;
        f_hi = *q.margin;
        kept = kept > 0 ? kept + 1 : 1;
      } else {
        lo = x;
        f_lo = q.margin;
        kept = kept < 0 ? kept - 1 : -1;
      }
    }
    st.min_yaw_damping = hi;
    st.margin_at_min = f_hi;
    st.bracket_below = lo;
  }
  st.reason = "margin >= 0 at " + std::to_string(count) + " of " + std::to_string(p) + " sweep points, " + range;
  if (st.sweep.back().exists) st.reason += "; a hover exists at the top of the range too";
  return st;
}

}  // namespace

bool HoverAfterFailureOptions::IsValid(std::string* why) const {
  auto bad = [why](const std::string& key, const std::string& cond, double got) {
    return InvalidBecause(why, key + ": expected " + cond + ", got " + format_number(got));
  };
  if (!(std::isfinite(max_rate) && max_rate > 0)) return bad("max_rate", "a finite value > 0 rad/s", max_rate);
  if (!(std::isfinite(max_orbit_radius) && max_orbit_radius > 0))
    return bad("max_orbit_radius", "a finite value > 0 m", max_orbit_radius);
  if (starts < 1 || starts > 100) return bad("starts", "in [1, 100]", starts);
  if (ipopt_starts < 1 || ipopt_starts > starts) return bad("ipopt_starts", "in [1, starts]", ipopt_starts);
  if (!(std::isfinite(agreement_tolerance) && agreement_tolerance > 0))
    return bad("agreement_tolerance", "a finite value > 0 N", agreement_tolerance);
  if (!(solver_tolerance > 0 && solver_tolerance <= 1e-3)) return bad("solver_tolerance", "in (0, 1e-3]", solver_tolerance);
  if (max_iterations < 1) return bad("max_iterations", ">= 1", max_iterations);
  if (scan_tilts < 0 || scan_tilts > 50) return bad("scan_tilts", "in [0, 50]", scan_tilts);
  if (!(scan_max_tilt > 0 && scan_max_tilt < kHalfPi)) return bad("scan_max_tilt", "in (0, pi/2) rad", scan_max_tilt);
  if (scan_azimuths < 1 || scan_azimuths > 360) return bad("scan_azimuths", "in [1, 360]", scan_azimuths);
  if (scan_rates < 1 || scan_rates > 1000) return bad("scan_rates", "in [1, 1000]", scan_rates);
  if (yaw_damping_starts < 1 || yaw_damping_starts > 100) return bad("yaw_damping_starts", "in [1, 100]", yaw_damping_starts);
  if (yaw_damping_ipopt_starts < 0 || yaw_damping_ipopt_starts > yaw_damping_starts)
    return bad("yaw_damping_ipopt_starts", "in [0, yaw_damping_starts]", yaw_damping_ipopt_starts);
  if (yaw_damping_points != 0 && (yaw_damping_points < 3 || yaw_damping_points > 50))
    return bad("yaw_damping_points", "0 (off) or in [3, 50]", yaw_damping_points);
  if (!(yaw_damping_range > 0 && yaw_damping_range <= 1000))
    return bad("yaw_damping_range", "in (0, 1000] (times k_ref)", yaw_damping_range);
  if (!(yaw_damping_tolerance >= 1e-6 && yaw_damping_tolerance <= 0.1))
    return bad("yaw_damping_tolerance", "in [1e-6, 0.1] (times the range)", yaw_damping_tolerance);
  std::string w;
  if (!kernel.IsValid(&w)) return InvalidBecause(why, "kernel." + w);
  if (!robustness.IsValid(&w)) return InvalidBecause(why, "robustness." + w);
  return true;
}

const char* to_string(SpinLimit l) {
  switch (l) {
    case SpinLimit::kNotFound: return "not_found";
    case SpinLimit::kVehicle: return "vehicle";
    case SpinLimit::kRateCap: return "rate_cap";
    case SpinLimit::kRadiusCap: return "radius_cap";
    case SpinLimit::kRateAndRadiusCaps: return "rate_and_radius_caps";
  }
  return "not_found";
}

YawDampingStudy yaw_damping_study(const Airframe& a, const std::vector<int>& failed_in, const HoverAfterFailureOptions& o) {
  ValidateOrThrow(o, "HoverAfterFailureOptions");
  std::vector<int> failed = failed_in;
  std::sort(failed.begin(), failed.end());
  const HoverModel m = make_hover_model(a, failed);  // validates airframe and indices
  const ScanLpCache cache(m, o, kScanCandidates);
  return run_yaw_damping_study(a, failed, m, o, nullptr, cache);
}

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::kControllable: return "controllable";
    case Verdict::kStill: return "still";
    case Verdict::kSpinning: return "spinning";
    case Verdict::kNone: return "none";
  }
  return "none";
}

std::vector<std::vector<int>> failure_sets(int n, int max_failures) {
  if (n < 1 || n > kMaxRotors) throw std::invalid_argument("failure_sets: num_rotors: expected 1..12, got " + std::to_string(n));
  if (max_failures < 1 || max_failures >= n)
    throw std::invalid_argument("failure_sets: max_failures: expected 1 <= max_failures < " + std::to_string(n) +
                                ", got " + std::to_string(max_failures));
  std::vector<std::vector<int>> out;
  for (int k = 1; k <= max_failures; ++k) {
    std::vector<int> idx(static_cast<size_t>(k));
    for (int i = 0; i < k; ++i) idx[static_cast<size_t>(i)] = i;
    while (true) {
      out.push_back(idx);
      int i = k - 1;
      while (i >= 0 && idx[static_cast<size_t>(i)] == n - k + i) --i;
      if (i < 0) break;
      ++idx[static_cast<size_t>(i)];
      for (int j = i + 1; j < k; ++j) idx[static_cast<size_t>(j)] = idx[static_cast<size_t>(j - 1)] + 1;
    }
  }
  return out;
}

FailureCase classify_failure(const Airframe& a, const std::vector<int>& failed_in, const HoverAfterFailureOptions& o) {
  ValidateOrThrow(o, "HoverAfterFailureOptions");
  std::vector<int> failed = failed_in;
  std::sort(failed.begin(), failed.end());
  const HoverModel m = make_hover_model(a, failed);  // validates airframe and indices
  FailureCase c;
  c.failed = failed;
  RotorMask mask = 0;
  for (int j : failed) mask |= rotor_bit(j);

  // 1. Positive-kernel LP (per command unit, as analysis::positive_kernel_test(airframe, j);
  //    reversible rotors' weights free).
  const TorqueMap A = torque_rows(effectiveness(a, mask, FailedColumns::kRemoved));
  const analysis::PositiveKernelReport k = analysis::positive_kernel_test(A, o.kernel, analysis::reversible_columns(a, mask));
  c.controllable.fault_tolerant = k.fault_tolerant();
  c.controllable.status = k.status;
  c.controllable.kernel_margin = k.margin;
  // 2.-3.
  // The seed scans' LP set-up, shared by the still and spinning searches and the yaw-damping study.
  const ScanLpCache cache(m, o, kScanCandidates);
  c.still = solve_still(m, o, cache);
  // Rotor drag changes only the spinning hover (a still hover does not move through the air).
  const HoverDrag drag = make_hover_drag(a, m);
  c.spinning = drag.any ? solve_spinning_with_drag(m, drag, o) : solve_spinning(m, o, cache);
  const bool yaw_damped = m.k_r > 0 || drag.any;
  c.spinning.decided_by = spin_limit(m, yaw_damped, c.spinning);
  const std::string cap_note = cap_clause(c.spinning, o, yaw_damped);
  if (o.compare_theta_pe_zero && a.num_rotors() == 4 && failed.size() == 1) {
    c.spinning.theta_pe_zero = theta_pe_zero(a, failed[0]);
    const ThetaPeZero& t = c.spinning.theta_pe_zero;
    if (t.margin && c.spinning.margin)
      c.spinning.beats_theta_pe_zero = *c.spinning.margin > *t.margin + o.agreement_tolerance;
  }
  const double tol = 1e-9 * m.F_hi.cwiseAbs().maxCoeff();
  if (c.still.exists && c.spinning.exists && *c.spinning.margin <= *c.still.margin + o.agreement_tolerance) {
    const std::string note = "spinning does not add margin over the still hover" +
                             std::string(c.spinning.tilt < 1e-6 && m.k_r == 0 && !drag.any
                                             ? " (upright without yaw drag: any yaw rate gives the same hover; the one reported is arbitrary)"
                                             : "");
    c.spinning.reason = c.spinning.reason.empty() ? note : c.spinning.reason + "; " + note;
  }
  c.controllable.hover = c.controllable.fault_tolerant && c.still.exists && *c.still.margin > tol;
  const std::string kernel_text = std::string(analysis::to_string(k.status)) +
                                  (k.margin ? ", t* = " + num(*k.margin) : std::string());
  if (c.controllable.hover) {
    c.controllable.reason = "positive kernel (" + kernel_text + ") and a still hover with margin " +
                            num(*c.still.margin) + " N";
  } else if (c.controllable.fault_tolerant) {
    c.controllable.reason = "positive kernel (" + kernel_text + ") but no still hover with a positive margin";
  } else {
    c.controllable.reason = "no full attitude control: " + kernel_text + (k.message.empty() ? "" : " (" + k.message + ")");
  }
  // Verdict: the best that exists.
  std::ostringstream why;
  if (c.controllable.hover) {
    c.verdict = Verdict::kControllable;
    why << "full attitude control at a still hover: " << c.controllable.reason;
  } else if (c.still.exists) {
    c.verdict = Verdict::kStill;
    why << c.controllable.reason << "; still hover with margin " << num(*c.still.margin) << " N at tilt "
        << deg(*c.still.tilt) << " deg";
    if (c.spinning.exists && *c.spinning.margin > *c.still.margin + o.agreement_tolerance)
      why << " (a spinning hover has more margin: " << num(*c.spinning.margin) << " N at yaw rate "
          << num(c.spinning.yaw_rate) << " rad/s" << (cap_note.empty() ? "" : "; " + cap_note) << ")";
  } else if (c.spinning.exists) {
    c.verdict = Verdict::kSpinning;
    why << "no still hover (" << c.still.reason << "); spinning hover with margin " << num(*c.spinning.margin)
        << " N at yaw rate " << num(c.spinning.yaw_rate) << " rad/s, tilt " << deg(c.spinning.tilt) << " deg"
        << (cap_note.empty() ? "" : "; " + cap_note);
  } else {
    c.verdict = Verdict::kNone;
    why << "no still hover (" << c.still.reason << "); no spinning hover (" << c.spinning.reason << ")"
        << (cap_note.empty() ? "" : "; the best margin found is " + cap_note);
  }
  // Yaw-damping study: only without any yaw damping, and only where the spinning hover decides.
  YawDampingStudy& yd = c.spinning.yaw_damping;
  if (a.body.drag_yaw != 0 || a.has_rotor_drag()) {
    yd.reason = "not computed: the airframe has yaw damping (" +
                (a.has_rotor_drag() ? std::string("rotor drag") : "body drag_yaw = " + num(a.body.drag_yaw) + " N m s/rad") + ")";
  } else if (c.verdict != Verdict::kSpinning && c.verdict != Verdict::kNone) {
    yd.reason = std::string("not computed: the verdict is ") + to_string(c.verdict) +
                " (a still hover does not move, so yaw damping does not change it)";
  } else {
    yd = run_yaw_damping_study(a, failed, m, o, &c.spinning, cache);
    if (yd.min_yaw_damping && *yd.min_yaw_damping > 0)
      why << "; the airframe has no yaw damping: with body yaw damping k_r >= " << num(*yd.min_yaw_damping)
          << " N m s/rad a spinning hover exists (yaw-damping study)";
    else if (yd.computed && !yd.min_yaw_damping)
      why << "; the airframe has no yaw damping, and no body yaw damping k_r in [0, " << num(yd.range_max)
          << "] N m s/rad gives a spinning hover (yaw-damping study)";
  }
  c.verdict_reason = why.str();
  c.robustness = case_robustness(a, c, o.robustness);
  return c;
}

HoverAfterFailureReport hover_after_failure(const Airframe& a, const std::vector<std::vector<int>>& sets,
                                            const HoverAfterFailureOptions& o) {
  ValidateOrThrow(o, "HoverAfterFailureOptions");
  HoverAfterFailureReport r;
  r.airframe = a.name;
  r.num_rotors = a.num_rotors();
  r.weight = a.weight();
  r.options = o;
  for (const auto& s : sets) r.cases.push_back(classify_failure(a, s, o));
  return r;
}

}  // namespace ftmr::equilibrium
