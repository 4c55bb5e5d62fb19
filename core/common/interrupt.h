#pragma once

// Clean interruption of long commands (run, reproduce, sweep): the first SIGINT or SIGTERM
// asks them to stop after the runs in flight; a second one ends the process at once (the
// default action), for a user who does not want to wait.

namespace apfplan {

/// Installs the handlers for SIGINT and SIGTERM (idempotent).
void install_interrupt_handlers();

/// The signal that asked to stop (SIGINT or SIGTERM), or 0 when none did. Async-signal-safe
/// to set, cheap to poll from any thread.
int interrupt_signal();

/// interrupt_signal() != 0.
inline bool interrupted() { return interrupt_signal() != 0; }

/// The conventional exit code of a command stopped by `signal`: 128 + signal (130 for SIGINT,
/// 143 for SIGTERM).
int interrupted_exit_code(int signal);

/// "SIGINT", "SIGTERM", or "a signal" for any other.
const char* signal_name(int signal);

}  // namespace apfplan
