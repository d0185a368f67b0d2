#pragma once
// Output integrity for every CLI: one atomic file writer, one checked stdout writer.
//
// write_file_atomic(target, bytes):
//   * refuses (BadInput) a target that exists and is not a regular file (device node, directory,
//     FIFO, symlink): an --out of /dev/full or a symlink is never replaced;
//   * writes into a temporary created with mkstemp next to the target (unique per process and
//     call, so concurrent runs with the same --out never share one), checks every write(2)
//     (ENOSPC, EIO), fsyncs, gives it the mode of the file it replaces (a new file: 0666 less the process
//     umask, as open(2) would), then renames over the target;
//   * removes the temporary on every failure path; the target is either the old file or the
//     complete new one, never partial.
// Other failures throw IoError naming the target path and the OS reason.
#include <filesystem>
#include <string>
#include <string_view>

#include "ftmr/io/errors.hpp"

namespace ftmr::io {

/// Writes `bytes` to `target` atomically (see the file comment). Throws IoError.
void write_file_atomic(const std::filesystem::path& target, std::string_view bytes);

/// The checks write_file_atomic makes before it writes, for a CLI to make before its work (so a
/// bad --out fails at once, not after minutes): BadInput if `target` exists and is not a regular
/// file, IoError if its directory does not exist or a file cannot be created there (probed by
/// creating and removing a temporary). `flag` (e.g. "--out") prefixes the message.
void check_output_file(const std::filesystem::path& target, std::string_view flag);

/// Creates `dir` (and parents) if missing; throws BadInput (the user's path is unusable) if it
/// cannot be created or exists and is not a directory. `flag` (e.g. "--out") prefixes the message.
void ensure_directory(const std::filesystem::path& dir, std::string_view flag);

/// Writes `bytes` to standard output and flushes; throws IoError when the write or the flush
/// fails (stdout closed, full device, broken pipe). Control characters pass through
/// terminal_safe (io/escape.hpp) first, so a name from an input file cannot drive the terminal;
/// a JSON document keeps its meaning.
void write_stdout(std::string_view bytes);

/// From here on, every line written to std::cerr (and std::clog) passes through terminal_safe:
/// error messages and warnings quote file contents and flag values. Idempotent; every CLI calls it
/// through parse_command_line.
void make_stderr_terminal_safe();

/// Flushes std::cout and stdout; throws IoError if any earlier write to them failed.
void check_stdout();

}  // namespace ftmr::io
