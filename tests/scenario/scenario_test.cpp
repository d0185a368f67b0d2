#include <catch2/catch.hpp>

#include "ftmr/core/airframe_io.hpp"
#include "ftmr/scenario/scenarios.hpp"

using namespace ftmr;

TEST_CASE("placeholder", "[scenario]") { CHECK(true); }
