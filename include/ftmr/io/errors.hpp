#pragma once
// The two kinds of failure a CLI reports (exit codes in io/cli.hpp):
//   BadInput - the user's input (a flag, a file, the vehicle) is unusable: exit 2;
//   IoError  - a run-time file-system or stream failure: exit 1.
// Library configuration errors (std::invalid_argument, AirframeError) count as bad input.
#include <stdexcept>

namespace ftmr::io {

class BadInput : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ftmr::io
