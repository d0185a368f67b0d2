#include "ftmr/analysis/tilt_design.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "ftmr/core/constants.hpp"
#include "ftmr/core/effectiveness.hpp"
#include "ftmr/core/validation.hpp"

namespace ftmr::analysis {

namespace {
std::string seconds_since(std::chrono::steady_clock::time_point t0) {
  std::ostringstream s;
  s.precision(3);
  s << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s";
  return s.str();
}
}  // namespace

TiltDesignReport design_tilt(const Airframe& airframe, const TiltDesignOptions& options, const ProgressFn& progress) {
  auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };
  TiltDesignReport d;
  TiltSweepOptions o = options.sweep;
  if (options.torque_plus_thrust) {
    o.worst_case.variant = WorstCaseVariant::kTorqueAndThrust;
    o.worst_case.thrust = airframe.weight();
  }
  ValidateOrThrow(o, "TiltSweepOptions");
  d.sweep_options = o;
  for (int j = 0; j < airframe.num_rotors(); ++j)
    if (!o.failed_rotor || *o.failed_rotor == j) d.analysed_rotors.push_back(j);

  const auto t0 = std::chrono::steady_clock::now();
  const int n_angles = static_cast<int>(std::floor((o.theta_max - o.theta_min) / o.theta_step + 1e-9)) + 1;
  say("sweeping " + std::to_string(n_angles) + " angles x " + std::to_string(o.failed_rotor ? 1 : airframe.num_rotors()) +
      " failure case(s) (min thrust, f, kernel LP)...");
  // A line every ~2 s of a long sweep (tens of thousands of angles take minutes).
  auto last = t0;
  d.sweep = tilt_sweep(airframe, o, [&](long done, long total) {
    const auto now = std::chrono::steady_clock::now();
    if (done == total || now - last < std::chrono::seconds(2)) return;
    last = now;
    say("swept " + std::to_string(done) + "/" + std::to_string(total) + " angles (" +
        std::to_string(done * 100 / total) + " %), " + seconds_since(t0));
  });
  const auto t1 = std::chrono::steady_clock::now();
  say("sweep done in " + seconds_since(t0) + "; attainable torque sets...");
  std::vector<double> thetas;
  for (const TiltSample& s : d.sweep.samples) thetas.push_back(s.theta);
  d.attainable = attainable_tilt_sweep(airframe, thetas, o.failed_rotor);
  say("attainable sets done in " + seconds_since(t1));

  // Vertical rotors (theta = pi/2): the standard configuration (Sec. III-A).
  const Airframe vertical = with_uniform_tilt(airframe, kPi / 2);
  d.fault_tolerant_vertical = true;
  for (int j : d.analysed_rotors) {
    d.vertical_kernel.push_back(positive_kernel_test(vertical, j, o.kernel));
    d.fault_tolerant_vertical = d.fault_tolerant_vertical && d.vertical_kernel.back().fault_tolerant();
  }

  // Per-rotor figures at the design angle, else the min-thrust angle, else vertical.
  if (d.sweep.design.found) {
    d.eval_theta = d.sweep.design.theta;
    d.eval_theta_label = "design";
  } else if (d.sweep.min_failure_thrust.found) {
    d.eval_theta = d.sweep.min_failure_thrust.theta;
    d.eval_theta_label = "min_failure_thrust";
  } else {
    d.eval_theta = kPi / 2;
    d.eval_theta_label = "vertical";
  }
  const Airframe at = with_uniform_tilt(airframe, d.eval_theta);
  MinThrustOptions mt = o.min_thrust;
  mt.q_max = o.q_max;
  for (int j : d.analysed_rotors) {
    d.eval_kernel.push_back(positive_kernel_test(at, j, o.kernel));
    d.eval_min_thrust.push_back(min_vertical_thrust(at, j, mt));
    d.eval_attainable.push_back(attainable_torque_set(at, rotor_bit(j)));
  }

  for (size_t k = 0; k < d.attainable.size(); ++k)
    if (d.attainable[k].radius && (!d.best_attainable || *d.attainable[k].radius > *d.attainable[*d.best_attainable].radius))
      d.best_attainable = k;

  const bool tolerant_somewhere = std::any_of(d.sweep.samples.begin(), d.sweep.samples.end(),
                                              [](const TiltSample& s) { return s.all_fault_tolerant; });
  if (d.sweep.closed_form_singular_angle) {
    d.theta_singular = d.sweep.closed_form_singular_angle;
    d.theta_singular_source = "closed form tan(theta_s) = k_t / (sqrt(3) l k_f) (symmetric hexagon, Lemma 1)";
  } else {
    for (double t : d.sweep.singular_angles)
      if (std::abs(t - kPi / 2) > 1e-6) {
        d.theta_singular = t;
        d.theta_singular_source = "numerical: positive kernel lost (sweep refinement)";
        break;
      }
    if (!d.theta_singular && !tolerant_somewhere)
      d.theta_singular_source = "not fault tolerant to a single failure at any swept angle (positive-kernel test)";
    else if (!d.theta_singular)
      d.theta_singular_source = "no singular angle other than 90 deg found in the swept range and no closed form "
                                "for this airframe";
  }
  return d;
}

}  // namespace ftmr::analysis
