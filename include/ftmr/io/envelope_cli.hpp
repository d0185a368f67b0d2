#pragma once
// The command line of verify-envelope (apps/verify-envelope.cpp): its flags (CLI11), bound to the
// EnvelopeArgs that io/envelope_io.hpp turns into EnvelopeOptions, in one place so the app's main
// stays thin. Degrees and 1-based numbers as typed; the library sees SI and radians.
#include <CLI/CLI.hpp>
#include <string>

#include "ftmr/io/envelope_io.hpp"

namespace ftmr::io {

/// What the flags of verify-envelope hold after parsing.
struct EnvelopeCli {
  EnvelopeArgs a;         ///< the sweep (envelope_options_from_args)
  std::string out;        ///< --out DIR (none if empty)
  bool json = false;      ///< --json
  int threads = 1;        ///< --threads 1..kMaxThreads
  std::string timings;    ///< --timings FILE (wall clock, never in stdout)
};

/// Adds every flag of verify-envelope to `app`, bound to `c`.
void add_envelope_flags(CLI::App& app, EnvelopeCli& c);

}  // namespace ftmr::io
