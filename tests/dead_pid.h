// A process id that no process has, for tests of what is left behind by processes that are gone.
#pragma once

#include <sys/types.h>

#include <climits>
#include <fstream>

namespace sges_test {

/// Returns a pid above /proc/sys/kernel/pid_max (the kernel gives none that high): kill(pid, 0) fails with
/// ESRCH.
inline pid_t DeadPid() {
  long long pid_max = 4194304;  // PID_MAX_LIMIT on 64-bit Linux, the largest pid_max can be set to
  std::ifstream("/proc/sys/kernel/pid_max") >> pid_max;
  return static_cast<pid_t>(pid_max < INT_MAX ? pid_max + 1 : INT_MAX);
}

}  // namespace sges_test
