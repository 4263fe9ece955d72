// What a report says about where and how it was produced: the CPU, the cores, the command line, the time.
#pragma once

#include <string>

namespace sges::experiments {

/// Returns the CPU model from /proc/cpuinfo ("model name"), or "unknown".
std::string CpuModel();
/// Returns the number of logical cores this process can use.
int LogicalCores();
/// Returns this process's command line from /proc/self/cmdline, shell-quoted; empty if unavailable.
std::string InvokedCommandLine();
/// Returns text quoted for a POSIX shell if it needs quoting, otherwise unchanged.
std::string ShellQuote(const std::string& text);
/// Returns the 1-, 5- and 15-minute load averages from /proc/loadavg ("0.52 0.31 0.20"), or "unknown".
std::string LoadAverage();
/// Returns the current time as "YYYY-MM-DD HH:MM:SS UTC".
std::string UtcTimestamp();

}  // namespace sges::experiments
