// A clean stop on SIGINT / SIGTERM: the handler only sets a flag
// (std::sig_atomic_t) that the run loop polls between steps, so that the run
// can write its checkpoint and last frame and exit normally.
//
//   install_interrupt_handlers();
//   while (running) {
//     world.step();
//     ...
//     if (interrupt_requested()) { write_checkpoint(...); return 128 + interrupt_signal(); }
//   }
//
// The handler is installed with SA_RESETHAND: a second Ctrl-C while the run
// is finishing kills the process the ordinary way (every file is written
// atomically, so that is safe too).
#pragma once

namespace polygran {

// Installs the flag-setting handler for SIGINT and SIGTERM (idempotent: a
// later call re-arms both). Throws std::runtime_error if sigaction fails.
void install_interrupt_handlers();

// True once SIGINT or SIGTERM arrived after install_interrupt_handlers().
bool interrupt_requested();

// The signal that arrived (SIGINT or SIGTERM), or 0.
int interrupt_signal();

// Clears the flag (the handlers stay installed only if re-armed: call
// install_interrupt_handlers() again to catch another signal).
void clear_interrupt();

}  // namespace polygran
