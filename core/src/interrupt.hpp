// SIGINT and SIGTERM during a run: the handler only records the signal, the time loop ends the
// run cleanly at the end of the step (status "interrupted"); a second signal ends the process.
#pragma once

namespace cspm {

/// Installs the handlers for its lifetime (the previous ones are restored after).
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
};

/// The signal received since the guard was installed (SIGINT, SIGTERM), or 0.
int interrupt_signal();

}  // namespace cspm
