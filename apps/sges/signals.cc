#include "signals.h"

#include <csignal>

namespace sges::cli {
namespace {

std::atomic<bool> stop_flag{false};
volatile std::sig_atomic_t stop_signal = 0;

extern "C" void OnStopSignal(int sig) {
  stop_signal = sig;
  stop_flag.store(true);
}

}  // namespace

const std::atomic<bool>* InstallStopHandlers() {
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  action.sa_flags = SA_RESTART;  // reads and writes in progress go on instead of failing with EINTR
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  return &stop_flag;
}

int StopSignal() { return stop_signal; }

int StopExitStatus() { return 128 + stop_signal; }

}  // namespace sges::cli
