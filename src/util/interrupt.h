// Ctrl-C and `kill` for long runs (issue 22): SIGINT and SIGTERM set a flag instead of ending the
// process, so a run stops at its next check (a frame's tiles check it too: FrameControl), writes
// what it measured, marked partial, and exits 128 + the signal (130, 143). A second signal ends
// the process at once, as without the handler.
#pragma once

#include <atomic>
#include <stdexcept>
#include <string>

namespace tt::util {

// Installs the handlers (idempotent). Verbs whose runs are long call it first.
void catchInterrupts();

// The signal that arrived, 0 for none.
int interruptSignal();
inline bool interrupted() {
  return interruptSignal() != 0;
}

// True once a signal arrived: a frame's cancel flag (render/renderer.h FrameControl).
const std::atomic<bool>* interruptFlag();

// "SIGINT", "SIGTERM".
std::string signalName(int signal);

// Thrown where a run stops for a signal; main() turns it into exit 128 + signal.
struct Interrupted : std::runtime_error {
  explicit Interrupted(int sig)
      : std::runtime_error("interrupted by " + signalName(sig)), signal(sig) {}
  int signal;
};

// Throws Interrupted when a signal arrived.
inline void checkInterrupt() {
  if (const int s = interruptSignal()) throw Interrupted(s);
}

// Tests only: forget the signal (the handlers stay).
void resetInterrupt();

}  // namespace tt::util
