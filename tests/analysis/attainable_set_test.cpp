// Tests of the attainable torque set T(v) (include/ftmr/analysis/attainable_set.hpp).
// Expected values come from hand derivations (stated at each case), from an LP solved by a second
// method (CGAL exact LP: support_lp / reach_lp), and from LP duality evaluated here in plain Eigen.
#include "ftmr/analysis/attainable_set.hpp"

#include <Eigen/LU>
#include <Eigen/QR>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>

#include "ftmr/core/airframe_io.hpp"
#include "ftmr/core/effectiveness.hpp"

using namespace ftmr;
using namespace ftmr::analysis;

namespace {

constexpr double kPi = 3.14159265358979323846;

Airframe hexacopter() { return load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/hexacopter_paper.toml"); }

struct Slice {
  TorqueMap A;
  RotorVec a, lo, hi;
};

/// Torque map, f_z row and box of the healthy rotors (failed removed).
Slice slice_of(const Airframe& af, RotorMask failed) {
  const WrenchMap W = effectiveness(af, failed, FailedColumns::kRemoved);
  Slice s{torque_rows(W), W.row(5).transpose(), RotorVec(W.cols()), RotorVec(W.cols())};
  for (int i = 0, k = 0; i < af.num_rotors(); ++i)
    if (!(failed & rotor_bit(i))) {
      s.lo[k] = af.rotors[static_cast<size_t>(i)].command_min;
      s.hi[k] = af.rotors[static_cast<size_t>(i)].command_max;
      ++k;
    }
  return s;
}

/// Support by LP duality (independent of the hull and of CGAL):
///   h(d) = max { c.u : a.u = v, lo <= u <= hi },  c = A^T d
///        = min_lambda [ lambda v + sum_i max((c_i - lambda a_i) lo_i, (c_i - lambda a_i) hi_i) ]
/// (strong duality; the dual function is convex piecewise linear with kinks at lambda = c_i / a_i
/// and tends to +inf on both sides when vmin < v < vmax, so its minimum is at a kink). Needs a_i != 0.
double support_by_duality(const Slice& s, double v, const Vec3& d) {
  const RotorVec c = s.A.transpose() * d;
  double best = INFINITY;
  for (Eigen::Index k = 0; k < c.size(); ++k) {
    const double lambda = c[k] / s.a[k];
    double g = lambda * v;
    for (Eigen::Index i = 0; i < c.size(); ++i) {
      const double r = c[i] - lambda * s.a[i];
      g += std::max(r * s.lo[i], r * s.hi[i]);
    }
    best = std::min(best, g);
  }
  return best;
}

Vec3 random_unit(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vec3 d(n(rng), n(rng), n(rng));
  return d.normalized();
}

}  // namespace

TEST_CASE("attainable set: unit box slab, hand-derived polytope", "[analysis][attainable]") {
  // A = [I3 | 0] (tau = u1..u3), a = [1 1 1 1], box [-1, 1]^4, v = 0:
  //   T = { tau in [-1,1]^3 : u4 = -(tau_x+tau_y+tau_z) in [-1,1] } = cube cut by |sum tau| <= 1.
  // Each plane sum = +-1 passes through three cube vertices (e.g. (1,1,-1) perms), so T is the
  // convex hull of the 6 cube vertices with sum +-1 (a triangular antiprism): 6 vertices,
  // 8 facets (2 cut triangles + 6 cube-face triangles). Distances of 0: to sum = +-1 is 1/sqrt(3),
  // to x = +-1 is 1, so radius = 1/sqrt(3), closest normal +-(1,1,1)/sqrt(3). Axis reach along e_x:
  // t <= 1 (cube) and t <= 1 (sum): 1; max tau_x over T = 1 (vertex (1,1,-1)).
  TorqueMap A = TorqueMap::Zero(3, 4);
  A.leftCols<3>().setIdentity();
  RotorVec a = RotorVec::Ones(4), lo = -RotorVec::Ones(4), hi = RotorVec::Ones(4);
  const AttainableSetReport r = attainable_torque_set(A, a, lo, hi, 0.0);
  INFO(r.message);
  CHECK(r.status == AttainableStatus::kOk);
  CHECK(r.num_vertices() == 6);
  CHECK(r.num_facets() == 8);
  CHECK(r.radius == Approx(1.0 / std::sqrt(3.0)).epsilon(1e-12));
  CHECK(std::abs(r.closest_facet_normal.dot(Vec3::Ones().normalized())) == Approx(1.0).epsilon(1e-12));
  for (int k = 0; k < 3; ++k) {
    CHECK(r.max_torque_positive[k] == Approx(1.0).epsilon(1e-12));
    CHECK(r.max_torque_negative[k] == Approx(1.0).epsilon(1e-12));
    CHECK(r.axis_reach_positive[k] == Approx(1.0).epsilon(1e-12));
    CHECK(r.axis_reach_negative[k] == Approx(1.0).epsilon(1e-12));
  }
  // Support along (1,1,1)/sqrt(3): max sum = 1 -> 1/sqrt(3). Reach along it: t*sqrt(3) <= 1.
  CHECK(support(r, Vec3::Ones().normalized()) == Approx(1.0 / std::sqrt(3.0)).epsilon(1e-12));
  CHECK(reach(r, Vec3::Ones().normalized()) == Approx(1.0 / std::sqrt(3.0)).epsilon(1e-12));

  SECTION("arbitrary required thrust v = 0.5") {
    // u4 = 0.5 - sum in [-1, 1]  ->  -0.5 <= sum <= 1.5: nearest plane sum = -0.5 at 0.5/sqrt(3),
    // outward normal -(1,1,1)/sqrt(3). Cube vertex sums are -3, -1, 1, 3: sum = 1.5 cuts the
    // three edges at corner (1,1,1) (triangle), sum = -0.5 the six edges joining sum -1 to sum 1
    // vertices (hexagon); with the three sum-1 cube vertices: 12 vertices; facets: 6 cube faces
    // (each keeps a 2-D piece) + 2 cuts = 8.
    AttainableSetOptions o;
    o.required_thrust = 0.5;
    const AttainableSetReport r2 = attainable_torque_set(A, a, lo, hi, 0.5, o);
    CHECK(r2.status == AttainableStatus::kOk);
    CHECK(r2.radius == Approx(0.5 / std::sqrt(3.0)).epsilon(1e-12));
    CHECK(r2.closest_facet_normal.dot(-Vec3::Ones().normalized()) == Approx(1.0).epsilon(1e-12));
    CHECK(r2.num_vertices() == 12);
    CHECK(r2.num_facets() == 8);
  }
  SECTION("thrust at and beyond the end of its range") {
    // max a.u over the box = 4 (u = 1): v = 4 leaves the single point tau = (1,1,1) (degenerate);
    // v = 4.5 is unreachable.
    CHECK(attainable_torque_set(A, a, lo, hi, 4.0).status == AttainableStatus::kDegenerate);
    const AttainableSetReport out = attainable_torque_set(A, a, lo, hi, 4.5);
    CHECK(out.status == AttainableStatus::kThrustNotAttainable);
    CHECK(out.radius == 0.0);
    CHECK(out.vertices.empty());
  }
  SECTION("origin outside: shifted box") {
    // Box [0, 1]^4, a = [0 0 0 1], v = 0.5: T = [0,1]^3, tau = 0 is a vertex (on the boundary).
    RotorVec a4 = RotorVec::Zero(4);
    a4[3] = 1.0;
    const AttainableSetReport rb = attainable_torque_set(A, a4, RotorVec::Zero(4), RotorVec::Ones(4), 0.5);
    CHECK(rb.status == AttainableStatus::kHoverOnBoundary);
    CHECK(rb.radius == 0.0);
    CHECK(rb.num_vertices() == 8);
    CHECK(rb.num_facets() == 6);
    // Box [0.25, 1] on u1: tau_x >= 0.25, so tau = 0 is outside by 0.25 (signed margin -0.25).
    RotorVec lo2 = RotorVec::Zero(4);
    lo2[0] = 0.25;
    const AttainableSetReport ro = attainable_torque_set(A, a4, lo2, RotorVec::Ones(4), 0.5);
    CHECK(ro.status == AttainableStatus::kHoverNotAttainable);
    CHECK(ro.radius == Approx(-0.25).epsilon(1e-12));
    CHECK(ro.closest_facet_normal.dot(-Vec3::UnitX()) == Approx(1.0).epsilon(1e-12));
    CHECK(reach(ro, Vec3::UnitX()) == 0.0);
  }
  SECTION("rank-deficient torque map") {
    TorqueMap A2 = A;
    A2.row(2).setZero();  // no tau_z at all: T is flat
    CHECK(attainable_torque_set(A2, a, lo, hi, 0.0).status == AttainableStatus::kDegenerate);
  }
}

TEST_CASE("attainable set: invalid input is rejected with a named argument", "[analysis][attainable]") {
  TorqueMap A = TorqueMap::Identity(3, 4);
  RotorVec a = RotorVec::Ones(4), lo = RotorVec::Zero(4), hi = RotorVec::Ones(4);
  AttainableSetOptions bad;
  bad.boundary_tolerance = 0.0;
  CHECK_THROWS_WITH(attainable_torque_set(A, a, lo, hi, 1.0, bad), Catch::Contains("boundary_tolerance"));
  CHECK_THROWS_WITH(attainable_torque_set(A, a, hi, lo, 1.0), Catch::Contains("lo < hi"));
  CHECK_THROWS_WITH(attainable_torque_set(A, RotorVec::Ones(3), lo, hi, 1.0), Catch::Contains("expected size 4"));
  CHECK_THROWS_WITH(attainable_torque_set(A, a, lo, hi, NAN), Catch::Contains("required_thrust"));
  const Airframe hex = hexacopter();
  CHECK_THROWS_WITH(attainable_torque_set(hex, rotor_bit(6)), Catch::Contains("failed"));
  CHECK_THROWS_WITH(support_lp(A, a, lo, hi, 1.0, Vec3::Zero()), Catch::Contains("direction"));
}

TEST_CASE("attainable set: hull support equals LP duality and the CGAL LP", "[analysis][attainable]") {
  // Two independent computations of h(d) = max d.tau over T(m g) for 40 seeded random directions.
  const Airframe hex = hexacopter();
  std::mt19937 rng(20240601);
  for (double theta_deg : {90.0, 73.0, 60.0}) {
    const Airframe af = with_uniform_tilt(hex, theta_deg * kPi / 180.0);
    for (RotorMask failed : {RotorMask{0}, rotor_bit(1), rotor_bit(4)}) {
      const Slice s = slice_of(af, failed);
      const AttainableSetReport r = attainable_torque_set(af, failed);
      REQUIRE(r.num_vertices() > 0);
      for (int k = 0; k < 40; ++k) {
        const Vec3 d = random_unit(rng);
        INFO("theta " << theta_deg << " failed mask " << failed << " d " << d.transpose());
        const double h_hull = support(r, d);
        CHECK(h_hull == Approx(support_by_duality(s, af.weight(), d)).epsilon(1e-9).margin(1e-12));
        if (k < 8) {  // exact LP is slower: a subset
          const TorqueLpResult lp = support_lp(s.A, s.a, s.lo, s.hi, af.weight(), d);
          REQUIRE(lp.feasible);
          CHECK(h_hull == Approx(lp.value).epsilon(1e-9).margin(1e-12));
          // The LP optimum respects its constraints.
          CHECK(s.a.dot(lp.u) == Approx(af.weight()).epsilon(1e-9));
          CHECK((lp.u - s.lo).minCoeff() >= -1e-9);
          CHECK((s.hi - lp.u).minCoeff() >= -1e-9);
        }
      }
    }
  }
}

TEST_CASE("attainable set: standard hexagon after a failure has no torque margin at hover",
          "[analysis][attainable]") {
  // Giribet et al. Sec. III-A: for theta = 90 deg, N(A~_j) forces the rotor opposite the failed
  // one to 0 at zero torque. Derivation with the box: at q = 0, v = m g, the 4 x 5 map
  // B~ = [A~_j; k_f 1^T] has a 1-D kernel (w1 - w2 of the paper), whose opposite-rotor entry is 0,
  // so u_opp = g.tau is fixed by the torque alone, g^T = opposite-rotor row of B~^+ (torque part):
  // u_opp >= 0 is a facet of T through tau = 0 with outward normal -g/|g|. The upper bound does not
  // bind: the remaining four rotors carry m g / (2 k_f) = 102.9 % in two opposite pairs
  // (each pair sums to 102.9 %, e.g. 51.4 % each < 100 %), so tau = 0 is attainable: boundary.
  const Airframe hex = hexacopter();
  for (int j = 0; j < 6; ++j) {
    const RotorMask failed = rotor_bit(j);
    const AttainableSetReport r = attainable_torque_set(hex, failed);
    INFO("failed rotor " << j + 1 << ": " << r.message);
    CHECK(r.status == AttainableStatus::kHoverOnBoundary);
    CHECK(r.radius == 0.0);

    const WrenchMap W = effectiveness(hex, failed, FailedColumns::kRemoved);
    Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, kMaxRotors> B(4, W.cols());
    B.topRows<3>() = W.topRows<3>();
    B.row(3) = W.row(5);
    const Eigen::MatrixXd Bp = Eigen::MatrixXd(B).completeOrthogonalDecomposition().pseudoInverse();
    const int opp = (j + 3) % 6;              // rotor index
    const int col = opp > j ? opp - 1 : opp;  // column after removing j
    const Vec3 g = Bp.row(col).head<3>().transpose();
    CHECK(r.closest_facet_normal.dot(-g.normalized()) == Approx(1.0).epsilon(1e-9));
    // The paper's claim, re-checked by the exact LP: no torque along that normal is reachable at
    // m g (reach 0), while the opposite direction is (reach > 0).
    const Slice s = slice_of(hex, failed);
    const TorqueLpResult out = reach_lp(s.A, s.a, s.lo, s.hi, hex.weight(), r.closest_facet_normal);
    REQUIRE(out.feasible);
    CHECK(out.value == Approx(0.0).margin(1e-12));
    const TorqueLpResult in = reach_lp(s.A, s.a, s.lo, s.hi, hex.weight(), -r.closest_facet_normal);
    CHECK(in.value > 1e-3);  // N m, strictly inside; the reach from the hull agrees
    CHECK(reach(r, -r.closest_facet_normal) == Approx(in.value).epsilon(1e-9));
  }
  // Nominal standard hexagon: hover u = m g / (6 k_f) = 34.3 % is interior (1 in N(A), Theorem 1).
  const AttainableSetReport nom = attainable_torque_set_nominal(hex);
  CHECK(nom.status == AttainableStatus::kOk);
  CHECK(nom.radius > 0.0);
}

TEST_CASE("attainable set: tilted hexagon at 73 deg keeps a torque ball after any failure",
          "[analysis][attainable]") {
  // Lemma 2 (theta != 90 deg, away from the singular angle): every torque direction is reachable
  // with u >= 0; with the hover point interior to the box the set contains a ball around 0.
  // The radius is checked against the exact LP: the reach along the closest facet normal equals
  // the ball radius (r(n*) = min_F b_F / (n_F.n*) is <= b* = radius and >= radius because the
  // ball is inside), and the reach along any direction is >= the radius.
  const Airframe af = with_uniform_tilt(hexacopter(), 73.0 * kPi / 180.0);
  std::mt19937 rng(7);
  double r0 = -1.0;
  for (int j = 0; j < 6; ++j) {
    const auto t0 = std::chrono::steady_clock::now();
    const AttainableSetReport r = attainable_torque_set(af, rotor_bit(j));
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    INFO("failed rotor " << j + 1 << ": " << r.message << " (" << us << " us)");
    CHECK(r.status == AttainableStatus::kOk);
    CHECK(r.radius > 0.0);
    const Slice s = slice_of(af, rotor_bit(j));
    const TorqueLpResult lp = reach_lp(s.A, s.a, s.lo, s.hi, af.weight(), r.closest_facet_normal);
    REQUIRE(lp.feasible);
    CHECK(r.radius == Approx(lp.value).epsilon(1e-9));
    for (int k = 0; k < 4; ++k) {
      const Vec3 d = random_unit(rng);
      const TorqueLpResult lpd = reach_lp(s.A, s.a, s.lo, s.hi, af.weight(), d);
      CHECK(lpd.value >= r.radius * (1.0 - 1e-9));
      CHECK(reach(r, d) == Approx(lpd.value).epsilon(1e-9));
    }
    // Six-fold symmetry of the hexagon: the same radius for every failed rotor.
    if (r0 < 0.0) r0 = r.radius;
    CHECK(r.radius == Approx(r0).epsilon(1e-9));
  }
  // Losing a rotor can only shrink the set: nominal radius >= failure radius.
  const AttainableSetReport nom = attainable_torque_set_nominal(af);
  CHECK(nom.status == AttainableStatus::kOk);
  CHECK(nom.radius >= r0);
}

TEST_CASE("attainable set: tilt sweep agrees with direct calls", "[analysis][attainable]") {
  // The sweep is a loop over with_uniform_tilt + attainable_torque_set: its min over failures
  // must equal the direct per-rotor computation; at 90 deg the standard hexagon case above
  // (boundary, radius 0) must reappear; a single analysed rotor gives that rotor's radius.
  const Airframe hex = hexacopter();
  const std::vector<double> thetas{kPi / 2, 73.0 * kPi / 180.0, 100.0 * kPi / 180.0};
  const std::vector<AttainableTiltSample> s = attainable_tilt_sweep(hex, thetas, std::nullopt);
  REQUIRE(s.size() == 3);
  CHECK(s[0].status == AttainableStatus::kHoverOnBoundary);
  REQUIRE(s[0].radius);
  CHECK(*s[0].radius == 0.0);
  CHECK(s[0].nominal_status == AttainableStatus::kOk);
  for (size_t k = 1; k < 3; ++k) {
    const Airframe af = with_uniform_tilt(hex, thetas[k]);
    double rmin = INFINITY;
    for (int j = 0; j < 6; ++j) rmin = std::min(rmin, attainable_torque_set(af, rotor_bit(j)).radius);
    REQUIRE(s[k].radius);
    CHECK(*s[k].radius == Approx(rmin).epsilon(1e-12));
    CHECK(s[k].status == AttainableStatus::kOk);
    REQUIRE(s[k].nominal_radius);
    CHECK(*s[k].nominal_radius == Approx(attainable_torque_set_nominal(af).radius).epsilon(1e-12));
  }
  const auto one = attainable_tilt_sweep(hex, {thetas[1]}, 2);
  CHECK(one[0].worst_rotor == 2);
  CHECK(*one[0].radius == Approx(attainable_torque_set(with_uniform_tilt(hex, thetas[1]), rotor_bit(2)).radius)
                              .epsilon(1e-12));
  CHECK_THROWS_WITH(attainable_tilt_sweep(hex, thetas, 6), Catch::Contains("failed_rotor"));
  CHECK_THROWS_WITH(attainable_tilt_sweep(hex, {0.0}, std::nullopt), Catch::Contains("thetas"));
}
