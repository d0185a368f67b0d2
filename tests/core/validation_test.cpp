// The one throwing form of the option-validation convention (include/ftmr/core/validation.hpp):
// ValidateOrThrow(object, what) -> std::invalid_argument("<what>.<why>"), nothing when valid.
#include <catch2/catch.hpp>
#include <stdexcept>
#include <string>

#include "ftmr/core/airframe_io.hpp"
#include "ftmr/core/report.hpp"
#include "ftmr/core/validation.hpp"

using namespace ftmr;

namespace {

/// A member IsValid that also prefixes a nested member, as the library's options do.
struct Inner {
  double x = 1.0;
  bool IsValid(std::string* why) const {
    return x > 0 || InvalidBecause(why, "x: expected > 0, got " + std::to_string(x));
  }
};
struct Outer {
  Inner inner;
  bool IsValid(std::string* why) const { return IsMemberValid(inner, "inner", why); }
};

}  // namespace

TEST_CASE("ValidateOrThrow: no throw when valid, '<what>.<why>' when not", "[core][validation]") {
  CHECK_NOTHROW(ValidateOrThrow(ReportOptions{}, "ReportOptions"));
  ReportOptions bad;
  bad.tolerance = -1;
  // Message of ReportOptions::IsValid (src/core/report.cpp) behind the struct name.
  CHECK_THROWS_AS(ValidateOrThrow(bad, "ReportOptions"), std::invalid_argument);
  CHECK_THROWS_WITH(ValidateOrThrow(bad, "ReportOptions"),
                    Catch::StartsWith("ReportOptions.tolerance: expected a finite value > 0, got -1"));
  std::string why = "untouched";
  CHECK_FALSE(bad.IsValid(&why));
  CHECK(why.rfind("tolerance: ", 0) == 0);  // relative to the struct: no struct name
  CHECK_FALSE(bad.IsValid(nullptr));        // a null why is allowed
}

TEST_CASE("ValidateOrThrow: nested members name their path", "[core][validation]") {
  Outer o;
  CHECK_NOTHROW(ValidateOrThrow(o, "Outer"));
  o.inner.x = -2;
  CHECK_THROWS_WITH(ValidateOrThrow(o, "Outer"), Catch::Equals("Outer.inner.x: expected > 0, got -2.000000"));
  CHECK_THROWS_WITH(ValidateOrThrow(o, "Spec.outer"), Catch::StartsWith("Spec.outer.inner.x: "));
}

TEST_CASE("ValidateOrThrow: the free IsValid of the airframe is found", "[core][validation]") {
  Airframe a = load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/quadrotor_paper.toml");
  CHECK_NOTHROW(ValidateOrThrow(a, "airframe"));
  a.body.mass = 0;
  // core/airframe.cpp: "body.mass: must be finite and > 0, got 0".
  CHECK_THROWS_WITH(ValidateOrThrow(a, "airframe"), Catch::StartsWith("airframe.body.mass: must be finite and > 0"));
}
