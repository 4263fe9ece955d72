// Which process of a run writes its files: the hooks that keep a run session independent of MPI.
#pragma once

#include <cstdint>
#include <functional>

namespace sges {

/// How the processes of one run share its output: every process runs the same session and one writes. The
/// defaults are a single process; a front end on MPI ranks gives its own (apps/sges/parallel.h).
struct OutputRank {
  /// Returns true in the process that writes the files.
  std::function<bool()> is_output = [] { return true; };
  /// Runs write on the output process only; every process then throws what it threw (collective).
  std::function<void(const std::function<void()>&)> on_output = [](const std::function<void()>& write) {
    write();
  };
  /// Returns the output process's value on every process (collective).
  std::function<bool(bool)> agree = [](bool value) { return value; };
  /// Returns the output process's value on every process (collective).
  std::function<std::uint64_t(std::uint64_t)> agree_number = [](std::uint64_t value) { return value; };
};

}  // namespace sges
