#pragma once
// Ctrl-C / SIGTERM for long-running streams: the first signal sets a flag the live runner polls,
// so it stops reading, finishes the frame in hand, writes its summary and exits cleanly; a second
// signal restores the default action (terminate at once).
#include <atomic>

namespace handforge::estimator {

// The flag set by the handler (lock-free atomic, safe to set from a signal handler).
std::atomic<bool>& interrupt_flag();
// Installs the SIGINT and SIGTERM handlers (idempotent).
void install_interrupt_handler();

}  // namespace handforge::estimator
