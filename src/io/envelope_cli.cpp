// Flags of verify-envelope (include/ftmr/io/envelope_cli.hpp).
#include "ftmr/io/envelope_cli.hpp"

#include "ftmr/io/cli.hpp"

namespace ftmr::io {

void add_envelope_flags(CLI::App& app, EnvelopeCli& c) {
  app.add_option("--airframe", c.a.airframe, "airframe TOML (a '+' or X quadrotor)")->required();
  app.add_option("--failed-rotor", c.a.failed_rotor, "the lost rotor (1-based; the paper's R4 = 4)")->required();
  app.add_option("--phi0-range", c.a.phi0_range_deg, "LO HI: initial roll range (deg, |.| < 90)")->required()->expected(2);
  app.add_option("--theta0-range", c.a.theta0_range_deg, "LO HI: initial pitch range (deg, |.| < 90)")->required()->expected(2);
  app.add_option("--step", c.a.step_deg, "grid step of both axes (deg, > 0)")->required();
  app.add_option("--controller", c.a.controller, "PD | SMC | BSC | all")->capture_default_str();
  app.add_option("--setup", c.a.setup,
                 "ftmr: every vehicle value computed for this airframe and rotor (optimal phi_PE, limit-aware "
                 "allocation, the authors' tanh SMC, BSC filter 10 x the PE spin rate) | paper: phi_PE 40 deg, "
                 "unclipped allocation, paper gains, BSC filter 100 rad/s; the flags below override")
      ->capture_default_str();
  app.add_option("--phi-pe", c.a.phi_pe,
                 "phi_PE candidates (deg; per cell the best is reported) | paper (40 deg) | optimal (Remark 4 "
                 "optimum of this airframe and rotor). Default: the setup's")
      ->expected(1, 64);
  app.add_option("--thrust-allocation", c.a.thrust_allocation,
                 "NDI command outside the rotor limits: unclipped (the paper's: the plant clips each rotor) | "
                 "limit_aware (thrusts within [0, F_max] closest to the commanded accelerations) | derived. "
                 "Default: the setup's");
  app.add_option("--bsc-filter", c.a.bsc_filter,
                 "BSC command-filter bandwidth: spin_scaled (10 x the fastest candidate's PE spin rate) | code "
                 "(100 rad/s, authors' code A8) | RAD_S. Default: the setup's");
  app.add_option("--shard", c.a.shard, "K/N: run the cases with index % N == K (0 <= K < N)")->capture_default_str();
  app.add_option("--out", c.out, "directory for the shard file (and, unsharded, JSON, CSV, SVG heat maps)");
  app.add_flag("--json", c.json, "one JSON object on stdout (default: a text summary)");
  app.add_option("--timings", c.timings, "write the wall-clock figures (JSON: wall_s, cells/s) to this file (never in --json)");
  app.add_option("--threads", c.threads, "worker threads (results do not depend on it)")->capture_default_str();
  app.add_option("--gains", c.a.gains,
                 "paper (Table 2 / A.6) | code (authors' SMC surface + tanh). Default: the setup's (ftmr: code)");
  app.add_option("--dt", c.a.dt, "simulation step (s, > 0; default 0.01 as scenario I-2)");
  app.add_option("--duration", c.a.duration, "simulated time per run (s, > 0; default 15 as scenario I-2)");
  app.add_option("--pe-tolerance", c.a.pe_tolerance_deg,
                 "recovered if |phi - phi_PE| + |theta| <= this at the end (deg, > 0; default 5.73 = 0.1 rad)");
  app.add_option("--rates", c.a.rates_deg_s, "P Q R: initial body rates of every cell (deg/s, paper frame)")->expected(3);
  app.add_option("--vz0", c.a.vz0, "initial vertical speed of every cell (m/s, up)");
  app.add_option("--z0", c.a.z0,
                 "initial altitude of every cell (m above the ground, > 0; default 3 as scenario I-2): a vehicle "
                 "with 2 F_max < m g falls while its spin builds and may need more");
  app.add_option("--uncertainty-mass", c.a.uncertainty_mass,
                 "fraction f: the true mass of each draw is m (1 + d), d ~ U[-f, f] (0..0.5; needs --draws)");
  app.add_option("--uncertainty-inertia", c.a.uncertainty_inertia, "fraction: the same for the inertia matrix");
  app.add_option("--uncertainty-thrust", c.a.uncertainty_thrust,
                 "fraction: the same for every rotor's thrust limit F_max (command_max)");
  app.add_option("--draws", c.a.draws,
                 "true vehicles per cell (1..1000); planner, certificate and FTC keep the nominal model; a cell is "
                 "certified / recovered only if it is for every draw, its figures are the worst draw's");
  app.add_option("--seed", c.a.seed, "seed of the draws (each drawn from seed, cell index and draw index; default 1)")
      ->check(seed_text(64));
  app.add_flag("--full-duration", c.a.full_duration,
               "fly every run for --duration (default: end a run once it has held its periodic equilibrium for "
               "--hold-periods PE periods; docs/envelope.md \"Early end\")");
  app.add_option("--hold-periods", c.a.hold_periods,
                 "PE periods a run must hold its periodic equilibrium before it ends early (>= 0; default 2)");
  app.add_flag("--replan", c.a.replan, "Algorithm 1 eps_2 re-planning during the flight (default: fly the first ASMP)");
}

}  // namespace ftmr::io
