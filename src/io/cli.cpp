#include "ftmr/io/cli.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <new>

#include "ftmr/core/airframe_io.hpp"
#include "ftmr/io/escape.hpp"
#include "ftmr/io/interrupt.hpp"
#include "ftmr/io/output.hpp"

namespace ftmr::io {

std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv, std::string_view prog) {
  make_stderr_terminal_safe();
  // Every argument is checked at the door: file names and values are recorded in JSON outputs,
  // which hold UTF-8 only (a non-UTF-8 path would otherwise fail after the work, when written).
  for (int i = 1; i < argc; ++i)
    if (!valid_utf8(argv[i])) {
      std::cerr << prog << ": error: argument " << i << " \"" << utf8_display(argv[i]) << "\""
                << (i > 1 ? std::string(" (after ") + utf8_display(argv[i - 1]) + ")" : std::string())
                << ": expected UTF-8 text (file names and values are recorded in the JSON outputs)\n";
      return kExitBadInput;
    }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    app.exit(e);
    return kExitOk;
  } catch (const CLI::CallForAllHelp& e) {
    app.exit(e);
    return kExitOk;
  } catch (const CLI::CallForVersion& e) {
    app.exit(e);
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    std::cerr << prog << ": " << e.what() << "\n(run with --help for usage)\n";
    return kExitBadInput;
  }
  return std::nullopt;
}

int run_cli(std::string_view prog, const std::function<int()>& body) {
  make_stderr_terminal_safe();
  install_interrupt_handlers(prog);
  int rc = kExitRuntimeError;
  try {
    rc = body();
    check_stdout();
    return rc;
  } catch (const std::invalid_argument& e) {  // BadInput, AirframeError, library validation
    std::cerr << prog << ": error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const IoError& e) {
    std::cerr << prog << ": error: " << e.what() << "\n";
  } catch (const std::bad_alloc&) {
    std::cerr << prog << ": error: out of memory (reduce the problem size)\n";
  } catch (const std::exception& e) {
    std::cerr << prog << ": internal error: " << e.what() << "\n";
  }
  return kExitRuntimeError;
}

Airframe load_airframe_arg(const std::string& path, std::string_view flag) {
  try {
    Airframe a = load_airframe(path);
    for (const std::string& w : check_plausibility(a).warnings) std::cerr << "warning: " << path << ": " << w << "\n";
    return a;
  } catch (const AirframeError& e) {
    throw BadInput(std::string(flag) + ": " + e.what());
  }
}

int rotor_from_cli(long long one_based, int num_rotors, std::string_view flag) {
  if (one_based < 1 || one_based > num_rotors)
    throw BadInput(std::string(flag) + ": unknown rotor " + std::to_string(one_based) +
                   ": the airframe has rotors 1.." + std::to_string(num_rotors));
  return static_cast<int>(one_based - 1);
}

CLI::Validator unsigned_text(unsigned long long max, std::string_view what) {
  const std::string w(what);
  return CLI::Validator(
      [max, w](std::string& text) -> std::string {
        const bool digits = !text.empty() && text.size() <= 20 &&
                            std::all_of(text.begin(), text.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
        errno = 0;
        const unsigned long long v = digits ? std::strtoull(text.c_str(), nullptr, 10) : 0;
        if (!digits || errno == ERANGE || v > max)
          return "expected " + w + ": decimal digits, 0.." + std::to_string(max) + ", got '" + text + "'";
        return "";
      },
      w);
}

std::vector<int> rotors_from_cli(std::string_view list, int num_rotors, std::string_view flag) {
  std::vector<int> out;
  size_t start = 0;
  const std::string text(list);
  while (true) {
    const size_t end = text.find(',', start);
    const std::string item = text.substr(start, end == std::string::npos ? std::string::npos : end - start);
    const bool digits = !item.empty() && item.size() <= 9 &&
                        std::all_of(item.begin(), item.end(), [](char c) { return c >= '0' && c <= '9'; });
    if (!digits)
      throw BadInput(std::string(flag) + ": expected comma-separated rotor numbers 1.." + std::to_string(num_rotors) +
                     ", got \"" + text + "\"");
    out.push_back(rotor_from_cli(std::stoll(item), num_rotors, flag));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  std::sort(out.begin(), out.end());
  if (std::adjacent_find(out.begin(), out.end()) != out.end())
    throw BadInput(std::string(flag) + ": rotor listed twice in \"" + text + "\"");
  return out;
}

std::optional<double> number_from_text(const std::string& text) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used != text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace ftmr::io
