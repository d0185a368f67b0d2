// core/numerics.hpp: bisection, scan-then-bisect and golden-section search against closed forms.
#include <catch2/catch.hpp>

#include <cmath>

#include "ftmr/core/constants.hpp"
#include "ftmr/core/numerics.hpp"

using namespace ftmr::numerics;

TEST_CASE("bisect brackets the change of a predicate to the tolerance", "[core][numerics]") {
  // x^2 >= 2 changes at sqrt(2) (closed form); bracket from both sides.
  int calls = 0;
  auto above = [&](double x) { ++calls; return x * x >= 2; };
  const Bracket b = bisect(above, 1.0, 2.0, false, 1e-12);
  CHECK(b.keep < std::sqrt(2.0));
  CHECK(b.flip >= std::sqrt(2.0));
  CHECK(b.flip - b.keep <= 1e-12);
  CHECK(calls == 40);  // ceil(log2(1 / 1e-12)) = 40 halvings of a unit bracket
  const Bracket r = bisect(above, 2.0, 1.0, true, 1e-12);  // keep above, flip below
  CHECK(r.keep >= std::sqrt(2.0));
  CHECK(r.flip < std::sqrt(2.0));
  CHECK(r.keep - r.flip <= 1e-12);
  // The iteration cap bounds the work when the tolerance is below the spacing of doubles.
  calls = 0;
  const Bracket c = bisect(above, 1.0, 2.0, false, 0.0, 60);
  CHECK(calls == 60);
  CHECK(c.flip - c.keep <= 4.5e-16);
}

TEST_CASE("scan_then_bisect finds the first change on a grid, then refines it", "[core][numerics]") {
  // sin(x) >= 0 on [0, 10]: first change at pi (closed form), the second at 2 pi is not reported.
  auto grid = [](int k) { return 10.0 * k / 100; };
  auto nonneg = [](double x) { return std::sin(x) >= 0; };
  const FirstChange f = scan_then_bisect(grid, 101, nonneg, true, 1e-13);
  REQUIRE(f.found);
  CHECK(f.index == 32);  // grid(31) = 3.1 < pi < grid(32) = 3.2
  CHECK(f.bracket.keep == Approx(ftmr::kPi).margin(1e-12));
  CHECK(f.bracket.flip - f.bracket.keep <= 1e-13);
  // No change: the last grid point is returned, found = false.
  const FirstChange g = scan_then_bisect(grid, 31, nonneg, true, 1e-13);
  CHECK_FALSE(g.found);
  CHECK(g.bracket.keep == Approx(3.0));
  CHECK(g.bracket.flip == g.bracket.keep);
}

TEST_CASE("golden_section_max converges on a unimodal function", "[core][numerics]") {
  // -(x - 0.7)^2 + 3 has its maximum 3 at 0.7 (closed form).
  int calls = 0;
  auto f = [&](double x) { ++calls; return -(x - 0.7) * (x - 0.7) + 3; };
  const GoldenResult r = golden_section_max(f, 0.0, 2.0, 1e-10);
  CHECK(r.x == Approx(0.7).margin(1e-9));
  CHECK(r.value == Approx(3.0).margin(1e-15));
  // One evaluation per step after the first two: (2 / 1e-10) shrinks by 0.618 per step, so
  // ceil(log(2e10) / log(1 / 0.618)) = 50 steps.
  CHECK(calls == 2 + 50);
}
