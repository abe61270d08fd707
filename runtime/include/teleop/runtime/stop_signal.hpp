#pragma once
// SIGINT / SIGTERM handling: the handler only sets an atomic flag (async-signal-safe); loops
// poll stop_flag(). Installed without SA_RESTART, so a sleeping clock_nanosleep in the thread
// that receives the signal returns EINTR at once. Cyclone DDS installs no handlers of its own.
#include <atomic>

namespace teleop::runtime {

/// Installs the handlers for SIGINT and SIGTERM (idempotent). Throws std::runtime_error on failure.
void install_stop_handlers();
/// The flag the handlers set; also set by request_stop().
const std::atomic<bool>& stop_flag();
bool stop_requested();
/// Sets the flag from code (e.g. the run's end); signal_number() stays 0.
void request_stop();
/// The signal that set the flag (SIGINT, SIGTERM), or 0.
int stop_signal_number();
/// "SIGINT", "SIGTERM" or "" for stop_signal_number().
const char* stop_signal_name();
/// For tests: clears the flag and the signal number.
void reset_stop_for_tests();

}  // namespace teleop::runtime
