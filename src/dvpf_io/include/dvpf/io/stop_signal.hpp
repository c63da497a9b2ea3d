// A process-wide stop flag raised by SIGINT / SIGTERM, for a clean exit from long loops.
//
//   dvpf::io::install_stop_handlers();
//   for (...) { if (dvpf::io::stop_requested()) break; ... }
//
// The first signal only raises the flag (the program finishes its current step, skips writing
// outputs and exits with 128 + signal); a second one restores the default action and
// re-raises, so a stuck program can still be interrupted.
#pragma once

namespace dvpf::io {

/// Installs the SIGINT and SIGTERM handlers. Idempotent.
void install_stop_handlers();
/// True once a stop signal arrived (or request_stop() was called). Async-signal-safe read.
bool stop_requested();
/// The signal number that raised the flag, 0 when none (request_stop() gives SIGINT).
int stop_signal();
/// Raises the flag by hand (tests, or a subcommand deciding to stop).
void request_stop();
/// Clears the flag (tests).
void reset_stop();

/// Thrown by code that observed stop_requested() and unwinds to main.
struct StopRequested {
  int signal = 0;
};

}  // namespace dvpf::io
