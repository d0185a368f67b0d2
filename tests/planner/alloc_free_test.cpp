// Planner::step / Planner::replan are real-time calls (brief: noexcept, no heap allocation, no
// virtual dispatch): checked at compile time (noexcept, not polymorphic) and at run time by
// counting every malloc / operator new of the test executable while a planner flies a simulated
// ASMP -> PE hold -> PSMP sequence (linked with -Wl,--wrap=malloc, tests/support/alloc_counter.hpp).
#include <catch2/catch.hpp>

#include "alloc_counter.hpp"

#include <cstdlib>
#include <new>
#include <optional>
#include <string>
#include <type_traits>

#include "ftmr/control/ndi_ftc.hpp"
#include "ftmr/planner/inverse_dynamics.hpp"
#include "ftmr/planner/planner.hpp"
#include "ftmr/sim/dynamics.hpp"
#include "test_fixtures.hpp"


using namespace ftmr;

static_assert(noexcept(std::declval<Planner&>().step(0.0, std::declval<const State&>())),
              "Planner::step must be noexcept");
static_assert(noexcept(std::declval<Planner&>().replan(0.0, std::declval<const State&>(), 0.0)),
              "Planner::replan must be noexcept");
static_assert(!std::is_polymorphic<Planner>::value, "Planner must not use virtual dispatch");
static_assert(noexcept(reference_inverse_dynamics(std::declval<const QuadFaultModel&>(),
                                                  std::declval<const AttitudeReference&>(), 0.0)),
              "reference_inverse_dynamics must be noexcept");

TEST_CASE("Planner step and re-plans allocate nothing", "[planner][realtime]") {
  {  // the counter sees heap allocations (so the check below can fail)
    const long c0 = ftmr::test::allocation_count();
    int* volatile i = new int(3);  // volatile: the new/delete pair cannot be elided
    delete i;
    REQUIRE(ftmr::test::allocation_count() - c0 >= 1);
  }
  const QuadFaultModel q = test::table1_model();
  for (std::optional<double> horizon : {std::optional<double>(1.0), std::optional<double>()}) {
    // fixed, and minimal certified (search at every re-plan)
    PlannerOptions o;
    o.asmp_horizon = horizon;
    o.waypoints[0] = {25, -10};
    o.num_waypoints = 1;
    Planner planner(q, o);
    NdiFtc ftc(q);
    const PlantParams pl(test::paper_quadrotor().body);
    State x = State::Zero();
    x(kZ) = 10;
    x(kPhi) = 0.2;
    const double dt = 2e-3;
    int replans = 0, psmp_steps = 0;
    const long before = ftmr::test::allocation_count();
    for (int k = 0; k < 4000; ++k) {  // 8 s: ASMP, hold, PSMP legs with re-plans
      const PlannerOutput out = planner.step(k * dt, x);
      replans += out.replanned ? 1 : 0;
      psmp_steps += out.phase == PlannerPhase::kPsmp ? 1 : 0;
      const NdiOutput u = ftc.compute(x, out.ref, dt);
      const Vec3 F = u.thrust_paper.head<3>();
      Vec6 w;
      w << q.l * F(1), q.l * (F(2) - F(0)), q.b * (F(0) - F(1) + F(2)), 0, 0, F.sum();
      x = rk4_step(pl, x, w, dt);
    }
    const long allocations = ftmr::test::allocation_count() - before;
    INFO("horizon " << (horizon ? std::to_string(*horizon) + " s" : std::string("minimal certified")) << ": re-plans " << replans << ", PSMP steps " << psmp_steps);
    CHECK(allocations == 0);
    CHECK(replans >= 2);      // the loop did exercise re-planning ...
    CHECK(psmp_steps > 100);  // ... and the PSMP phase
  }
}
