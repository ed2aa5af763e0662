#include "apps/cancel_on_interrupt.h"

#include <csignal>
#include <cstdlib>

namespace handforge::apps {
namespace {

std::atomic<bool> g_cancel_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free);  // safe to set from a signal handler

extern "C" void on_cancel_signal(int) {
  if (g_cancel_requested.exchange(true)) std::_Exit(130);
}

}  // namespace

CancelOnInterrupt::CancelOnInterrupt() {
  g_cancel_requested = false;
  std::signal(SIGINT, on_cancel_signal);
  std::signal(SIGTERM, on_cancel_signal);
}

CancelOnInterrupt::~CancelOnInterrupt() {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

std::atomic<bool>* CancelOnInterrupt::flag() const { return &g_cancel_requested; }

}  // namespace handforge::apps
