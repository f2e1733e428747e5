#include "io/interrupt.h"

#include <cerrno>
#include <csignal>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <string>

namespace polygran {

namespace {

volatile std::sig_atomic_t g_signal = 0;
timespec g_first_signal{};  // CLOCK_MONOTONIC, written before g_signal is set

// Only async-signal-safe calls: clock_gettime, signal, raise.
extern "C" void polygran_interrupt_handler(int sig) {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  if (g_signal == 0) {
    g_first_signal = now;
    g_signal = sig;
    return;
  }
  const double since = static_cast<double>(now.tv_sec - g_first_signal.tv_sec) +
                       1e-9 * static_cast<double>(now.tv_nsec - g_first_signal.tv_nsec);
  if (since < kRepeatWindow) return;  // the first request, delivered again
  // Blocked while this handler runs, the raised signal takes its default
  // action (termination) as soon as the handler returns.
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

}  // namespace

void install_interrupt_handlers() {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = polygran_interrupt_handler;
  // Each handler runs with both signals blocked, so that one cannot
  // interrupt the other between reading and writing the first signal's time.
  sigemptyset(&sa.sa_mask);
  sigaddset(&sa.sa_mask, SIGINT);
  sigaddset(&sa.sa_mask, SIGTERM);
  sa.sa_flags = SA_RESTART;
  for (int sig : {SIGINT, SIGTERM})
    if (sigaction(sig, &sa, nullptr) != 0)
      throw std::runtime_error(std::string("cannot install the handler of signal ") +
                               std::to_string(sig) + ": " + std::strerror(errno));
}

bool interrupt_requested() { return g_signal != 0; }

int interrupt_signal() { return static_cast<int>(g_signal); }

void clear_interrupt() { g_signal = 0; }

}  // namespace polygran
