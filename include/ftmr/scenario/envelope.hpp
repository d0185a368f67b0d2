#pragma once
// Recovery envelopes: from which post-failure attitudes does the quadrotor that
// lost one rotor recover, certified by the planner or only in simulation? docs/envelope.md.
//
// The sweep is a grid of initial attitudes (phi0, theta0) in the paper frame P (Nam et al.
// Section 2), each cell a CASE with index  i = i_phi * n_theta + i_theta  (row-major). Every case
// starts at (0, 0, z0) with the optional fixed extras of EnvelopeOptions (body rates p0, q0, r0 in
// P, vertical speed vz0) and is evaluated for every phi_PE candidate:
//  * certified (per candidate, shared by the controllers): the ASMP from the initial roll state
//    (phi0, phi_dot0 of eq. (2), phi_ddot0 = 0, yaw rate r0) has a minimal certified horizon
//    (minimal_certified_horizon, eq. (29) generalised as in planner/asmp.hpp) in
//    [horizon_search.T_min, T_max] - exactly the plan the Planner makes first (Planner::replan).
//    A hover envelope flies no PSMP leg, so (35) is not part of its certificate.
//  * simulated (per controller and candidate): scenario/run.hpp simulate_run with the planner
//    (asmp_horizon = minimal certified, i.e. the certified ASMP is the one flown; no waypoints)
//    for `duration`; recovered = no crash (control/closed_loop.hpp: |phi| or |theta| >= 90 deg,
//    or z <= 0), the simulator accepted every command, and at the end of the run the attitude is
//    at the PE: |phi - phi_PE| + |theta| <= pe_tolerance (P frame).
// Per (case, controller) the best candidate is the recovered one with the smallest max attitude
// error (else the smallest max attitude error; first wins ties). The (case, controller) is
// certified if some candidate is certified, recovered if some candidate recovered, and
// CERTIFIED-BUT-FAILED if some candidate is certified but its own simulation did not recover: the
// certificate promises rotor limits under perfect tracking of the ASMP, so such a cell is a
// modelling gap (e.g. the initial pitch, which the roll-only ASMP ignores) or a bug; it is counted
// and listed, never hidden.
//
// Sharding (docs/sharding.md): options.shard_index K of shard_count N runs the cases with
// index % N == K; nothing depends on the shard or the thread (no random draws at all), so the
// union of the shards' cases is the unsharded run's, and assemble_envelope() of it gives the
// same report. All functions are offline tools (they allocate).
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ftmr/control/closed_loop.hpp"
#include "ftmr/control/ndi_ftc.hpp"
#include "ftmr/core/airframe.hpp"
#include "ftmr/planner/asmp.hpp"
#include "ftmr/scenario/spec.hpp"
#include "ftmr/scenario/work.hpp"

namespace ftmr {

/// Parameter uncertainty of an envelope (docs/envelope.md): per cell, `draws` TRUE vehicles, each
/// the airframe with its mass m (1 + d_m), its whole inertia matrix I (1 + d_I) and every rotor's
/// thrust limit F_max = k command_max scaled by (1 + d_F) (command_max scaled; the thrust
/// coefficient and so the command -> thrust map unchanged), d_x ~ U[-fraction_x, +fraction_x].
/// The onboard software (planner, its certificate, the NDI FTC) keeps the NOMINAL model of the
/// airframe (ClosedLoopOptions::controller_model): a model mismatch, not a family of tuned
/// vehicles. Draw d of cell i comes from the seed, i and d alone (envelope_draw), never from
/// the shard or the thread. draws = 0: no uncertainty (the nominal vehicle is flown).
struct EnvelopeUncertainty {
  double mass = 0;        ///< fraction, finite, in [0, 0.5]
  double inertia = 0;     ///< fraction, finite, in [0, 0.5]
  double thrust = 0;      ///< fraction of F_max, finite, in [0, 0.5]
  int draws = 0;          ///< >= 0, <= 1000 (0 requires all fractions 0)
  std::uint64_t seed = 1; ///< of every draw
};

/// The relative deviations of draw `draw` of cell `index` (each in [-fraction, fraction]):
/// u_j = the top 53 bits of SplitMix64 outputs of a state seeded by (seed, index, draw), scaled
/// to [0, 1), d = fraction (2 u - 1); portable (no std:: distribution).
struct EnvelopeDraw {
  double mass = 0, inertia = 0, thrust = 0;
};
EnvelopeDraw envelope_draw(const EnvelopeUncertainty& u, long index, int draw) noexcept;

/// `airframe` with the deviations of `d` applied (EnvelopeUncertainty comment).
Airframe perturbed_airframe(const Airframe& airframe, const EnvelopeDraw& d);

/// Early end of every run (docs/envelope.md "Early end"; scenario/run.hpp PeHoldStop): a run
/// ends once it has held the PE of its phi_PE candidate - |phi - phi_PE| + |theta| <=
/// attitude_fraction * pe_tolerance, |p| + |q - q_PE| + |r - r_PE| <= rate_fraction |psi_dot_PE|,
/// |v_z| <= vz_tolerance - at every sample of `periods` PE periods after the ASMP; it is then
/// recovered (its final PE error is <= the hold tolerance <= pe_tolerance). A crash ends a run as
/// before. The figures of an early-ended run (max attitude error, saturation time and excess,
/// final PE error) are those of [0, t_end_s], exactly those of a run of duration t_end_s.
/// enabled = false flies every run for `duration` (verify-envelope --full-duration).
struct EnvelopeEarlyEnd {
  bool enabled = true;
  double attitude_fraction = 0.5;  ///< of pe_tolerance, in (0, 1]
  double rate_fraction = 0.05;     ///< of |psi_dot_PE|, > 0
  double vz_tolerance = 0.05;      ///< m/s, > 0
  double periods = 2.0;            ///< PE periods, >= 0
};

/// Where the vehicle-dependent values of a sweep came from (reported, and kept in the shard
/// header; run_envelope flies the numbers in EnvelopeOptions, not these). Set by
/// resolve_envelope_values (scenario/vehicle_values.hpp); a sweep built in code reports "given".
struct EnvelopeValueSources {
  ValueSource phi_pe = ValueSource::kGiven;
  ValueSource allocation = ValueSource::kGiven;
  ValueSource gains = ValueSource::kGiven;
  ValueSource bsc_filter = ValueSource::kGiven;
  std::string phi_pe_reason = "given", allocation_reason = "given", gains_reason = "given",
              bsc_filter_reason = "given";
};

/// The sweep. Radians, SI. IsValid names the first invalid field.
struct EnvelopeOptions {
  double phi0_lo = -40 * kScenarioDeg;    ///< rad, |.| < pi/2
  double phi0_hi = 40 * kScenarioDeg;     ///< rad, >= phi0_lo, |.| < pi/2
  double theta0_lo = -40 * kScenarioDeg;  ///< rad, |.| < pi/2
  double theta0_hi = 40 * kScenarioDeg;   ///< rad, >= theta0_lo, |.| < pi/2
  double step = 5 * kScenarioDeg;         ///< rad, > 0: grid step of both axes
  int failed_rotor = 3;                   ///< 0-based airframe rotor index (paper R4 = 3)
  std::vector<VirtualControl> controllers{VirtualControl::kPD, VirtualControl::kSMC, VirtualControl::kBSC};
  GainPreset gains = GainPreset::kPaper;  ///< Table 2 / Table A.6
  /// rad, phi_PE candidates (>= 1, distinct); a candidate the Planner rejects (not PE-feasible)
  /// is skipped and listed in the report (as scenario I-2 does).
  std::vector<double> phi_pe{40 * kScenarioDeg};
  /// NDI thrust allocation of every controller (control/ndi_ftc.hpp); default: the paper's.
  ThrustAllocation allocation = ThrustAllocation::kUnclipped;
  /// rad/s, > 0: the BSC command-filter bandwidth (BscGains::filter_bandwidth; default the
  /// authors' code, 100 rad/s).
  double bsc_filter_bandwidth = BscGains{}.filter_bandwidth;
  EnvelopeValueSources sources;           ///< reported only (see there)
  double z0 = 3.0;                        ///< m, initial altitude (> ground 0); I-2: 3 m
  double p0 = 0, q0 = 0, r0 = 0;          ///< rad/s, initial body rates in P (finite)
  double vz0 = 0;                         ///< m/s, initial vertical speed (world, up; finite)
  double dt = 0.01;                       ///< s, > 0; I-2 (docs/authors-code.md A11): 10 ms
  double duration = 15.0;                 ///< s, > 0; I-2: 15 s
  double excess_threshold = 1e-9;         ///< N, >= 0 (ClosedLoopOptions::excess_threshold)
  double pe_tolerance = 0.1;              ///< rad, > 0: |phi - phi_PE| + |theta| at the end
  HorizonSearch horizon_search;           ///< the minimal-certified-horizon search
  double asmp_horizon_fallback = 2.0;     ///< s, > 0: flown when no horizon is certified
  /// Algorithm 1 eps_2 re-planning during the flight (PlannerOptions::eps_attitude); false (the
  /// default) flies the first, certified ASMP unchanged, so certificate and run compare directly.
  bool attitude_replanning = false;
  EnvelopeUncertainty uncertainty;        ///< parameter uncertainty (draws = 0: none)
  EnvelopeEarlyEnd early_end;             ///< end a settled run early (enabled by default)
  int shard_index = 0;                    ///< K, 0 <= K < shard_count
  int shard_count = 1;                    ///< N >= 1

  bool IsValid(std::string* why) const;
};

/// Number of grid values lo, lo + step, ..., <= hi (+1e-9 step tolerance, as grid_count).
int envelope_axis_count(double lo, double hi, double step) noexcept;

/// Work of the sweep (all shards) and of this shard, before anything is allocated.
struct EnvelopeWork {
  double n_phi = 0, n_theta = 0, cases = 0;  ///< grid (all shards)
  double shard_cases = 0;                    ///< cases of options' shard
  double steps_per_run = 0;                  ///< ceil(duration / dt)
  double runs = 0;                           ///< this shard: shard_cases x controllers x candidates x max(1, draws)
  double total_steps = 0;                    ///< runs x steps_per_run
};
EnvelopeWork estimate_envelope_work(const EnvelopeOptions& o) noexcept;

/// Names used by envelope_work_violation (the CLI passes its flags).
struct EnvelopeKeyNames {
  std::string step = "step";
  std::string range = "phi0 / theta0 range";
  std::string dt = "dt";
  std::string duration = "duration";
  bool in_degrees = false;  ///< print step and ranges in degrees
};

/// "" when the sweep stays inside `limits` (max_grid_cells for the cases of all shards,
/// max_steps_per_run, max_total_steps for this shard's runs); otherwise one message naming the
/// setting, its value, the limit and the work it implies (scenario/work.hpp style).
std::string envelope_work_violation(const EnvelopeOptions& o, const WorkLimits& limits = {},
                                    const EnvelopeKeyNames& keys = {});

/// The certificate of one case for one phi_PE candidate.
/// With uncertainty: certified iff the nominal search certifies a horizon T AND the plan of that
/// T passes eq. (29) for the true vehicle of every draw (asmp_feasibility with its model).
struct EnvelopeCertificate {
  bool certified = false;
  double horizon_s = 0;      ///< s, minimal certified horizon (valid if certified)
  int certificates = 0;      ///< certificate evaluations of the search
  std::string reason;        ///< why not certified ("" if certified)
  int draws_certified = 0;   ///< draws whose true vehicle passes (0 without uncertainty)
};

/// One closed-loop run of one case (controller, candidate).
struct EnvelopeRun {
  bool recovered = false;
  ClosedLoopStatus status = ClosedLoopStatus::kCompleted;
  std::optional<double> crash_time_s;  ///< s, first crash sample
  double max_attitude_error_rad = 0;   ///< max (|e_phi| + |e_theta|) against the reference
  double sat_time_s = 0;               ///< s, time with a saturated healthy rotor
  double sat_excess_max_N = 0;         ///< N, largest pre-clip excess
  double final_pe_error_rad = 0;       ///< |phi - phi_PE| + |theta| at the last sample (P)
  /// With uncertainty: recovered iff every draw recovered; the figures above are those of the
  /// WORST draw (a draw that did not recover before one that did, then the largest max attitude
  /// error; first wins ties).
  int worst_draw = -1;                 ///< its draw index (-1 without uncertainty)
  int draws_recovered = 0;             ///< draws that recovered (0 without uncertainty)
  double t_end_s = 0;                  ///< s, time of the last sample (crash, early end or duration)
  bool ended_early = false;            ///< the PE hold of EnvelopeEarlyEnd ended the run
};

/// One case: the cell and its results (candidates in EnvelopeReport::phi_pe order).
struct EnvelopeCase {
  long index = 0;                                 ///< i_phi * n_theta + i_theta
  std::vector<EnvelopeCertificate> certificates;  ///< per candidate
  std::vector<std::vector<EnvelopeRun>> runs;     ///< [controller][candidate]
  /// Simulator steps of the case (every controller, candidate and draw; throughput only: not
  /// in the shard file, 0 after a merge).
  long steps = 0;
};

/// The verdict of one (case, controller) (see the file comment).
enum class EnvelopeClass {
  kCertified,           ///< a candidate is certified, and every certified candidate recovered
  kSimulatedOnly,       ///< no candidate certified, some candidate recovered
  kFailed,              ///< no candidate certified, none recovered
  kCertifiedButFailed,  ///< a certified candidate did not recover in simulation
};
const char* to_string(EnvelopeClass c) noexcept;  ///< certified, simulated_only, failed, certified_but_failed

struct EnvelopeVerdict {
  bool certified = false;            ///< some candidate certified
  bool simulated_recovered = false;  ///< some candidate recovered
  bool certified_but_failed = false;
  EnvelopeClass klass = EnvelopeClass::kFailed;
  int best = 0;                      ///< candidate index of the reported run
};
/// Verdict of controller `c` in `cs`.
EnvelopeVerdict envelope_verdict(const EnvelopeCase& cs, size_t c);

/// Per-controller summary over the cases of a report.
struct EnvelopeSummary {
  VirtualControl law = VirtualControl::kPD;
  long cells = 0;
  long certified = 0;               ///< some candidate certified
  long simulated_recovered = 0;     ///< the simulated-safe envelope
  long certified_and_recovered = 0; ///< certified cells inside the simulated-safe envelope (with
                                    ///< several phi_PE: certified by one, recovered with one)
  /// The four classes (EnvelopeClass) partition the cells:
  long certified_class = 0;         ///< kCertified
  long simulated_only = 0;          ///< kSimulatedOnly
  long failed = 0;                  ///< kFailed
  long certified_but_failed = 0;    ///< kCertifiedButFailed: 0 for a sound certificate, never hidden
  /// certified_and_recovered / simulated_recovered (empty when nothing recovered).
  std::optional<double> certified_share;
  std::optional<double> mean_max_attitude_error_rad;  ///< over the best runs (empty if no cell)
  std::vector<long> certified_but_failed_cases;  ///< their case indices (increasing)
};

enum class EnvelopeStatus {
  kOk,                  ///< every certified cell recovered
  kCertifiedButFailed,  ///< some certified cell failed in simulation (see the summaries)
  kPartial,             ///< some phi_PE candidates were rejected (and no certified cell failed)
  kEmpty,               ///< no cell (a shard K/N with K beyond the cells): no statistics at all
};
const char* to_string(EnvelopeStatus s) noexcept;  ///< ok, certified_but_failed, partial, empty

struct [[nodiscard]] EnvelopeReport {
  EnvelopeOptions options;
  EnvelopeStatus status = EnvelopeStatus::kOk;
  std::string message;
  int n_phi = 0, n_theta = 0;
  long total_cases = 0;                ///< cases of the whole grid (all shards)
  std::vector<double> phi0;            ///< rad, the n_phi grid values
  std::vector<double> theta0;          ///< rad, the n_theta grid values
  std::vector<double> phi_pe;          ///< rad, usable candidates
  std::vector<double> phi_pe_rejected; ///< rad, candidates the Planner rejected
  std::vector<EnvelopeCase> cases;     ///< by increasing index
  std::vector<EnvelopeSummary> summaries;  ///< per options.controllers
};

/// How the sweep runs (not what it computes).
struct EnvelopeHooks {
  int threads = 1;  ///< >= 1 (the result does not depend on it)
  /// (cases done, cases of this shard), from the calling thread, after every case. An exception
  /// it throws (a caller cancelling, e.g. Python's KeyboardInterrupt) stops the sweep: the other
  /// threads finish their current case, then run_envelope rethrows it.
  std::function<void(long, long)> progress;
};

/// The grid of `o` and its usable / rejected candidates, without cases (throws
/// std::invalid_argument for invalid options, an airframe that is not a quadrotor with that
/// rotor, or no PE-feasible candidate).
EnvelopeReport envelope_layout(const Airframe& airframe, const EnvelopeOptions& o);

/// The layout of `o` with the usable / rejected candidates already known (no airframe needed:
/// ftmr-merge rebuilds a sweep from its shards with this). Throws std::invalid_argument for
/// invalid options, no usable candidate, or a usable / rejected value that is not in o.phi_pe.
EnvelopeReport envelope_grid(const EnvelopeOptions& o, std::vector<double> usable, std::vector<double> rejected);

/// Case `index` (0 <= index < total_cases) of the layout `layout` (from envelope_layout).
EnvelopeCase run_envelope_case(const Airframe& airframe, const EnvelopeReport& layout, long index);

/// The cases of options' shard, on hooks.threads threads, assembled (assemble_envelope).
EnvelopeReport run_envelope(const Airframe& airframe, const EnvelopeOptions& o, const EnvelopeHooks& hooks = {});

/// Sorts `cases` into `layout`, computes the summaries and the status. Throws
/// std::invalid_argument for a case index out of range, a duplicate index, or a case whose
/// sizes do not match the layout (check_envelope_cases names missing ones).
EnvelopeReport assemble_envelope(EnvelopeReport layout, std::vector<EnvelopeCase> cases);

/// Missing and duplicate case indices of `cases` against 0 .. total - 1 (both increasing).
struct EnvelopeCaseCheck {
  std::vector<long> missing, duplicate, out_of_range;
  bool complete() const { return missing.empty() && duplicate.empty() && out_of_range.empty(); }
};
EnvelopeCaseCheck check_envelope_cases(const std::vector<EnvelopeCase>& cases, long total);

}  // namespace ftmr
