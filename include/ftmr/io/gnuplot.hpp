#pragma once
// SVG plots through gnuplot, without a shell.
//
// gnuplot is started with posix_spawnp and the argument vector {"gnuplot"} (no /bin/sh, so no
// string from a file or flag is ever parsed as a command); the script is its standard input
// (a private 0600 temporary, removed afterwards) and the SVG is read from its standard output,
// then written with write_file_atomic. The data travel inside the script as a datablock, so no
// file path appears in the script either; user text enters only through gnuplot_quote().
#include <filesystem>
#include <string>
#include <string_view>

namespace ftmr::io {

/// True if an executable `gnuplot` is on PATH (searched directly, no shell).
bool gnuplot_available();

enum class PlotStatus { kWritten, kNoGnuplot, kGnuplotFailed };
const char* to_string(PlotStatus s);

struct PlotReport {
  PlotStatus status = PlotStatus::kGnuplotFailed;
  std::string message;  ///< why not written (gnuplot's stderr, first lines)
  explicit operator bool() const { return status == PlotStatus::kWritten; }
};

/// A datablock `$name` holding the non-comment lines of `csv` (lines starting with '#' and
/// blank lines are dropped). Terminated by a marker no numeric CSV line can equal.
std::string gnuplot_datablock(std::string_view name, std::string_view csv);

/// Runs `script` (which must not set the terminal or the output) with
/// `set terminal svg size width,height dynamic enhanced` prepended and writes the SVG to
/// `target` atomically. A missing gnuplot or a failed run is a status, not an exception;
/// a failed file write throws IoError.
[[nodiscard]] PlotReport write_svg_plot(const std::filesystem::path& target, std::string_view script,
                                        int width = 800, int height = 500);

}  // namespace ftmr::io
