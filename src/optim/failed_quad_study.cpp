#include "ftmr/optim/failed_quad_study.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "ftmr/core/constants.hpp"
#include "ftmr/core/validation.hpp"

namespace ftmr {

const char* to_string(FailedQuadStudyStatus s) {
  switch (s) {
    case FailedQuadStudyStatus::kOk: return "ok";
    case FailedQuadStudyStatus::kNoFaultModel: return "no_fault_model";
    case FailedQuadStudyStatus::kCannotHover: return "cannot_hover";
    case FailedQuadStudyStatus::kPhiPeOutsideRange: return "phi_pe_outside_range";
  }
  return "unknown";
}

namespace {
const char* describe(QuadFaultModelStatus s) {
  switch (s) {
    case QuadFaultModelStatus::kOk: return "ok";
    case QuadFaultModelStatus::kNotSymmetricQuadrotor: return "not a symmetric quadrotor";
    case QuadFaultModelStatus::kNoSuchRotor: return "no such rotor";
    case QuadFaultModelStatus::kCannotHover: return "cannot hover on three rotors";
  }
  return "unknown";
}
}  // namespace

bool FailedQuadStudyOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (failed_rotor < 0) return fail("failed_rotor: expected a 0-based index >= 0, got " + std::to_string(failed_rotor));
  if (!(std::abs(phi0) < kHalfPi)) return fail("phi0: expected |phi0| < pi/2 rad, got " + std::to_string(phi0));
  if (!(std::abs(phi_pe_user) < kHalfPi))
    return fail("phi_pe_user: expected |phi_pe_user| < pi/2 rad, got " + std::to_string(phi_pe_user));
  std::string w;
  if (margin && !margin->IsValid(&w)) return fail("margin." + w);
  if (!optimiser.IsValid(&w)) return fail("optimiser." + w);
  if (!psmp.IsValid(&w)) return fail("psmp." + w);
  return true;
}

FailedQuadStudyReport study_failed_quadrotor(const Airframe& airframe, const FailedQuadStudyOptions& options,
                                             void (*progress)(const char*)) {
  ValidateOrThrow(options, "FailedQuadStudyOptions");
  auto say = [&](const char* line) {
    if (progress) progress(line);
  };
  FailedQuadStudyReport r;
  r.agreement_tolerance = options.optimiser.agreement_tolerance;
  const QuadFaultModelResult model = quad_fault_model(airframe, options.failed_rotor);
  r.model_status = model.status;
  if (!model) {
    r.status = FailedQuadStudyStatus::kNoFaultModel;
    r.message = std::string(describe(model.status)) + ": " + model.message;
    return r;
  }
  r.model = model.model;
  const QuadFaultModel& q = r.model;

  say("optimising phi_PE...");
  r.optimum = optimise_phi_pe(q, options.optimiser);
  if (r.optimum.status == PhiPeStatus::kInfeasible) {
    r.status = FailedQuadStudyStatus::kCannotHover;
    r.message = "vehicle cannot hover on three rotors: " + r.optimum.message;
    return r;
  }
  const double phi_user = options.phi_pe_user_optimal ? r.optimum.phi_opt : options.phi_pe_user;
  r.phi_pe_user = phi_user;
  if (!(phi_user >= r.optimum.range.phi_min && phi_user <= r.optimum.range.phi_max)) {
    std::ostringstream m;
    m << "phi_pe_user outside the allowable range [" << rad_to_deg(r.optimum.range.phi_min) << ", "
      << rad_to_deg(r.optimum.range.phi_max) << "] deg";
    r.status = FailedQuadStudyStatus::kPhiPeOutsideRange;
    r.message = m.str();
    return r;
  }
  r.pe_user = periodic_equilibrium(q, phi_user);

  say("ASMP horizons...");
  const RollInitial init{options.phi0, 0.0, 0.0};
  r.horizon_certified_opt = minimal_certified_horizon(q, 0.0, init, r.optimum.phi_opt, 0.0);
  r.horizon_certified_user = minimal_certified_horizon(q, 0.0, init, phi_user, 0.0);
  r.horizon_inverse_dynamics_opt = minimal_inverse_dynamics_horizon(q, 0.0, init, r.optimum.phi_opt, 0.0);
  r.horizon_inverse_dynamics_user = minimal_inverse_dynamics_horizon(q, 0.0, init, phi_user, 0.0);

  say("PSMP amplitude...");
  PsmpAmplitudeOptions po = options.psmp;
  if (options.margin) po.margin = options.margin->newtons(q.Fmax);
  r.margin_N = po.margin;
  r.psmp_opt = psmp_amplitude(q, r.optimum.phi_opt, po);
  r.psmp_user = psmp_amplitude(q, phi_user, po);
  r.status = FailedQuadStudyStatus::kOk;
  return r;
}

}  // namespace ftmr
