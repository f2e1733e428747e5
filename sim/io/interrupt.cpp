#include "io/interrupt.h"

#include <cerrno>
#include <csignal>
#include <cstring>
#include <stdexcept>
#include <string>

namespace polygran {

namespace {

volatile std::sig_atomic_t g_signal = 0;

extern "C" void polygran_interrupt_handler(int sig) { g_signal = sig; }

}  // namespace

void install_interrupt_handlers() {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = polygran_interrupt_handler;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART | SA_RESETHAND;
  for (int sig : {SIGINT, SIGTERM})
    if (sigaction(sig, &sa, nullptr) != 0)
      throw std::runtime_error(std::string("cannot install the handler of signal ") +
                               std::to_string(sig) + ": " + std::strerror(errno));
}

bool interrupt_requested() { return g_signal != 0; }

int interrupt_signal() { return static_cast<int>(g_signal); }

void clear_interrupt() { g_signal = 0; }

}  // namespace polygran
