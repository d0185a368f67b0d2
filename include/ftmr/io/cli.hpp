#pragma once
// The edge between a user and the library, shared by every CLI:
//   * exit codes: 0 ok, 2 bad input (flag, file, vehicle), 1 run-time failure (I/O, solver);
//   * command-line parsing with CLI11 that never exits with CLI11's own codes;
//   * rotor numbers: 1-based at the command line, 0-based in the library, converted only here.
#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "ftmr/core/airframe.hpp"
#include "ftmr/io/errors.hpp"

namespace ftmr::io {

inline constexpr int kExitOk = 0;
inline constexpr int kExitRuntimeError = 1;
inline constexpr int kExitBadInput = 2;

/// Largest --threads any CLI accepts (results never depend on the thread count; more threads
/// than this only cost memory and start-up time).
inline constexpr int kMaxThreads = 256;


/// Parses the command line. Returns std::nullopt to go on, or the exit code to return:
/// 0 after --help, 2 after a parse error (message on stderr, prefixed with `prog`).
[[nodiscard]] std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv, std::string_view prog);

/// Runs `body` and maps what escapes it to an exit code with one message on stderr:
/// BadInput / std::invalid_argument -> 2; IoError, std::bad_alloc, any other exception -> 1.
/// After `body` returns, standard output is flushed and checked: a lost write is exit 1.
[[nodiscard]] int run_cli(std::string_view prog, const std::function<int()>& body);

/// Loads an airframe file given with `flag`; a loader error becomes BadInput "<flag>: <file:line:
/// key: condition>" (exit 2).
[[nodiscard]] Airframe load_airframe_arg(const std::string& path, std::string_view flag);

/// 0-based index of the 1-based rotor number `one_based`; BadInput naming `flag` and the
/// valid range 1..num_rotors otherwise.
[[nodiscard]] int rotor_from_cli(long long one_based, int num_rotors, std::string_view flag);

/// 0-based indices of a comma-separated list of 1-based rotor numbers ("2,5"), sorted, no
/// duplicates; BadInput naming `flag` on anything else.
[[nodiscard]] std::vector<int> rotors_from_cli(std::string_view list, int num_rotors, std::string_view flag);

/// CLI11 validators for unsigned integer flags (seeds, counts): the text must be decimal digits
/// only (no sign, no exponent) and fit the type, so "-1" or 2^64 are refused instead of wrapping.
/// `max` is the largest accepted value (inclusive).
[[nodiscard]] CLI::Validator unsigned_text(unsigned long long max, std::string_view what);
/// A seed of `bits` (32 or 64) bits.
[[nodiscard]] inline CLI::Validator seed_text(int bits) {
  return unsigned_text(bits >= 64 ? ~0ULL : (1ULL << bits) - 1, bits >= 64 ? "a 64-bit seed" : "a 32-bit seed");
}

/// The finite number a whole flag value spells ("40", "1.5e-3"; std::stod with nothing left
/// over), or std::nullopt for anything else (words, "40deg", "", inf, nan): flags that take a
/// number or a word try the words first, then this.
[[nodiscard]] std::optional<double> number_from_text(const std::string& text);

/// The 1-based number shown to a user for the 0-based rotor index `index`.
[[nodiscard]] inline int rotor_to_cli(int index) { return index + 1; }

}  // namespace ftmr::io
