// Tests of the recovery envelopes (include/ftmr/scenario/envelope.hpp). Airframe:
// data/airframes/quadrotor_paper.toml (Nam et al. Table 1), rotor R4 (index 3) lost. Every expected
// value names its source: the certificates are recomputed independently with the DENSE reference
// search (minimal_certified_horizon_dense, docs/asmp-horizon.md) from the roll state written out by
// hand (eq. (2)), and re-checked with asmp_feasibility; sharding and threads are checked against
// the unsharded single-thread run (the claim under test is that they change nothing).
#include <catch2/catch.hpp>
#include "paper_vehicle.hpp"
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "ftmr/core/airframe_io.hpp"
#include "ftmr/scenario/envelope.hpp"
#include "ftmr/scenario/run.hpp"

using namespace ftmr;

namespace {

constexpr double kDeg = kScenarioDeg;

using ftmr::test::paper_airframe;
using ftmr::test::paper_model;

/// A small sweep: phi0 in {-30, -10, 10, 30} deg x theta0 in {-20, 0, 20} deg, PD, 6 s runs.
EnvelopeOptions small() {
  EnvelopeOptions o;
  o.phi0_lo = -30 * kDeg;
  o.phi0_hi = 30 * kDeg;
  o.theta0_lo = -20 * kDeg;
  o.theta0_hi = 20 * kDeg;
  o.step = 20 * kDeg;
  o.controllers = {VirtualControl::kPD};
  o.duration = 6.0;
  return o;
}

bool same_run(const EnvelopeRun& a, const EnvelopeRun& b) {
  return a.recovered == b.recovered && a.status == b.status && a.crash_time_s == b.crash_time_s &&
         a.max_attitude_error_rad == b.max_attitude_error_rad && a.sat_time_s == b.sat_time_s &&
         a.sat_excess_max_N == b.sat_excess_max_N && a.final_pe_error_rad == b.final_pe_error_rad;
}

bool same_case(const EnvelopeCase& a, const EnvelopeCase& b) {
  if (a.index != b.index || a.certificates.size() != b.certificates.size() || a.runs.size() != b.runs.size())
    return false;
  for (size_t p = 0; p < a.certificates.size(); ++p) {
    const EnvelopeCertificate &x = a.certificates[p], &y = b.certificates[p];
    if (x.certified != y.certified || x.horizon_s != y.horizon_s || x.certificates != y.certificates ||
        x.reason != y.reason)
      return false;
  }
  for (size_t c = 0; c < a.runs.size(); ++c) {
    if (a.runs[c].size() != b.runs[c].size()) return false;
    for (size_t p = 0; p < a.runs[c].size(); ++p)
      if (!same_run(a.runs[c][p], b.runs[c][p])) return false;
  }
  return true;
}

void require_same_report(const EnvelopeReport& a, const EnvelopeReport& b) {
  REQUIRE(a.cases.size() == b.cases.size());
  for (size_t i = 0; i < a.cases.size(); ++i) CHECK(same_case(a.cases[i], b.cases[i]));
  REQUIRE(a.summaries.size() == b.summaries.size());
  for (size_t c = 0; c < a.summaries.size(); ++c) {
    const EnvelopeSummary &x = a.summaries[c], &y = b.summaries[c];
    CHECK(x.cells == y.cells);
    CHECK(x.certified == y.certified);
    CHECK(x.simulated_recovered == y.simulated_recovered);
    CHECK(x.certified_and_recovered == y.certified_and_recovered);
    CHECK(x.certified_but_failed == y.certified_but_failed);
    CHECK(x.certified_share == y.certified_share);
    CHECK(x.mean_max_attitude_error_rad == y.mean_max_attitude_error_rad);  // optionals: equal values or both empty
  }
  CHECK(a.status == b.status);
  CHECK(a.message == b.message);
}

}  // namespace

TEST_CASE("envelope: certificates agree with the dense reference search from the hand-written roll state",
          "[scenario][envelope]") {
  EnvelopeOptions o = small();
  o.phi_pe = {20 * kDeg, 40 * kDeg};
  const EnvelopeReport r = run_envelope(paper_airframe(), o);
  const QuadFaultModel q = paper_model();
  // Grid: (30 - (-30)) / 20 + 1 = 4 rolls, (20 - (-20)) / 20 + 1 = 3 pitches, row-major.
  REQUIRE(r.n_phi == 4);
  REQUIRE(r.n_theta == 3);
  REQUIRE(r.cases.size() == 12);
  REQUIRE(r.phi_pe.size() == 2);
  int certified = 0;
  for (const EnvelopeCase& cs : r.cases) {
    const double phi0 = -30 * kDeg + static_cast<double>(cs.index / 3) * 20 * kDeg;
    for (size_t p = 0; p < r.phi_pe.size(); ++p) {
      // At rest phi_dot0 = p + (q sin phi + r cos phi) tan theta = 0 (eq. (2)), yaw rate 0.
      RollInitial in;
      in.phi = phi0;
      const AsmpHorizon dense = minimal_certified_horizon_dense(q, 0.0, in, r.phi_pe[p], 0.0, o.horizon_search);
      const EnvelopeCertificate& c = cs.certificates[p];
      INFO("case " << cs.index << " phi_PE " << r.phi_pe[p] / kDeg);
      CHECK(c.certified == static_cast<bool>(dense));
      if (c.certified && dense) {
        // The pruned search finds the dense search's bracket (docs/asmp-horizon.md): within tol.
        CHECK(std::abs(c.horizon_s - dense.T) <= o.horizon_search.tol + 1e-12);
        // And the horizon it returns is certified by eq. (29) itself.
        CHECK(asmp_feasibility(q, make_asmp(0.0, c.horizon_s, in, r.phi_pe[p]), 0.0).status == PlanStatus::kOk);
        ++certified;
      } else {
        CHECK_FALSE(c.reason.empty());
      }
    }
  }
  // The roll-only certificate cannot depend on theta0 from rest (the three pitches of a roll agree).
  for (size_t i = 0; i < r.cases.size(); i += 3)
    for (size_t j = 1; j < 3; ++j)
      for (size_t p = 0; p < r.phi_pe.size(); ++p)
        CHECK(r.cases[i].certificates[p].certified == r.cases[i + j].certificates[p].certified);
  // Something is certified at all: rest-to-rest from phi0 = 10 deg to 20 / 40 deg lies inside the
  // eq. (29) range [0, 60] deg of Remark 4 (docs/papers.md), so the test is not vacuous.
  CHECK(certified > 0);
}

TEST_CASE("envelope: initial rates enter the certificate through eq. (2)", "[scenario][envelope]") {
  EnvelopeOptions o = small();
  o.r0 = 2.0;  // rad/s, the BM_EnvelopeCells set-up of docs/asmp-horizon.md
  o.duration = 1.0;
  const EnvelopeReport r = run_envelope(paper_airframe(), o);
  const QuadFaultModel q = paper_model();
  for (const EnvelopeCase& cs : r.cases) {
    const double phi0 = -30 * kDeg + static_cast<double>(cs.index / 3) * 20 * kDeg;
    const double theta0 = -20 * kDeg + static_cast<double>(cs.index % 3) * 20 * kDeg;
    RollInitial in;
    in.phi = phi0;
    in.phi_dot = 2.0 * std::cos(phi0) * std::tan(theta0);  // eq. (2) with p = q = 0
    const AsmpHorizon dense = minimal_certified_horizon_dense(q, 0.0, in, 40 * kDeg, 2.0, o.horizon_search);
    INFO("case " << cs.index);
    CHECK(cs.certificates[0].certified == static_cast<bool>(dense));
  }
}

TEST_CASE("envelope: recovered means no crash and at the PE at the end, summary counts add up",
          "[scenario][envelope]") {
  EnvelopeOptions o = small();
  o.controllers = {VirtualControl::kPD, VirtualControl::kBSC};
  const EnvelopeReport r = run_envelope(paper_airframe(), o);
  REQUIRE(r.summaries.size() == 2);
  for (size_t c = 0; c < 2; ++c) {
    long cert = 0, rec = 0, both = 0, simonly = 0, failed = 0, cbf = 0;
    for (const EnvelopeCase& cs : r.cases) {
      const EnvelopeRun& e = cs.runs[c][0];
      // Definition (envelope.hpp): recovered iff no crash and |phi - phi_PE| + |theta| <= tol.
      CHECK(e.recovered == (!e.crash_time_s && e.status != ClosedLoopStatus::kSimulatorRejected &&
                            e.final_pe_error_rad <= o.pe_tolerance));
      const bool ce = cs.certificates[0].certified;
      cert += ce;
      rec += e.recovered;
      both += ce && e.recovered;
      simonly += !ce && e.recovered;
      failed += !ce && !e.recovered;
      cbf += ce && !e.recovered;
    }
    const EnvelopeSummary& s = r.summaries[c];
    CHECK(s.cells == 12);
    CHECK(s.certified == cert);
    CHECK(s.simulated_recovered == rec);
    CHECK(s.certified_and_recovered == both);
    CHECK(s.simulated_only == simonly);
    CHECK(s.failed == failed);
    CHECK(s.certified_but_failed == cbf);
    CHECK(s.certified_but_failed_cases.size() == static_cast<size_t>(cbf));
    if (rec > 0) {
      REQUIRE(s.certified_share);
      CHECK(*s.certified_share == static_cast<double>(both) / static_cast<double>(rec));
    }
    CHECK(s.certified_class == both);  // one candidate: certified and recovered = class certified
    CHECK((s.certified_class + s.simulated_only + s.failed + s.certified_but_failed) == s.cells);
  }
}

TEST_CASE("envelope: shards and threads change nothing", "[scenario][envelope]") {
  EnvelopeOptions o = small();
  o.phi_pe = {20 * kDeg, 40 * kDeg};
  o.duration = 3.0;
  const EnvelopeReport one = run_envelope(paper_airframe(), o);
  EnvelopeHooks two;
  two.threads = 2;
  require_same_report(one, run_envelope(paper_airframe(), o, two));
  // Shards 0/2 (even indices) and 1/2 (odd), assembled: the unsharded report.
  std::vector<EnvelopeCase> all;
  for (int k = 0; k < 2; ++k) {
    EnvelopeOptions s = o;
    s.shard_index = k;
    s.shard_count = 2;
    const EnvelopeReport part = run_envelope(paper_airframe(), s, two);
    CHECK(part.cases.size() == 6);  // 12 cases, index % 2 == k
    for (const EnvelopeCase& cs : part.cases) CHECK(cs.index % 2 == k);
    all.insert(all.end(), part.cases.begin(), part.cases.end());
  }
  CHECK(check_envelope_cases(all, 12).complete());
  require_same_report(one, assemble_envelope(envelope_layout(paper_airframe(), o), all));
  // A shard beyond the cases is empty, not an error.
  EnvelopeOptions far = o;
  far.shard_index = 20;
  far.shard_count = 21;
  const EnvelopeReport empty = run_envelope(paper_airframe(), far);
  CHECK(empty.cases.empty());
  // ... and says so: status empty, no statistics of nothing (no mean, no share).
  CHECK(empty.status == EnvelopeStatus::kEmpty);
  for (const EnvelopeSummary& s : empty.summaries) {
    CHECK(s.cells == 0);
    CHECK_FALSE(s.mean_max_attitude_error_rad);
    CHECK_FALSE(s.certified_share);
  }
}

TEST_CASE("envelope: a certified cell that fails in simulation is classified and reported, never hidden",
          "[scenario][envelope]") {
  // A hand-built report: one candidate, two controllers, two cases.
  EnvelopeOptions o = small();
  o.phi0_hi = o.phi0_lo;      // 1 roll
  o.theta0_hi = o.theta0_lo + o.step;  // 2 pitches
  o.controllers = {VirtualControl::kPD, VirtualControl::kSMC};
  EnvelopeReport layout = envelope_grid(o, {o.phi_pe[0]}, {});
  REQUIRE(layout.total_cases == 2);
  EnvelopeCase a, b;
  a.index = 0;
  b.index = 1;
  EnvelopeCertificate yes, no;
  yes.certified = true;
  yes.horizon_s = 1.2;
  no.reason = "none";
  a.certificates = {yes};
  b.certificates = {no};
  EnvelopeRun ok, crash;
  ok.recovered = true;
  ok.max_attitude_error_rad = 0.3;
  crash.recovered = false;
  crash.crash_time_s = 0.7;
  crash.max_attitude_error_rad = 1.6;
  a.runs = {{ok}, {crash}};  // PD recovers, SMC crashes from the certified cell
  b.runs = {{ok}, {crash}};  // not certified: simulated only (PD) / failed (SMC)
  const EnvelopeReport r = assemble_envelope(layout, {b, a});
  REQUIRE(r.cases.size() == 2);
  CHECK(r.cases[0].index == 0);  // sorted by index
  CHECK(envelope_verdict(r.cases[0], 0).klass == EnvelopeClass::kCertified);
  CHECK(envelope_verdict(r.cases[0], 1).klass == EnvelopeClass::kCertifiedButFailed);
  CHECK(envelope_verdict(r.cases[1], 0).klass == EnvelopeClass::kSimulatedOnly);
  CHECK(envelope_verdict(r.cases[1], 1).klass == EnvelopeClass::kFailed);
  CHECK(r.status == EnvelopeStatus::kCertifiedButFailed);
  CHECK(r.message.find("certified by eq. (29) but did not recover") != std::string::npos);
  const EnvelopeSummary& pd = r.summaries[0];
  const EnvelopeSummary& smc = r.summaries[1];
  CHECK(pd.certified_share == 0.5);  // 1 certified of 2 recovered
  CHECK(pd.certified_but_failed == 0);
  CHECK(smc.certified_but_failed == 1);
  CHECK(smc.certified_but_failed_cases == std::vector<long>{0});
  CHECK_FALSE(smc.certified_share);  // nothing recovered: no share
  REQUIRE(pd.mean_max_attitude_error_rad);
  CHECK(*pd.mean_max_attitude_error_rad == Approx(0.3));
  // Duplicates and foreign indices are refused.
  CHECK_THROWS_AS(assemble_envelope(layout, {a, a}), std::invalid_argument);
  EnvelopeCase c = a;
  c.index = 2;
  CHECK_THROWS_AS(assemble_envelope(layout, {c}), std::invalid_argument);
  const EnvelopeCaseCheck ck = check_envelope_cases({a, a, c}, 2);
  CHECK(ck.missing == std::vector<long>{1});
  CHECK(ck.duplicate == std::vector<long>{0});
  CHECK(ck.out_of_range == std::vector<long>{2});
}

TEST_CASE("envelope: the best phi_PE of a cell is the recovered candidate with the least attitude error",
          "[scenario][envelope]") {
  EnvelopeCase cs;
  cs.certificates.resize(3);
  EnvelopeRun a, b, c;
  a.max_attitude_error_rad = 0.1;  // not recovered: never preferred to a recovered one
  b.recovered = true;
  b.max_attitude_error_rad = 0.5;
  c.recovered = true;
  c.max_attitude_error_rad = 0.4;
  cs.runs = {{a, b, c}};
  CHECK(envelope_verdict(cs, 0).best == 2);
  cs.runs = {{a, a, a}};
  CHECK(envelope_verdict(cs, 0).best == 0);  // none recovered: least error, first wins ties
}

TEST_CASE("envelope options: invalid fields are named, the work limits use the scenario limits",
          "[scenario][envelope]") {
  std::string why;
  EnvelopeOptions o;
  CHECK(o.IsValid(&why));
  o.step = 0;
  CHECK_FALSE(o.IsValid(&why));
  CHECK(why.rfind("step: expected", 0) == 0);
  o = EnvelopeOptions{};
  o.shard_index = 2;
  o.shard_count = 2;
  CHECK_FALSE(o.IsValid(&why));
  CHECK(why.rfind("shard_index: expected", 0) == 0);
  o = EnvelopeOptions{};
  o.phi0_hi = o.phi0_lo - 0.1;
  CHECK_FALSE(o.IsValid(&why));
  CHECK(why.rfind("phi0_hi: expected", 0) == 0);
  o = EnvelopeOptions{};
  o.controllers = {VirtualControl::kPD, VirtualControl::kPD};
  CHECK_FALSE(o.IsValid(&why));
  CHECK(why.rfind("controllers: expected distinct", 0) == 0);
  o = EnvelopeOptions{};
  o.horizon_search.grid = 1;
  CHECK_FALSE(o.IsValid(&why));
  CHECK(why.rfind("horizon_search.grid", 0) == 0);
  CHECK_THROWS_AS(run_envelope(paper_airframe(), o), std::invalid_argument);

  // Work: 80 / 1e-4 + 1 = 800001 per axis -> 6.4e11 cells > max_grid_cells 1e6 (work.hpp).
  o = EnvelopeOptions{};
  o.step = 1e-4 * kDeg;
  const EnvelopeWork w = estimate_envelope_work(o);
  CHECK(w.n_phi == 800001);
  CHECK(envelope_work_violation(o).find("cells; the limit is 1e+06") != std::string::npos);
  // Default sweep: 17 x 17 = 289 cases, 3 controllers x 1 candidate, 1500 steps: within limits.
  o = EnvelopeOptions{};
  CHECK(estimate_envelope_work(o).cases == 289);
  CHECK(estimate_envelope_work(o).steps_per_run == 1500);
  CHECK(envelope_work_violation(o).empty());
  // Shard 1 of 4 of 289 cases: indices 1, 5, ..., 285 -> 72.
  o.shard_index = 1;
  o.shard_count = 4;
  CHECK(estimate_envelope_work(o).shard_cases == 72);
  // 1e10 steps (work.hpp max_total_steps): dt 1e-6 s over 15 s = 1.5e7 steps x 867 runs.
  o = EnvelopeOptions{};
  o.dt = 1e-6;
  CHECK(envelope_work_violation(o).find("steps in one invocation") != std::string::npos);
}

TEST_CASE("envelope: a vehicle the planner cannot fly is refused", "[scenario][envelope]") {
  EnvelopeOptions o = small();
  o.failed_rotor = 7;  // the quadrotor has rotors 0..3
  CHECK_THROWS_AS(envelope_layout(paper_airframe(), o), std::invalid_argument);
  o = small();
  o.phi_pe = {85 * kDeg};  // beyond the PE-feasible range [0, 64.46] deg (docs/results.md, optimise-phiPE)
  CHECK_THROWS_WITH(envelope_layout(paper_airframe(), o), Catch::Contains("PE-feasible"));
}

TEST_CASE("envelope_draw: seeded by (seed, cell, draw) only, uniform on [-f, f]", "[scenario][envelope]") {
  EnvelopeUncertainty u;
  u.mass = 0.1;
  u.inertia = 0.2;
  u.thrust = 0.05;
  u.draws = 8;
  u.seed = 7;
  const EnvelopeDraw a = envelope_draw(u, 12, 3), b = envelope_draw(u, 12, 3);
  CHECK(a.mass == b.mass);
  CHECK(a.inertia == b.inertia);
  CHECK(a.thrust == b.thrust);
  // Other cell, other draw, other seed: other numbers (the draws count is not an input).
  CHECK(envelope_draw(u, 13, 3).mass != a.mass);
  CHECK(envelope_draw(u, 12, 4).mass != a.mass);
  EnvelopeUncertainty w = u;
  w.draws = 2;
  CHECK(envelope_draw(w, 12, 3).mass == a.mass);
  w.seed = 8;
  CHECK(envelope_draw(w, 12, 3).mass != a.mass);
  // Uniform on [-f, f]: mean 0 and variance f^2 / 3. Over n = 3000 draws the sample mean has sd
  // f / sqrt(3 n) = 0.0105 f (bound 0.05 f: 4.7 sd) and the sample variance about
  // sqrt(0.8 / n) sigma^2 = 0.016 sigma^2 (uniform kurtosis 1.8; bound 10 %: 6 sd).
  const int n = 3000;
  double sum[3] = {0, 0, 0}, sq[3] = {0, 0, 0};
  const double f[3] = {u.mass, u.inertia, u.thrust};
  for (int i = 0; i < n; ++i) {
    const EnvelopeDraw d = envelope_draw(u, i / 8, i % 8);
    const double x[3] = {d.mass, d.inertia, d.thrust};
    for (int k = 0; k < 3; ++k) {
      CHECK(std::abs(x[k]) <= f[k]);
      sum[k] += x[k];
      sq[k] += x[k] * x[k];
    }
  }
  for (int k = 0; k < 3; ++k) {
    const double mean = sum[k] / n, var = sq[k] / n - mean * mean;
    CHECK(std::abs(mean) < 0.05 * f[k]);
    CHECK(var == Approx(f[k] * f[k] / 3).epsilon(0.1));
  }
}

TEST_CASE("perturbed_airframe: mass, inertia and every rotor's thrust limit scaled", "[scenario][envelope]") {
  const Airframe& a = paper_airframe();
  const EnvelopeDraw d{0.1, -0.2, 0.05};
  const Airframe p = perturbed_airframe(a, d);
  CHECK(p.body.mass == Approx(1.1 * a.body.mass).epsilon(1e-15));
  CHECK((p.body.inertia - 0.8 * a.body.inertia).norm() <= 1e-14 * a.body.inertia.norm());
  for (size_t i = 0; i < a.rotors.size(); ++i) {
    CHECK(p.rotors[i].command_max == Approx(1.05 * a.rotors[i].command_max).epsilon(1e-15));
    CHECK(p.rotors[i].thrust_coefficient == a.rotors[i].thrust_coefficient);
  }
  // The fault model's F_max = k command_max (planner/quad_fault_model.hpp) follows.
  const QuadFaultModelResult qa = quad_fault_model(a, 3), qp = quad_fault_model(p, 3);
  CHECK(qp.model.Fmax == Approx(1.05 * qa.model.Fmax).epsilon(1e-12));
  CHECK(qp.model.m == Approx(1.1 * qa.model.m).epsilon(1e-12));
}
