// The error a run session raises for output it may not write or a resume it refuses.
#pragma once

#include <stdexcept>

namespace sges {

/// A run's output or resume refused (a directory that holds a run or that another process writes, a budget
/// the run has already passed): bad input, its message starting with the flag or path it is about.
class SessionError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace sges
