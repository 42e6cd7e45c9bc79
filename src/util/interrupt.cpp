#include "util/interrupt.h"

#include <csignal>

namespace tt::util {

namespace {

volatile std::sig_atomic_t gSignal = 0;
std::atomic<bool> gFlag{false};  // lock-free: safe to store in a handler
static_assert(std::atomic<bool>::is_always_lock_free);

void onSignal(int sig) {
  if (gSignal != 0) {  // the second one: as if there were no handler
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  gSignal = sig;
  gFlag.store(true, std::memory_order_relaxed);
}

}  // namespace

void catchInterrupts() {
  struct sigaction sa = {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocking wait (a --scale child) returns EINTR
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int interruptSignal() {
  return gSignal;
}

const std::atomic<bool>* interruptFlag() {
  return &gFlag;
}

std::string signalName(int signal) {
  switch (signal) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    default:
      return "signal " + std::to_string(signal);
  }
}

void resetInterrupt() {
  gSignal = 0;
  gFlag.store(false);
}

}  // namespace tt::util
