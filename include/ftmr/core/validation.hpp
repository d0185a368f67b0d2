#pragma once
// The one option-validation convention of ftmr (stated here, used by every module).
//
// Every options / parameter struct has
//   bool IsValid(std::string* why) const;
// It returns true when every field is usable. Otherwise it returns false and, when why != nullptr,
// sets *why to "<field>: expected <condition>, got <value>", the field path relative to the
// struct (a nested struct's message is prefixed with its member name: "solver.tolerance: ...").
// IsValid never throws for an invalid value (only std::bad_alloc while writing *why).
//
// Things that are not options but are checked the same way (the airframe, the quadrotor fault
// model) have a free function in their own namespace, found by argument-dependent lookup:
//   bool IsValid(const Airframe& airframe, std::string* why);          // core/airframe.hpp
//   bool IsValid(const QuadFaultModel& model, std::string* why);       // control/ndi_ftc.hpp
//
// The one throwing form is ValidateOrThrow(object, what): std::invalid_argument with the message
// "<what>.<why>", e.g. "PlannerOptions.safe_zone_radius: expected > 0, got -1". `what` is the
// name of the validated object as the first element of the field path (its type name, or a path
// such as "ScenarioSpec.planner"). The CLIs map std::invalid_argument to exit 2 (io/cli.hpp).
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace ftmr {
namespace validation_detail {

template <class T>
auto dispatch(const T& object, std::string* why, int) -> decltype(object.IsValid(why)) {
  return object.IsValid(why);
}
template <class T>
auto dispatch(const T& object, std::string* why, long) -> decltype(IsValid(object, why)) {
  return IsValid(object, why);  // a free IsValid found by argument-dependent lookup
}

}  // namespace validation_detail

/// true when `object` is valid: its member IsValid(why) or else a free IsValid(object, why).
template <class T>
bool IsObjectValid(const T& object, std::string* why) {
  return validation_detail::dispatch(object, why, 0);
}

/// Throws std::invalid_argument("<what>.<why>") when `object` is not valid; see the top of this file.
template <class T>
void ValidateOrThrow(const T& object, std::string_view what) {
  std::string why;
  if (!IsObjectValid(object, &why)) throw std::invalid_argument(std::string(what) + "." + why);
}

/// For an IsValid that checks a member struct: `member`'s IsValid, its message prefixed with the
/// member path `name` ("loop" + "dt: ..." -> "loop.dt: ..."), written to *why when not valid.
template <class T>
bool IsMemberValid(const T& member, std::string_view name, std::string* why) {
  std::string w;
  if (IsObjectValid(member, &w)) return true;
  if (why) *why = std::string(name) + "." + w;
  return false;
}

/// The usual IsValid helper: sets *why (when non-null) to `message` and returns false.
inline bool InvalidBecause(std::string* why, std::string message) {
  if (why) *why = std::move(message);
  return false;
}

}  // namespace ftmr
