// ftmr._ftmr: the pybind11 extension under the Python package ftmr (python/ftmr/__init__.py holds
// the documented Python API; docs/python.md). Each study calls the library entry point and returns
// the JSON text of the same io formatter the CLI's --json prints, so a Python result and the CLI's
// output are the same numbers (the package parses that text into result objects with numpy arrays).
//
// Conventions at this edge (as at the CLI, docs/cli.md): rotors are 1-based; angles in degrees
// where the argument name ends in _deg, else radians; SI units otherwise. Errors: any
// std::invalid_argument (bad input: AirframeError, ImportError, io::BadInput, ValidateOrThrow) is
// a Python ValueError with the library's message; any other std::exception a RuntimeError
// (pybind11's standard translation). Long studies run with the GIL released; their progress hook
// re-takes it, runs PyErr_CheckSignals() (so Ctrl-C raises KeyboardInterrupt out of the study) and
// the user's progress callback.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ftmr/analysis/tilt_design.hpp"
#include "ftmr/core/airframe_io.hpp"
#include "ftmr/core/constants.hpp"
#include "ftmr/core/effectiveness.hpp"
#include "ftmr/core/format.hpp"
#include "ftmr/core/validation.hpp"
#include "ftmr/equilibrium/hover_after_failure.hpp"
#include "ftmr/import/convert.hpp"
#include "ftmr/import/overlay.hpp"
#include "ftmr/import/px4_params.hpp"
#include "ftmr/import/sdf_model.hpp"
#include "ftmr/io/cli.hpp"
#include "ftmr/io/envelope_cli.hpp"
#include "ftmr/io/envelope_io.hpp"
#include "ftmr/io/errors.hpp"
#include "ftmr/io/failed_quad_study_io.hpp"
#include "ftmr/io/hover_after_failure_io.hpp"
#include "ftmr/io/output.hpp"
#include "ftmr/io/scenario_cli.hpp"
#include "ftmr/io/scenario_io.hpp"
#include "ftmr/io/scenario_shard_io.hpp"
#include "ftmr/io/tilt_design_io.hpp"
#include "ftmr/optim/failed_quad_study.hpp"
#include "ftmr/optim/vehicle_defaults.hpp"
#include "ftmr/scenario/envelope.hpp"
#include "ftmr/scenario/scenario.hpp"

namespace py = pybind11;

namespace {

using ftmr::io::BadInput;

/// An airframe and the file it was read from ("" when built from text or a dict): the studies'
/// JSON echoes the file as the CLI does.
struct PyAirframe {
  ftmr::Airframe airframe;
  std::string file;
};

/// The progress hook of a study running without the GIL: takes the GIL, raises a pending signal
/// (KeyboardInterrupt after Ctrl-C) as a C++ exception that unwinds the study, then calls the
/// user's callback (None: none). Runs on the thread that called the study (the library calls its
/// progress hooks there).
class Poll {
 public:
  explicit Poll(py::object callback) : callback_(std::move(callback)) {}
  template <class... Args>
  void operator()(Args&&... args) const {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (!callback_.is_none()) callback_(std::forward<Args>(args)...);
  }

 private:
  py::object callback_;
};

/// The hook of study_failed_quadrotor is a plain function pointer: the Poll of the running call.
thread_local const Poll* tls_poll = nullptr;
void poll_line(const char* line) {
  if (tls_poll) (*tls_poll)(std::string(line));
}

/// 0-based indices of 1-based rotor numbers, through the CLI's own check (range, duplicates):
/// BadInput "<what>: ..." otherwise.
std::vector<int> rotors_from_python(const std::vector<long long>& one_based, int num_rotors, const char* what) {
  std::string list;
  for (long long k : one_based) list += (list.empty() ? "" : ",") + std::to_string(k);
  if (list.empty()) throw BadInput(std::string(what) + ": expected at least one 1-based rotor number, got none");
  return ftmr::io::rotors_from_cli(list, num_rotors, what);
}

/// argv of a CLI11 parse: the program name, then the flags.
void parse_flags(CLI::App& app, const std::vector<std::string>& flags, const char* prog) {
  std::vector<std::string> args(flags.rbegin(), flags.rend());  // CLI11 takes them reversed
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    throw BadInput(std::string(prog) + ": " + e.what());
  }
}

std::string hover_after_failure(const PyAirframe& a, std::optional<std::vector<long long>> failed, int max_failures,
                                double max_rate, double max_orbit_radius, double position_error_mm,
                                double axis_error_deg, int yaw_damping_points, double yaw_damping_range,
                                py::object progress) {
  // The checks and conversions of apps/hover-after-failure.cpp, naming the keyword arguments.
  if (!(std::isfinite(max_rate) && max_rate > 0))
    throw BadInput("max_rate: expected a finite number > 0 rad/s, got " + ftmr::format_shortest(max_rate));
  if (!(std::isfinite(max_orbit_radius) && max_orbit_radius > 0))
    throw BadInput("max_orbit_radius: expected a finite number > 0 m, got " + ftmr::format_shortest(max_orbit_radius));
  if (!(std::isfinite(position_error_mm) && position_error_mm >= 0 && position_error_mm <= 100))
    throw BadInput("position_error_mm: expected a number in [0, 100] mm, got " + ftmr::format_shortest(position_error_mm));
  if (!(std::isfinite(axis_error_deg) && axis_error_deg >= 0 && axis_error_deg <= 10))
    throw BadInput("axis_error_deg: expected a number in [0, 10] deg, got " + ftmr::format_shortest(axis_error_deg));
  if (yaw_damping_points != 0 && (yaw_damping_points < 3 || yaw_damping_points > 50))
    throw BadInput("yaw_damping_points: expected 0 (off) or 3..50, got " + std::to_string(yaw_damping_points));
  if (!(std::isfinite(yaw_damping_range) && yaw_damping_range > 0 && yaw_damping_range <= 1000))
    throw BadInput("yaw_damping_range: expected a number in (0, 1000] (times k_ref), got " +
                   ftmr::format_shortest(yaw_damping_range));
  const int n = a.airframe.num_rotors();
  std::vector<std::vector<int>> sets;
  if (failed) {
    sets.push_back(rotors_from_python(*failed, n, "failed"));
    if (static_cast<int>(sets[0].size()) >= n) throw BadInput("failed: at least one rotor must stay healthy");
  } else {
    if (max_failures < 1 || max_failures >= n)
      throw BadInput("max_failures: expected 1.." + std::to_string(n - 1) + " for " + std::to_string(n) +
                     " rotors, got " + std::to_string(max_failures));
    sets = ftmr::equilibrium::failure_sets(n, max_failures);
  }
  ftmr::equilibrium::HoverAfterFailureOptions o;
  o.max_rate = max_rate;
  o.max_orbit_radius = max_orbit_radius;
  o.robustness.position_error = position_error_mm * 1e-3;
  o.robustness.axis_error = ftmr::deg_to_rad(axis_error_deg);
  o.yaw_damping_points = yaw_damping_points;
  o.yaw_damping_range = yaw_damping_range;
  ftmr::ValidateOrThrow(o, "HoverAfterFailureOptions");
  const Poll poll(std::move(progress));
  py::gil_scoped_release nogil;
  // hover_after_failure (equilibrium/hover_after_failure.cpp) is this loop; run here set by set
  // so that Ctrl-C and the progress callback act between failure sets.
  ftmr::equilibrium::HoverAfterFailureReport r;
  r.airframe = a.airframe.name;
  r.num_rotors = n;
  r.weight = a.airframe.weight();
  r.options = o;
  for (size_t i = 0; i < sets.size(); ++i) {
    poll(static_cast<long>(i), static_cast<long>(sets.size()));
    r.cases.push_back(ftmr::equilibrium::classify_failure(a.airframe, sets[i], o));
  }
  poll(static_cast<long>(sets.size()), static_cast<long>(sets.size()));
  return ftmr::io::hover_after_failure_json(r, a.file);
}

std::string design_tilt(const PyAirframe& a, double qmax, std::optional<long long> failed, double theta_min_deg,
                        double theta_max_deg, double step_deg, bool torque_plus_thrust, py::object progress) {
  ftmr::io::TiltDesignRequest req;
  req.airframe_file = a.file;
  req.theta_min_deg = theta_min_deg;
  req.theta_max_deg = theta_max_deg;
  req.step_deg = step_deg;
  // The degree checks of apps/design-tilt-angle.cpp (the library re-validates in radians).
  auto bad = [](const std::string& key, const std::string& cond, double got) {
    throw BadInput(key + ": expected " + cond + ", got " + ftmr::format_shortest(got));
  };
  if (!(qmax > 0) || !std::isfinite(qmax)) bad("qmax", "a finite torque bound > 0 N m", qmax);
  if (!(theta_min_deg > 0 && theta_min_deg < 180)) bad("theta_min_deg", "an angle in (0, 180) deg", theta_min_deg);
  if (!(theta_max_deg > 0 && theta_max_deg < 180)) bad("theta_max_deg", "an angle in (0, 180) deg", theta_max_deg);
  if (!(theta_min_deg < theta_max_deg)) bad("theta_min_deg", "a value < theta_max_deg", theta_min_deg);
  if (!(step_deg > 0) || !std::isfinite(step_deg)) bad("step_deg", "a step > 0 deg", step_deg);
  if (step_deg > theta_max_deg - theta_min_deg) bad("step_deg", "a step <= theta_max_deg - theta_min_deg", step_deg);
  if ((theta_max_deg - theta_min_deg) / step_deg > 1e5) bad("step_deg", "at most 1e5 grid points", step_deg);
  ftmr::analysis::TiltDesignOptions o;
  o.sweep.theta_min = ftmr::deg_to_rad(theta_min_deg);
  o.sweep.theta_max = ftmr::deg_to_rad(theta_max_deg);
  o.sweep.theta_step = ftmr::deg_to_rad(step_deg);
  o.sweep.q_max = qmax;
  if (failed) o.sweep.failed_rotor = ftmr::io::rotor_from_cli(*failed, a.airframe.num_rotors(), "failed");
  o.torque_plus_thrust = torque_plus_thrust;
  const Poll poll(std::move(progress));
  py::gil_scoped_release nogil;
  const auto report = ftmr::analysis::design_tilt(a.airframe, o, [&](std::string_view line) { poll(std::string(line)); });
  return ftmr::io::tilt_design_json(report, a.airframe, req);
}

std::string optimise_phi_pe(const PyAirframe& a, long long failed_rotor, double phi0_deg, const std::string& phi_pe,
                            const std::string& solver, const std::string& margin_text, double distance,
                            std::optional<double> travel_time, py::object progress) {
  // The request of apps/optimise-phiPE.cpp, keyword arguments for its flags.
  ftmr::io::FailedQuadStudyRequest r;
  r.airframe_file = a.file;
  r.failed_rotor = static_cast<int>(failed_rotor);
  r.phi0_deg = phi0_deg;
  r.solver = solver;
  r.distance = distance;
  r.travel_time = travel_time;
  std::optional<ftmr::ThrustMargin> margin;
  try {
    margin = ftmr::parse_thrust_margin(margin_text);
  } catch (const std::invalid_argument& e) {
    throw BadInput(std::string("margin: ") + e.what());
  }
  r.margin_text = margin_text;
  if (phi_pe == "optimal" || phi_pe == "paper") {
    r.phi_pe_source = phi_pe;
    r.phi_pe_deg = phi_pe == "paper" ? ftmr::rad_to_deg(ftmr::kPaperPhiPe) : 0.0;
  } else {
    const std::optional<double> v = ftmr::io::number_from_text(phi_pe);
    if (!v) throw BadInput("phi_pe: expected degrees, 'paper' (40 deg) or 'optimal', got '" + phi_pe + "'");
    r.phi_pe_deg = *v;
    r.phi_pe_source = "given";
  }
  auto need = [](bool ok, const std::string& key, const std::string& cond, double got) {
    if (!ok) throw BadInput(key + ": expected " + cond + ", got " + ftmr::format_shortest(got));
  };
  need(std::isfinite(r.phi0_deg) && std::abs(r.phi0_deg) < 90.0, "phi0_deg", "a finite |phi0| < 90 deg", r.phi0_deg);
  need(std::isfinite(r.phi_pe_deg) && std::abs(r.phi_pe_deg) < 90.0, "phi_pe", "a finite |phi_PE| < 90 deg", r.phi_pe_deg);
  need(std::isfinite(r.distance) && r.distance > 0, "distance", "a finite number > 0 m", r.distance);
  if (r.travel_time)
    need(std::isfinite(*r.travel_time) && *r.travel_time > 0, "travel_time", "a finite number > 0 s", *r.travel_time);
  ftmr::FailedQuadStudyOptions o;
  o.failed_rotor = ftmr::io::rotor_from_cli(failed_rotor, a.airframe.num_rotors(), "failed_rotor");
  o.phi0 = ftmr::deg_to_rad(r.phi0_deg);
  o.phi_pe_user = ftmr::deg_to_rad(r.phi_pe_deg);
  o.phi_pe_user_optimal = r.phi_pe_source == "optimal";
  o.margin = margin;
  try {
    o.optimiser.solvers = ftmr::parse_phi_pe_solvers(r.solver);
  } catch (const std::invalid_argument& e) {
    throw BadInput(e.what());
  }
  o.psmp.distance = r.distance;
  o.psmp.travel_time = r.travel_time;
  const Poll poll(std::move(progress));
  ftmr::FailedQuadStudyReport report;
  {
    py::gil_scoped_release nogil;
    tls_poll = &poll;
    try {
      report = ftmr::study_failed_quadrotor(a.airframe, o, poll_line);
    } catch (...) {
      tls_poll = nullptr;
      throw;
    }
    tls_poll = nullptr;
  }
  const std::string who = "airframe " + (a.file.empty() ? a.airframe.name : a.file) + " (failed_rotor " +
                          std::to_string(failed_rotor) + ")";
  switch (report.status) {
    case ftmr::FailedQuadStudyStatus::kOk: break;
    case ftmr::FailedQuadStudyStatus::kNoFaultModel:
    case ftmr::FailedQuadStudyStatus::kCannotHover: throw BadInput(who + ": " + report.message);
    case ftmr::FailedQuadStudyStatus::kPhiPeOutsideRange:
      throw BadInput("phi_pe: expected within the allowable range [" +
                     ftmr::format_shortest(ftmr::rad_to_deg(report.optimum.range.phi_min)) + ", " +
                     ftmr::format_shortest(ftmr::rad_to_deg(report.optimum.range.phi_max)) + "] deg for " + who +
                     ", got " + ftmr::format_shortest(r.phi_pe_deg));
  }
  r.phi_pe_deg = ftmr::rad_to_deg(report.phi_pe_user);
  r.margin = report.margin_N;
  return ftmr::io::failed_quad_study_json(report, r, std::nullopt);
}

/// run_scenario: the flags of simulate-scenario (io/scenario_cli.hpp) parsed from `flags`, the
/// scenario prepared by the io layer, then ftmr::run_scenario.
std::string run_scenario(const std::vector<std::string>& flags, int threads, py::object progress) {
  CLI::App app{"ftmr.run_scenario"};
  ftmr::io::ScenarioCli c;
  ftmr::io::add_scenario_flags(app, c, FTMR_DATA_DIR);
  parse_flags(app, flags, "run_scenario");
  if (threads < 1 || threads > ftmr::io::kMaxThreads)
    throw BadInput("threads: expected 1.." + std::to_string(ftmr::io::kMaxThreads) + ", got " + std::to_string(threads));
  const ftmr::io::PreparedScenario p = ftmr::io::prepare_scenario(c, FTMR_DATA_DIR);
  const Poll poll(std::move(progress));
  ftmr::ScenarioHooks hooks;
  hooks.threads = threads;
  hooks.progress = [&](const std::string& line) { poll(line); };
  std::optional<ftmr::ScenarioReport> report;
  {
    py::gil_scoped_release nogil;
    try {
      report.emplace(ftmr::run_scenario(p.spec, p.airframe, hooks));
    } catch (const std::invalid_argument& e) {
      throw ftmr::io::scenario_input_error(e, p.set);
    }
  }
  return ftmr::io::scenario_json(*report);
}

/// verify_envelope: the flags of verify-envelope (io/envelope_cli.hpp) parsed from `flags` (the
/// airframe itself is `a`), then ftmr::run_envelope.
std::string verify_envelope(const PyAirframe& a, const std::vector<std::string>& flags, int threads,
                            py::object progress) {
  CLI::App app{"ftmr.verify_envelope"};
  ftmr::io::EnvelopeCli c;
  ftmr::io::add_envelope_flags(app, c);
  std::vector<std::string> all{"--airframe", a.file.empty() ? a.airframe.name : a.file};
  all.insert(all.end(), flags.begin(), flags.end());
  parse_flags(app, all, "verify_envelope");
  if (threads < 1 || threads > ftmr::io::kMaxThreads)
    throw BadInput("threads: expected 1.." + std::to_string(ftmr::io::kMaxThreads) + ", got " + std::to_string(threads));
  const ftmr::EnvelopeOptions opt = ftmr::io::envelope_options_from_args(c.a, a.airframe);
  if (const std::string over = ftmr::envelope_work_violation(opt, {}, ftmr::io::envelope_key_names()); !over.empty())
    throw BadInput(over);
  const ftmr::io::EnvelopeSource src{c.a.airframe, a.airframe.name};
  const Poll poll(std::move(progress));
  ftmr::EnvelopeHooks hooks;
  hooks.threads = threads;
  hooks.progress = [&](long done, long total) { poll(done, total); };
  std::optional<ftmr::EnvelopeReport> report;
  {
    py::gil_scoped_release nogil;
    try {
      (void)ftmr::envelope_layout(a.airframe, opt);  // the vehicle and the candidates first, as the CLI
    } catch (const std::invalid_argument& e) {
      throw BadInput(std::string("airframe / failed_rotor / phi_pe: ") + e.what());
    }
    report.emplace(ftmr::run_envelope(a.airframe, opt, hooks));
  }
  return ftmr::io::envelope_json(*report, src);
}

PyAirframe import_px4(const std::string& path, const std::string& overlay_file, std::optional<double> mass,
                      std::optional<std::vector<double>> inertia, std::optional<double> max_thrust_per_rotor,
                      std::optional<double> gravity, std::optional<double> rotor_drag_coefficient,
                      std::optional<double> rolling_moment_coefficient, std::optional<double> motor_constant,
                      const std::string& name) {
  namespace im = ftmr::import;
  // The overlay of import-airframe --px4: the file, then the keyword arguments over it.
  im::VehicleOverlay file_overlay;
  if (!overlay_file.empty()) file_overlay = im::load_overlay(overlay_file);
  im::VehicleOverlay given;
  auto finite = [](std::optional<double> v, const char* key, bool positive, const char* unit) -> std::optional<double> {
    if (!v) return std::nullopt;
    if (!(std::isfinite(*v) && (positive ? *v > 0 : *v >= 0)))
      throw BadInput(std::string(key) + ": expected a finite number " + (positive ? "> 0 " : ">= 0 ") + unit + ", got " +
                     ftmr::format_shortest(*v));
    return v;
  };
  given.mass = mass;  // checked by airframe_from_px4 with the overlay key's name
  given.max_thrust_per_rotor = max_thrust_per_rotor;
  given.gravity = finite(gravity, "gravity", true, "m/s^2");
  if (inertia) given.inertia = im::inertia_from_values(*inertia, "inertia");
  given.rotor_default.drag_coefficient = finite(rotor_drag_coefficient, "rotor_drag_coefficient", false, "N s/m per rad/s");
  given.rotor_default.rolling_moment_coefficient =
      finite(rolling_moment_coefficient, "rolling_moment_coefficient", false, "N s per rad/s");
  given.rotor_default.motor_constant = finite(motor_constant, "motor_constant", true, "N s^2/rad^2");
  const im::VehicleOverlay overlay = im::merged(file_overlay, given);
  const im::Px4Geometry g = im::load_px4_params(path);
  im::AirframeLabel label;
  label.name = name.empty() ? std::filesystem::path(path).stem().string() : name;
  label.source = "PX4 control-allocation parameters " + path + ", imported by ftmr.import_px4" +
                 (overlay_file.empty() ? std::string() : "; overlay " + overlay_file);
  label.notes = "Imported from PX4 parameters (body FRD -> FLU, docs/importers.md) by the Python module ftmr." +
                (overlay.source.empty() ? std::string() : " Overlay: " + overlay.source + ".");
  PyAirframe out{im::airframe_from_px4(g, overlay, label), ""};
  (void)ftmr::parse_airframe(ftmr::format_airframe(out.airframe), label.name);  // loads as a file would
  return out;
}

PyAirframe import_sdf(const std::string& path, const std::vector<std::string>& model_path, const std::string& name) {
  namespace im = ftmr::import;
  im::SdfOptions o;
  for (const std::string& d : model_path)
    if (!std::filesystem::is_directory(d)) throw BadInput("model_path: " + d + ": not a directory");
  o.model_path = model_path;
  const im::SdfModel m = im::load_sdf_model(path, o);
  im::AirframeLabel label;
  label.name = name.empty() ? m.model_name : name;
  std::string files;
  for (const std::string& f : m.files) files += (files.empty() ? "" : ", ") + f;
  label.source = "Gazebo " + m.format + " model " + m.model_name + " (" + files + "), imported by ftmr.import_sdf";
  label.notes = "Imported from a Gazebo model (docs/importers.md) by the Python module ftmr.";
  PyAirframe out{im::airframe_from_sdf(m, label), ""};
  (void)ftmr::parse_airframe(ftmr::format_airframe(out.airframe), label.name);
  return out;
}

/// Seconds per call of effectiveness(airframe) over `calls` calls in C++ (the same library call
/// as Airframe.effectiveness(), without the binding), for the overhead measurement.
double effectiveness_seconds_per_call(const PyAirframe& a, long calls) {
  if (calls < 1) throw BadInput("calls: expected >= 1, got " + std::to_string(calls));
  py::gil_scoped_release nogil;
  double sink = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i < calls; ++i) {
    const ftmr::WrenchMap W = ftmr::effectiveness(a.airframe);
    sink += W(0, 0);
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  volatile double keep = sink;
  (void)keep;
  return s / static_cast<double>(calls);
}

}  // namespace

PYBIND11_MODULE(_ftmr, m) {
  m.doc() = "ftmr C++ extension (use the package ftmr; docs/python.md)";

  py::class_<PyAirframe>(m, "Airframe")
      .def_static(
          "load",
          [](const std::string& path) {
            return PyAirframe{ftmr::load_airframe(path), path};
          },
          py::arg("path"))
      .def_static(
          "parse",
          [](const std::string& text, const std::string& source_name) {
            return PyAirframe{ftmr::parse_airframe(text, source_name), ""};
          },
          py::arg("text"), py::arg("source_name") = "<string>")
      .def("to_toml", [](const PyAirframe& a) { return ftmr::format_airframe(a.airframe); })
      .def(
          "save",
          [](const PyAirframe& a, const std::string& path) {
            ftmr::io::write_file_atomic(path, ftmr::format_airframe(a.airframe));
          },
          py::arg("path"))
      .def(
          "effectiveness",
          [](const PyAirframe& a, std::optional<std::vector<long long>> failed, bool remove) -> Eigen::MatrixXd {
            if (!failed || failed->empty()) return ftmr::effectiveness(a.airframe);
            ftmr::RotorMask mask = 0;
            for (int i : rotors_from_python(*failed, a.airframe.num_rotors(), "failed"))
              mask |= ftmr::RotorMask{1} << i;
            return ftmr::effectiveness(a.airframe, mask,
                                       remove ? ftmr::FailedColumns::kRemoved : ftmr::FailedColumns::kZeroed);
          },
          py::arg("failed") = py::none(), py::arg("remove") = false)
      .def_property_readonly("name", [](const PyAirframe& a) { return a.airframe.name; })
      .def_property_readonly("file", [](const PyAirframe& a) { return a.file; })
      .def_property_readonly("num_rotors", [](const PyAirframe& a) { return a.airframe.num_rotors(); })
      .def_property_readonly("mass", [](const PyAirframe& a) { return a.airframe.body.mass; })
      .def_property_readonly("weight", [](const PyAirframe& a) { return a.airframe.weight(); });

  m.def("hover_after_failure", &hover_after_failure, py::arg("airframe"), py::arg("failed"), py::arg("max_failures"),
        py::arg("max_rate"), py::arg("max_orbit_radius"), py::arg("position_error_mm"), py::arg("axis_error_deg"),
        py::arg("yaw_damping_points"), py::arg("yaw_damping_range"), py::arg("progress"));
  m.def("design_tilt", &design_tilt, py::arg("airframe"), py::arg("qmax"), py::arg("failed"), py::arg("theta_min_deg"),
        py::arg("theta_max_deg"), py::arg("step_deg"), py::arg("torque_plus_thrust"), py::arg("progress"));
  m.def("optimise_phi_pe", &optimise_phi_pe, py::arg("airframe"), py::arg("failed_rotor"), py::arg("phi0_deg"),
        py::arg("phi_pe"), py::arg("solver"), py::arg("margin"), py::arg("distance"), py::arg("travel_time"),
        py::arg("progress"));
  m.def("run_scenario", &run_scenario, py::arg("flags"), py::arg("threads"), py::arg("progress"));
  m.def("verify_envelope", &verify_envelope, py::arg("airframe"), py::arg("flags"), py::arg("threads"),
        py::arg("progress"));
  m.def("import_px4", &import_px4, py::arg("path"), py::arg("overlay"), py::arg("mass"), py::arg("inertia"),
        py::arg("max_thrust_per_rotor"), py::arg("gravity"), py::arg("rotor_drag_coefficient"),
        py::arg("rolling_moment_coefficient"), py::arg("motor_constant"), py::arg("name"));
  m.def("import_sdf", &import_sdf, py::arg("path"), py::arg("model_path"), py::arg("name"));
  m.def("effectiveness_seconds_per_call", &effectiveness_seconds_per_call, py::arg("airframe"), py::arg("calls"));
  m.attr("data_dir") = FTMR_DATA_DIR;
}
