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
// A second signal more than kRepeatWindow after the first kills the process
// the ordinary way (every file is written atomically, so that is safe too):
// the way out of a finish that takes too long. One within the window is the
// same request delivered twice, and is ignored: GNU timeout sends its signal
// to the program and then to the program's process group, and a terminal's
// Ctrl-C reaches every process of the foreground group, a wrapper script's
// too; killed by the echo, such a run would lose its checkpoint.
#pragma once

namespace polygran {

inline constexpr double kRepeatWindow = 1.0;  // s

// Installs the flag-setting handler for SIGINT and SIGTERM (idempotent: a
// later call re-arms both). Throws std::runtime_error if sigaction fails.
void install_interrupt_handlers();

// True once SIGINT or SIGTERM arrived after install_interrupt_handlers().
bool interrupt_requested();

// The signal that arrived (SIGINT or SIGTERM), or 0.
int interrupt_signal();

// Clears the flag: the next signal is a first one again.
void clear_interrupt();

}  // namespace polygran
