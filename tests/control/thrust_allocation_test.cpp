// ThrustAllocation::kLimitAware of the NDI FTC (control/ndi_ftc.hpp), on the 30 g test vehicle of
// docs/vehicle-defaults.md (tests/scenario/data/vehicles/micro_30g.toml, 2 F_max / m g = 1.125) at the start of the
// scenario-I draw phi0 = 39.4 deg, where the NDI command leaves the rotor limits
// (m g / cos(39.4 deg) = 0.381 N > 2 F_max = 0.331 N). Checked against an independent brute-force
// minimisation of the same weighted residual |W (J f + J h u(F) - nu)| over a 61^3 grid of the
// box 0 <= F <= F_max (no grid point may beat it) and against the KKT conditions of that convex
// box-constrained least-squares problem.
#include <catch2/catch.hpp>

#include "alloc_counter.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "ftmr/control/ndi_ftc.hpp"
#include "ftmr/core/airframe_io.hpp"

using namespace ftmr;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180;

QuadFaultModel micro() {
  const Airframe a = load_airframe(std::string(FTMR_TEST_DIR) + "/../scenario/data/vehicles/micro_30g.toml");
  const QuadFaultModelResult q = quad_fault_model(a, 3);
  REQUIRE(q);
  return q.model;
}

/// Weighted residual of thrusts F (paper F1..F3) against the virtual control of `out`.
double residual(const QuadFaultModel& q, const State& x, const NdiOutput& out, const Vec3& F, double wz) {
  const NdiTerms t = ndi_terms(q, to_paper_frame(q, x));
  const Vec3 e = t.jf + t.jh * reduced_inputs(q, F) - out.nu;
  return std::hypot(e[0], e[1], wz * e[2]);
}

State tilted_start(double phi) {
  State x = State::Zero();
  x[kZ] = 3;
  x[kPhi] = phi;
  return x;
}

AttitudeReference hold(double phi) {  // the ASMP's first sample: hold the start roll and altitude
  AttitudeReference ref;
  ref.phi = phi;
  ref.z = 3;
  return ref;
}

}  // namespace

TEST_CASE("Limit-aware allocation: within the limits it is the NDI command itself", "[control][allocation]") {
  const QuadFaultModel q = micro();
  NdiFtcOptions o;
  NdiFtc plain(q, o);
  o.allocation = ThrustAllocation::kLimitAware;
  NdiFtc aware(q, o);
  const State x = tilted_start(10 * kDeg);  // m g / cos(10 deg) = 0.299 N < 2 F_max
  const NdiOutput a = plain.compute(x, hold(10 * kDeg), 1e-3);
  const NdiOutput b = aware.compute(x, hold(10 * kDeg), 1e-3);
  REQUIRE(a);
  REQUIRE(((a.thrust_paper.array() >= 0).all() && (a.thrust_paper.array() <= q.Fmax).all()));
  CHECK(b.thrust_paper == a.thrust_paper);
  CHECK(b.u == a.u);
  CHECK(b.demand_excess == 0.0);  // nothing was cut
  CHECK(a.demand_excess == 0.0);  // kUnclipped never reports it (the plant's clipping does)
}

TEST_CASE("Limit-aware allocation: outside the limits it is the box-constrained optimum", "[control][allocation]") {
  const QuadFaultModel q = micro();
  for (VirtualControl law : {VirtualControl::kPD, VirtualControl::kSMC, VirtualControl::kBSC}) {
    INFO(to_string(law));
    NdiFtcOptions o;
    o.law = law;
    NdiFtc plain(q, o);
    o.allocation = ThrustAllocation::kLimitAware;
    NdiFtc aware(q, o);
    const State x = tilted_start(39.4 * kDeg);
    const NdiOutput a = plain.compute(x, hold(39.4 * kDeg), 1e-3);
    const NdiOutput b = aware.compute(x, hold(39.4 * kDeg), 1e-3);
    REQUIRE(a);
    REQUIRE(b);
    const Vec3 Fa = a.thrust_paper.head<3>(), Fb = b.thrust_paper.head<3>();
    REQUIRE(((Fa.array() < 0).any() || (Fa.array() > q.Fmax).any()));  // the case of interest
    CHECK(((Fb.array() >= 0).all() && (Fb.array() <= q.Fmax).all()));
    CHECK(b.thrust_paper[3] == 0.0);
    // The demand the allocation cut = the unclipped command's distance from [0, F_max], computed
    // here from the kUnclipped output (the plant's clipping excess of that command).
    const double cut = std::max((Fa.array() - q.Fmax).maxCoeff(), (-Fa.array()).maxCoeff());
    CHECK(cut > 0);
    CHECK(b.demand_excess == Approx(cut).epsilon(1e-12));
    CHECK(a.demand_excess == 0.0);
    const double wz = o.altitude_weight;
    const double rb = residual(q, x, b, Fb, wz);
    // Never worse than the plant's per-rotor clipping of the unclipped command.
    CHECK(rb <= residual(q, x, b, Fa.cwiseMax(0.0).cwiseMin(q.Fmax), wz) + 1e-12);
    double grid_best = 1e300;
    const int n = 60;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j)
        for (int k = 0; k <= n; ++k)
          grid_best = std::min(grid_best, residual(q, x, b, Vec3(i, j, k) * (q.Fmax / n), wz));
    CHECK(rb <= grid_best * (1 + 1e-9) + 1e-12);  // the exact optimum is not beaten by any grid point
    // KKT conditions of the convex box QP min |W (M F - c)|^2 (independent of the 27-set enumeration):
    // gradient g = M^T W^2 (M F - c) zero on free thrusts, >= 0 at F_i = 0, <= 0 at F_i = F_max.
    const NdiTerms t = ndi_terms(q, to_paper_frame(q, x));
    Mat3 M;
    for (int i = 0; i < 3; ++i) M.col(i) = t.jh * reduced_inputs(q, Vec3::Unit(i));  // u(F) is linear (eq. (5))
    const Vec3 w2(1, 1, wz * wz);
    const Vec3 g = M.transpose() * w2.asDiagonal() * (M * Fb - (b.nu - t.jf));
    const double tol = 1e-9 * M.squaredNorm() * q.Fmax;
    for (int i = 0; i < 3; ++i) {
      INFO("F" << i + 1 << " = " << Fb[i] << " N, gradient " << g[i]);
      if (Fb[i] <= 1e-12) CHECK(g[i] >= -tol);
      else if (Fb[i] >= q.Fmax - 1e-12) CHECK(g[i] <= tol);
      else CHECK(std::abs(g[i]) <= tol);
    }
  }
}

TEST_CASE("Limit-aware allocation does not allocate", "[control][allocation][alloc]") {
  const QuadFaultModel q = micro();
  NdiFtcOptions o;
  o.allocation = ThrustAllocation::kLimitAware;
  NdiFtc ftc(q, o);
  State x = tilted_start(39.4 * kDeg);
  const AttitudeReference ref = hold(39.4 * kDeg);
  const long before = ftmr::test::allocation_count();
  double sink = 0;
  for (int k = 0; k < 100; ++k) {
    x[kPhi] += 1e-4;
    sink += ftc.compute(x, ref, 1e-3).u[0];
  }
  const long after = ftmr::test::allocation_count();
  CHECK(after == before);
  CHECK(std::isfinite(sink));
}

TEST_CASE("Limit-aware allocation: altitude_weight outside 0 < w <= 1 is refused by name", "[control][allocation]") {
  NdiFtcOptions o;
  o.altitude_weight = 0;
  std::string why;
  CHECK_FALSE(o.IsValid(&why));
  CHECK(why.find("altitude_weight") != std::string::npos);
}
